// Malformed datasets are rejected with a message that names the file (and
// the line), never a crash; real-data quirks are accepted.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <utility>
#include <vector>

#include "common/error.h"
#include "common/test_paths.h"
#include "dataset/euroc_dataset.h"

namespace lmsckf {
namespace {
namespace fs = std::filesystem;

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("lmsckf_bad_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::copy(test::testDataDir() + "/euroc_v101_excerpt", dir_, fs::copy_options::recursive);
    for (auto& e : fs::recursive_directory_iterator(dir_))
      fs::permissions(e.path(), fs::perms::owner_write, fs::perm_options::add);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& rel) const { return (dir_ / "mav0" / rel).string(); }
  void write(const std::string& rel, const std::string& text) const { std::ofstream(path(rel)) << text; }
  void append(const std::string& rel, const std::string& text) const {
    std::ofstream(path(rel), std::ios::app) << text;
  }
  /// Runs `f`, expects an InputError whose message contains every needle.
  template <typename F>
  void expectError(F f, std::initializer_list<std::string> needles) {
    try {
      f();
      ADD_FAILURE() << "no error raised";
    } catch (const InputError& e) {
      for (const auto& n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
    }
  }
  static void drainImu(const std::string& file) {
    ImuCsvReader r(file);
    ImuSample s;
    while (r.next(s)) {
    }
  }
  fs::path dir_;
};

const char* kImuHeader =
    "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
    "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";

TEST_F(BadInput, TruncatedImuRow) {
  write("imu0/data.csv", std::string(kImuHeader) + "1000,0,0,0,0,0,9.81\n2000,0,0,0,0,0\n");
  expectError([&] { drainImu(path("imu0/data.csv")); }, {"imu0/data.csv:3", "truncated"});
}

TEST_F(BadInput, NonNumericField) {
  write("imu0/data.csv", std::string(kImuHeader) + "1000,0,0,0,0,0,9.81\n2000,0,abc,0,0,0,9.81\n");
  expectError([&] { drainImu(path("imu0/data.csv")); }, {"imu0/data.csv:3", "w_y", "abc"});
}

TEST_F(BadInput, NanField) {
  write("imu0/data.csv", std::string(kImuHeader) + "1000,0,0,0,0,nan,9.81\n");
  expectError([&] { drainImu(path("imu0/data.csv")); }, {"imu0/data.csv:2", "non-finite"});
}

TEST_F(BadInput, NonMonotonicImuTime) {
  write("imu0/data.csv", std::string(kImuHeader) + "1000,0,0,0,0,0,9.81\n3000,0,0,0,0,0,9.81\n2000,0,0,0,0,0,9.81\n");
  expectError([&] { drainImu(path("imu0/data.csv")); }, {"imu0/data.csv:4", "does not increase"});
}

TEST_F(BadInput, NonMonotonicImageIndex) {
  append("cam0/data.csv", "1403715273262142976,1403715273262142976.png\n");
  expectError([&] { EurocDataset::open(dir_.string()); }, {"cam0/data.csv:8", "does not increase"});
}

TEST_F(BadInput, MissingImageIsReportedAndLoadingItNamesTheFile) {
  fs::remove(path("cam0/data/1403715273362142976.png"));
  const EurocDataset d = EurocDataset::open(dir_.string());
  ASSERT_FALSE(d.cam0()[2].exists);
  bool warned = false;
  for (const auto& w : d.warnings()) warned |= w.find("1403715273362142976.png") != std::string::npos;
  EXPECT_TRUE(warned);
  expectError([&] { loadMonoImage(d.cam0()[2].path, 752, 480); }, {"1403715273362142976.png", "missing"});
  // The player skips the frame rather than handing out an empty image.
  EurocPlayer player(d);
  EXPECT_EQ(player.framesTotal(), 5u);
}

TEST_F(BadInput, PlayerReportsAnUnreadableFrameAtItsTurnAndLosesNoImu) {
  // The player decodes a frame one event early (for real-time replay); an
  // error must still come from the next() of that frame, after every IMU
  // sample up to it, and the stream must go on after it.
  std::ofstream(path("cam0/data/1403715273312143104.png")) << "not a png at all";  // frame 2 of 6
  const EurocDataset d = EurocDataset::open(dir_.string());
  EurocPlayer player(d);
  EurocPlayer::Event e;
  int imu = 0, frames = 0, errors = 0;
  int64_t last_imu_t = INT64_MIN;
  for (;;) {
    try {
      if (!player.next(e)) break;
    } catch (const InputError& err) {
      ++errors;
      EXPECT_NE(std::string(err.what()).find("1403715273312143104.png"), std::string::npos) << err.what();
      EXPECT_EQ(last_imu_t, 1403715273312143104LL);  // the sample with the frame's stamp came first
      continue;
    }
    if (e.kind == EurocPlayer::Event::Kind::kImu) {
      ++imu;
      last_imu_t = e.imu.t_ns;
    } else {
      ++frames;
      EXPECT_EQ(e.stereo.t_ns, last_imu_t);
      EXPECT_EQ(e.stereo.cam0.cols, 752);
    }
  }
  EXPECT_EQ(errors, 1);
  EXPECT_EQ(frames, 5);
  EXPECT_EQ(imu, 600);
}

TEST_F(BadInput, CorruptAndWrongSizeImages) {
  std::ofstream(path("cam0/data/1403715273262142976.png")) << "not a png at all";
  expectError([&] { loadMonoImage(path("cam0/data/1403715273262142976.png"), 752, 480); },
              {"1403715273262142976.png", "cannot decode"});
  cv::imwrite(path("cam0/data/1403715273312143104.png"), cv::Mat(100, 120, CV_8UC1, cv::Scalar(7)));
  expectError([&] { loadMonoImage(path("cam0/data/1403715273312143104.png"), 752, 480); }, {"120x100", "752x480"});
  cv::imwrite(path("cam0/data/1403715273362142976.png"), cv::Mat(480, 752, CV_16UC1, cv::Scalar(7)));
  expectError([&] { loadMonoImage(path("cam0/data/1403715273362142976.png"), 752, 480); }, {"8-bit"});
}

TEST_F(BadInput, UnknownDistortionModel) {
  std::ifstream in(path("cam1/sensor.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("radial-tangential"), 17, "double-sphere");
  write("cam1/sensor.yaml", text);
  expectError([&] { EurocDataset::open(dir_.string()); }, {"cam1/sensor.yaml", "double-sphere"});
}

TEST_F(BadInput, MissingFoldersAndFiles) {
  expectError([&] { EurocDataset::open((dir_ / "nope").string()); }, {"nope", "does not exist"});
  fs::remove(path("imu0/data.csv"));
  expectError([&] { EurocDataset::open(dir_.string()); }, {"imu0/data.csv"});
  fs::remove_all(path("cam1"));
  expectError([&] { EurocDataset::open(dir_.string()); }, {"cam1", "missing"});
}

TEST_F(BadInput, AcceptsCrlfAndHeaderWithSpaces) {
  write("imu0/data.csv",
        "#timestamp [ns], w_RS_S_x [rad s^-1], w_RS_S_y [rad s^-1], w_RS_S_z [rad s^-1], a_RS_S_x [m s^-2], "
        "a_RS_S_y [m s^-2], a_RS_S_z [m s^-2]\r\n1000, 0.1, 0.2, 0.3, 0.0, 0.0, 9.81\r\n2000,0.1,0.2,0.3,0,0,9.81\r\n");
  ImuCsvReader r(path("imu0/data.csv"));
  ImuSample s;
  ASSERT_TRUE(r.next(s));
  EXPECT_EQ(s.t_ns, 1000);
  EXPECT_DOUBLE_EQ(s.gyro_radps.z(), 0.3);
  ASSERT_TRUE(r.next(s));
  EXPECT_DOUBLE_EQ(s.acc_mps2.z(), 9.81);
  EXPECT_FALSE(r.next(s));
}

TEST_F(BadInput, UnsynchronizedStereoRowsArePairedWithinTolerance) {
  // Shift one right stamp by 1 ms (paired) and another by 10 ms (unpaired).
  write("cam1/data.csv",
        "#timestamp [ns],filename\n"
        "1403715273263142976,1403715273262142976.png\n"
        "1403715273322143104,1403715273312143104.png\n");
  const EurocDataset d = EurocDataset::open(dir_.string());
  const auto pairs = d.stereoPairs();
  ASSERT_EQ(pairs.size(), 6u);
  EXPECT_TRUE(pairs[0].cam1.has_value());
  EXPECT_FALSE(pairs[1].cam1.has_value());
  EXPECT_FALSE(pairs[2].cam1.has_value());
}

TEST_F(BadInput, ImuReaderNamesTheFaultOfABadRowAndGoesOnAfterIt) {
  write("imu0/data.csv", std::string(kImuHeader) +
                             "1000,0,0,0,0,0,9.81\n"
                             "2000,nan,0,0,0,0,9.81\n"  // line 3: non-finite
                             "1500,0,0,0,0,0,9.81\n"    // line 4: after 1000 (the NaN row did not count)
                             "1500,0,0,0,0,0,9.81\n"    // line 5: duplicate of line 4
                             "3000,0,0,0,0\n"           // line 6: truncated
                             "4000,0,0,0,0,0,9.81\n");
  ImuCsvReader r(path("imu0/data.csv"));
  std::vector<int64_t> got;
  std::vector<std::pair<InputFault, std::string>> errors;
  ImuSample s;
  for (;;) {
    try {
      if (!r.next(s)) break;
      got.push_back(s.t_ns);
    } catch (const InputError& e) {
      errors.emplace_back(e.fault(), e.what());
    }
  }
  EXPECT_EQ(got, (std::vector<int64_t>{1000, 1500, 4000}));
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0].first, InputFault::kNonFinite);
  EXPECT_NE(errors[0].second.find("imu0/data.csv:3: non-finite w_x: 'nan'"), std::string::npos) << errors[0].second;
  EXPECT_EQ(errors[1].first, InputFault::kOutOfOrder);
  EXPECT_NE(errors[1].second.find("imu0/data.csv:5: timestamp 1500 does not increase (previous 1500)"),
            std::string::npos)
      << errors[1].second;
  EXPECT_EQ(errors[2].first, InputFault::kMalformed);
  EXPECT_NE(errors[2].second.find("imu0/data.csv:6: expected 7 columns"), std::string::npos) << errors[2].second;
}

TEST_F(BadInput, ImageErrorsCarryTheirFault) {
  std::ofstream(path("cam0/data/1403715273262142976.png")) << "not a png at all";
  try {
    loadMonoImage(path("cam0/data/1403715273262142976.png"), 752, 480);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.fault(), InputFault::kUndecodable);
  }
  cv::imwrite(path("cam0/data/1403715273312143104.png"), cv::Mat(100, 120, CV_8UC1, cv::Scalar(7)));
  try {
    loadMonoImage(path("cam0/data/1403715273312143104.png"), 752, 480);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.fault(), InputFault::kWrongFormat);
    EXPECT_NE(std::string(e.what()).find("image is 120x100, calibration says 752x480"), std::string::npos);
  }
  try {
    EurocDataset::open((dir_ / "nope").string());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.fault(), InputFault::kUnspecified);  // the whole input is unusable: not an item to drop
  }
}

}  // namespace
}  // namespace lmsckf
