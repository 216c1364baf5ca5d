// lmsckf_track draws the tracks into a video or PNG frames a person can look
// at, and names the file when it cannot write it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "common/run_tool.h"

namespace {
namespace fs = std::filesystem;

TEST(TrackTool, WritesTheTracksAsVideoAndFrames) {
  const fs::path dir = fs::temp_directory_path() / ("lmsckf_track_tool_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string video = (dir / "tracks.mp4").string(), frames = (dir / "frames").string();
  const auto r =
      lmsckf::test::runTool("lmsckf_track", "--dataset " + lmsckf::test::testDataDir() + "/euroc_v101_excerpt --out " +
                                                (dir / "s.csv").string() + " --video " + video + " --frames " + frames);
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("frames 6,"), std::string::npos) << r.out;

  // Six PNGs and a six-frame video of the same drawing size.
  const cv::Mat first = cv::imread(frames + "/000000.png", cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(first.empty());
  EXPECT_TRUE(fs::exists(frames + "/000005.png"));
  cv::VideoCapture cap(video);
  ASSERT_TRUE(cap.isOpened()) << video;
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH)), first.cols);
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT)), first.rows);
  int n = 0;
  cv::Mat f;
  while (cap.read(f)) ++n;
  EXPECT_EQ(n, 6);
  fs::remove_all(dir);
}

TEST(TrackTool, NamesAVideoItCannotWrite) {
  const auto r = lmsckf::test::runTool("lmsckf_track", "--dataset " + lmsckf::test::testDataDir() +
                                                           "/euroc_v101_excerpt --out /dev/null --video "
                                                           "/nonexistent_dir/tracks.mp4");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("/nonexistent_dir/tracks.mp4: cannot open a video writer"), std::string::npos) << r.out;
}

}  // namespace
