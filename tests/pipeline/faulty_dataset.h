#pragma once
// A writable view of a EuRoC folder for fault tests: CSV files are copied,
// images are symlinked (cheap for the 95-frame real excerpt), and single
// items can be broken (a truncated PNG, an edited IMU row) or removed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace lmsckf::test {

class FaultyDataset {
 public:
  FaultyDataset(const std::string& src, const std::string& tag)
      : dir_(std::filesystem::temp_directory_path() / ("lmsckf_faulty_" + std::to_string(::getpid()) + "_" + tag)) {
    namespace fs = std::filesystem;
    fs::remove_all(dir_);
    const fs::path from = fs::path(src) / "mav0";
    fs::create_directories(dir_ / "mav0");
    for (const auto& e : fs::recursive_directory_iterator(from)) {
      const fs::path to = dir_ / "mav0" / fs::relative(e.path(), from);
      if (e.is_directory())
        fs::create_directories(to);
      else if (e.path().extension() == ".png")
        fs::create_symlink(fs::canonical(e.path()), to);
      else
        fs::copy_file(e.path(), to);
      if (!e.is_directory() && e.path().extension() != ".png")
        fs::permissions(to, fs::perms::owner_write, fs::perm_options::add);
    }
  }
  ~FaultyDataset() { std::filesystem::remove_all(dir_); }
  FaultyDataset(const FaultyDataset&) = delete;
  FaultyDataset& operator=(const FaultyDataset&) = delete;

  std::string dir() const { return dir_.string(); }
  std::string path(const std::string& rel) const { return (dir_ / "mav0" / rel).string(); }

  /// Lines of a CSV file (line 1 = the header).
  std::vector<std::string> lines(const std::string& rel) const {
    std::ifstream in(path(rel));
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }
  void writeLines(const std::string& rel, const std::vector<std::string>& ls) const {
    std::ofstream out(path(rel));
    for (const auto& l : ls) out << l << "\n";
  }
  /// Replaces 1-based line `line` of `rel`.
  void setLine(const std::string& rel, size_t line, const std::string& text) const {
    auto ls = lines(rel);
    ls.at(line - 1) = text;
    writeLines(rel, ls);
  }
  void removeLine(const std::string& rel, size_t line) const {
    auto ls = lines(rel);
    ls.erase(ls.begin() + static_cast<long>(line - 1));
    writeLines(rel, ls);
  }
  /// Replaces the image by its first half (a truncated PNG).
  void truncateImage(const std::string& rel) const {
    namespace fs = std::filesystem;
    const fs::path p = path(rel);
    const fs::path real = fs::canonical(p);
    std::ifstream in(real, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    fs::remove(p);
    std::ofstream(p, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }

 private:
  std::filesystem::path dir_;
};

}  // namespace lmsckf::test
