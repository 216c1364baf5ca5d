#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "test_enhance_data.h"

namespace fs = std::filesystem;

namespace {

// Runs build/bin/lmsckf_enhance; skips when the tool was not built (partial builds).
struct Cli {
  std::string exe = lmsckf::test::binDir() + "/lmsckf_enhance";
  bool present() const { return fs::exists(exe); }
  int run(const std::string& args, std::string* out = nullptr) const {
    const std::string cmd = exe + " " + args + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return -1;
    char buf[4096];
    std::string text;
    while (fgets(buf, sizeof buf, p)) text += buf;
    const int status = pclose(p);
    if (out) *out = text;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
};

}  // namespace

TEST(EnhanceCli, EnhancesAFileAndAStereoFolder) {
  Cli cli;
  if (!cli.present()) GTEST_SKIP() << "lmsckf_enhance not built";
  const auto left = lmsckf::test::excerptImages(0);
  ASSERT_FALSE(left.empty());
  const fs::path tmp = fs::temp_directory_path() / ("lmsckf_enhance_cli_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  ASSERT_EQ(cli.run("--in " + left[0] + " --out " + (tmp / "one.png").string() + " --mode fast"), 0);
  const cv::Mat one = cv::imread((tmp / "one.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(one.size(), cv::Size(752, 480));
  EXPECT_EQ(one.type(), CV_8UC1);
  const std::string dir0 = fs::path(left[0]).parent_path().string();
  const std::string dir1 = fs::path(lmsckf::test::excerptImages(1)[0]).parent_path().string();
  std::string text;
  ASSERT_EQ(cli.run("--in " + dir0 + " --in1 " + dir1 + " --out " + (tmp / "l").string() + " --out1 " +
                        (tmp / "r").string() + " --mode auto --timing",
                    &text),
            0)
      << text;
  EXPECT_NE(text.find("applied: bypass="), std::string::npos) << text;  // bright frames: auto bypasses
  EXPECT_EQ(std::distance(fs::directory_iterator(tmp / "l"), fs::directory_iterator{}), static_cast<long>(left.size()));
  fs::remove_all(tmp);
}

TEST(EnhanceCli, StatsCsvHasOneRowPerPairWithTheDecision) {
  Cli cli;
  if (!cli.present()) GTEST_SKIP() << "lmsckf_enhance not built";
  const auto left = lmsckf::test::excerptImages(0);
  ASSERT_FALSE(left.empty());
  const std::string dir0 = fs::path(left[0]).parent_path().string();
  const std::string dir1 = fs::path(lmsckf::test::excerptImages(1)[0]).parent_path().string();
  const fs::path csv = fs::temp_directory_path() / ("lmsckf_enhance_stats_" + std::to_string(::getpid()) + ".csv");
  std::string text;
  ASSERT_EQ(cli.run("--in " + dir0 + " --in1 " + dir1 + " --mode noise_aware --stats-csv " + csv.string(), &text), 0)
      << text;
  std::ifstream in(csv);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line.rfind("file,applied,decision,mean_grey,", 0), 0u) << line;
  size_t rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_NE(line.find(",bypass,not_dark,"), std::string::npos) << line;  // bright real frames pass through
  }
  EXPECT_EQ(rows, left.size());
  fs::remove(csv);
  EXPECT_EQ(cli.run("--in " + dir0 + " --stats-csv /nonexistent/dir/s.csv", &text), 1);
  EXPECT_NE(text.find("--stats-csv"), std::string::npos) << text;
}

TEST(EnhanceCli, EvalPrintsTheTableRows) {
  Cli cli;
  if (!cli.present()) GTEST_SKIP() << "lmsckf_enhance not built";
  std::string text;
  ASSERT_EQ(cli.run("--eval --no-reference-path --darken 0.15,1.5 --in " + lmsckf::test::excerptImages(0)[0], &text), 0)
      << text;
  for (const char* m : {"| original |", "| clahe |", "| homomorphic |", "| combined |", "| noise_aware |",
                        "FAST threshold 20", "SSIM >= clahe"})
    EXPECT_NE(text.find(m), std::string::npos) << m << "\n" << text;
}

TEST(EnhanceCli, BadArgumentsFailWithAMessage) {
  Cli cli;
  if (!cli.present()) GTEST_SKIP() << "lmsckf_enhance not built";
  std::string text;
  EXPECT_EQ(cli.run("--in " + lmsckf::test::excerptImages(0)[0] + " --out /tmp/x.png --mode sharpen", &text), 1);
  EXPECT_NE(text.find("mode"), std::string::npos);
  EXPECT_EQ(cli.run("--in /nonexistent/file.png --out /tmp/x.png", &text), 1);
  EXPECT_NE(text.find("/nonexistent/file.png"), std::string::npos);
}
