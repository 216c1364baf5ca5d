#include "dataset/ground_truth.h"

#include <cstdio>
#include <fstream>
#include <iomanip>

#include "common/error.h"
#include "dataset/csv_line.h"

namespace lmsckf {

GroundTruth loadGroundTruth(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, "cannot open ground-truth file");
  GroundTruth gt;
  gt.source = file;
  std::string raw;
  long line = 0;
  int format = 0;  // 1: EuRoC CSV (17 columns, ns), 2: TUM (8 columns, s)
  while (std::getline(in, raw)) {
    ++line;
    if (csv::isCommentOrBlank(raw)) continue;
    const bool comma = raw.find(',') != std::string::npos;
    const auto f = csv::split(csv::trim(raw), comma ? ',' : ' ');
    if (format == 0) {
      if (comma && (f.size() >= 17 || f.size() == 8))  // EuRoC CSV, full or pose only
        format = 1;
      else if (!comma && f.size() == 8)
        format = 2;
      else
        throw InputError(file, line,
                         "unrecognized ground-truth format: expected 17 comma-separated (EuRoC) or 8 "
                         "blank-separated (TUM) columns, got " +
                             std::to_string(f.size()));
      gt.has_velocity_and_biases = (format == 1 && f.size() >= 17);
    }
    const size_t want = format == 2 ? 8 : (gt.has_velocity_and_biases ? 17 : 8);
    if (f.size() < want)
      throw InputError(
          file, line,
          "expected " + std::to_string(want) + " columns, got " + std::to_string(f.size()) + " (truncated row?)");
    GroundTruthSample s;
    auto d = [&](size_t i, const char* col) { return csv::parseDouble(f[i], file, line, col); };
    if (format == 2) {
      s.t_ns = csv::parseSecondsToNs(f[0], file, line, "timestamp");
      s.p_W_B = {d(1, "tx"), d(2, "ty"), d(3, "tz")};
      s.q_W_B_hamilton = Eigen::Quaterniond(d(7, "qw"), d(4, "qx"), d(5, "qy"), d(6, "qz"));
    } else {
      s.t_ns = csv::parseInt64(f[0], file, line, "timestamp");
      s.p_W_B = {d(1, "p_x"), d(2, "p_y"), d(3, "p_z")};
      s.q_W_B_hamilton = Eigen::Quaterniond(d(4, "q_w"), d(5, "q_x"), d(6, "q_y"), d(7, "q_z"));
      if (gt.has_velocity_and_biases) {
        s.v_W_B = {d(8, "v_x"), d(9, "v_y"), d(10, "v_z")};
        s.gyro_bias_radps = {d(11, "bw_x"), d(12, "bw_y"), d(13, "bw_z")};
        s.acc_bias_mps2 = {d(14, "ba_x"), d(15, "ba_y"), d(16, "ba_z")};
      }
    }
    const double qn = s.q_W_B_hamilton.norm();
    if (qn < 0.5 || qn > 1.5) throw InputError(file, line, "quaternion is far from unit length");
    s.q_W_B_hamilton.normalize();
    if (!gt.samples.empty() && s.t_ns <= gt.samples.back().t_ns)
      throw InputError(file, line, "timestamps not strictly increasing");
    gt.samples.push_back(s);
  }
  if (gt.samples.empty()) throw InputError(file, "no ground-truth rows");
  return gt;
}

void writeTum(const std::string& file, const std::vector<GroundTruthSample>& poses) {
  std::FILE* f = std::fopen(file.c_str(), "w");
  if (!f) throw InputError(file, "cannot write trajectory file");
  std::fprintf(f, "# timestamp[s] tx ty tz qx qy qz qw\n");
  for (const auto& p : poses) {
    const auto& q = p.q_W_B_hamilton;
    std::fprintf(f, "%.9f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", static_cast<double>(p.t_ns) * 1e-9, p.p_W_B.x(),
                 p.p_W_B.y(), p.p_W_B.z(), q.x(), q.y(), q.z(), q.w());
  }
  if (std::fclose(f) != 0) throw InputError(file, "write failed");
}

}  // namespace lmsckf
