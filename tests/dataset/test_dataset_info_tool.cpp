// lmsckf_dataset_info accepts a real EuRoC excerpt and rejects malformed ones
// with a message naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/run_tool.h"

namespace {
namespace fs = std::filesystem;

using lmsckf::test::ToolRun;
ToolRun run(const std::string& args) {
  return lmsckf::test::runTool("lmsckf_dataset_info", args);
}

TEST(DatasetInfoTool, AcceptsTheRealExcerpt) {
  const ToolRun r = run(lmsckf::test::testDataDir() + "/euroc_v101_excerpt --full");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("6 stereo pairs complete"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("600 samples"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("12 decoded"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("first image 1403715273.262142976 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("covers 100.0 %"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("result    OK"), std::string::npos) << r.out;
}

TEST(DatasetInfoTool, AcceptsTheRealMicroSequence) {
  LMSCKF_REQUIRE_SHARED_DATA(shared);
  const ToolRun r = run(shared + "/euroc_v101_micro");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("29120 samples"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("missing images: cam0 0, cam1 4"), std::string::npos) << r.out;
}

TEST(DatasetInfoTool, RejectsMalformedDatasetNamingTheFile) {
  const fs::path dir = fs::temp_directory_path() / ("lmsckf_info_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::copy(lmsckf::test::testDataDir() + "/euroc_v101_excerpt", dir, fs::copy_options::recursive);
  for (auto& e : fs::recursive_directory_iterator(dir))
    fs::permissions(e.path(), fs::perms::owner_write, fs::perm_options::add);
  std::ofstream(dir / "mav0/imu0/data.csv", std::ios::app) << "1403715276262143040,0.1,0.2\n";
  ToolRun r = run(dir.string());
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("imu0/data.csv:602"), std::string::npos) << r.out;
  std::ofstream(dir / "mav0/cam0/data/1403715273262142976.png") << "garbage";
  std::ofstream(dir / "mav0/imu0/data.csv") << "#t\n1,0,0,0,0,0,9.8\n";
  r = run(dir.string());
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("1403715273262142976.png: cannot decode"), std::string::npos) << r.out;
  r = run("");
  EXPECT_EQ(r.rc, 2);
  fs::remove_all(dir);
}

}  // namespace
