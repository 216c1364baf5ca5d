// lmsckf_track draws the tracks into a video or PNG frames a person can look
// at, names the file when it cannot write it, and takes a known gyro bias
// for its rotation prior.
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

// Real V1_01 excerpt (the platform still on the ground, the gyro bias dominates the
// frame-to-frame rotation): EuRoC's ground-truth bias in the rotation prior cuts the
// median gyro-prediction error from 0.72 px (raw gyro) to 0.04 px.
TEST(TrackTool, AGivenGyroBiasIsSubtractedInTheRotationPrior) {
  const std::string data = "--dataset " + lmsckf::test::testDataDir() + "/euroc_v101_excerpt --out " +
                           (fs::temp_directory_path() / "lmsckf_track_bias.csv").string();
  auto predictionError = [](const std::string& out) {
    const size_t at = out.find("gyro-prediction error ");
    return at == std::string::npos ? -1.0 : std::stod(out.substr(at + 22));
  };
  const auto raw = lmsckf::test::runTool("lmsckf_track", data);
  const auto corrected = lmsckf::test::runTool("lmsckf_track", data + " --gyro-bias -0.00224703,0.0215352,0.0770299");
  ASSERT_EQ(raw.rc, 0) << raw.out;
  ASSERT_EQ(corrected.rc, 0) << corrected.out;
  EXPECT_GT(predictionError(raw.out), 0.5) << raw.out;
  EXPECT_GE(predictionError(corrected.out), 0.0) << corrected.out;
  EXPECT_LT(predictionError(corrected.out), 0.1) << corrected.out;

  const auto bad = lmsckf::test::runTool("lmsckf_track", data + " --gyro-bias 1,2");
  EXPECT_EQ(bad.rc, 2) << bad.out;
  EXPECT_NE(bad.out.find("--gyro-bias '1,2': expected three finite numbers"), std::string::npos) << bad.out;
}
