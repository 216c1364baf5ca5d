#include "dataset/csv_line.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "common/error.h"

namespace lmsckf::csv {

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r' || s[b] == '\n')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r' || s[e - 1] == '\n')) --e;
  return s.substr(b, e - b);
}

bool isCommentOrBlank(const std::string& line) {
  const std::string t = trim(line);
  return t.empty() || t[0] == '#' || t[0] == '%';
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  if (sep == ' ') {
    std::string cur;
    for (char ch : line) {
      if (ch == ' ' || ch == '\t' || ch == '\r' || ch == '\n') {
        if (!cur.empty()) out.push_back(cur), cur.clear();
      } else {
        cur.push_back(ch);
      }
    }
    if (!cur.empty()) out.push_back(cur);
    return out;
  }
  size_t start = 0;
  for (size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == sep) {
      out.push_back(trim(line.substr(start, i - start)));
      start = i + 1;
    }
  }
  return out;
}

int64_t parseInt64(const std::string& field, const std::string& file, long line, const char* column) {
  if (field.empty()) throw InputError(file, line, std::string("empty ") + column, InputFault::kMalformed);
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(field.c_str(), &end, 10);
  if (errno != 0 || end == field.c_str() || *end != '\0')
    throw InputError(file, line, std::string("not an integer ") + column + ": '" + field + "'", InputFault::kMalformed);
  return static_cast<int64_t>(v);
}

double parseDouble(const std::string& field, const std::string& file, long line, const char* column) {
  if (field.empty()) throw InputError(file, line, std::string("empty ") + column, InputFault::kMalformed);
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  if (errno == ERANGE || end == field.c_str() || *end != '\0')
    throw InputError(file, line, std::string("not a number ") + column + ": '" + field + "'", InputFault::kMalformed);
  if (!std::isfinite(v))
    throw InputError(file, line, std::string("non-finite ") + column + ": '" + field + "'", InputFault::kNonFinite);
  return v;
}

int64_t parseSecondsToNs(const std::string& field, const std::string& file, long line, const char* column) {
  const double approx = parseDouble(field, file, line, column);  // validates the text
  // int64 nanoseconds end at 9.22e9 s; the margin keeps s * 1e9 + fraction below it too.
  if (!(std::fabs(approx) < 9.2e9))
    throw InputError(file, line, std::string(column) + " '" + field + "' s is outside the int64 nanosecond range",
                     InputFault::kMalformed);
  const size_t dot = field.find('.');
  const bool plain = field.find_first_of("eE") == std::string::npos && field[0] != '-';
  if (!plain || dot == std::string::npos) return static_cast<int64_t>(std::llround(approx * 1e9));
  const std::string ip = field.substr(0, dot);
  std::string frac = field.substr(dot + 1);
  if (frac.size() > 9) frac = frac.substr(0, 9);  // below 1 ns: truncated
  while (frac.size() < 9) frac.push_back('0');
  const int64_t s = ip.empty() ? 0 : parseInt64(ip, file, line, column);
  return s * 1000000000LL + parseInt64(frac, file, line, column);
}

}  // namespace lmsckf::csv
