// Calibration sources (--calib): a EuRoC folder, Kalibr files, the lmsckf
// single-file YAML, "euroc"; and the transport-free graph form (CameraInfo,
// static transforms, CalibrationAssembler).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>

#include "common/error.h"
#include "common/test_paths.h"
#include "dataset/calibration.h"
#include "dataset/calibration_assembler.h"
#include "dataset/calibration_source.h"
#include "dataset/camera_info.h"
#include "dataset/kalibr_calibration.h"

namespace lmsckf {
namespace {

namespace fs = std::filesystem;

std::string excerpt() {
  return test::testDataDir() + "/euroc_v101_excerpt";
}
std::string kalibrDir() {
  return test::testDataDir() + "/kalibr_euroc";
}

double maxDiff(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

void expectSameCamera(const CameraModel& a, const CameraModel& b) {
  EXPECT_EQ(a.width(), b.width());
  EXPECT_EQ(a.height(), b.height());
  EXPECT_EQ(a.distortionModel(), b.distortionModel());
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(a.intrinsics()(i), b.intrinsics()(i)) << i;
    EXPECT_DOUBLE_EQ(a.distortion()(i), b.distortion()(i)) << i;
  }
}

void expectSameCalibration(const StereoCalibration& a, const StereoCalibration& b, double tol) {
  expectSameCamera(a.cam0.model, b.cam0.model);
  expectSameCamera(a.cam1.model, b.cam1.model);
  EXPECT_LE(maxDiff(a.T_C0_I(), b.T_C0_I()), tol);
  EXPECT_LE(maxDiff(a.T_C1_I(), b.T_C1_I()), tol);
  EXPECT_LE(maxDiff(a.cam0.T_B_C, b.cam0.T_B_C), tol);
  EXPECT_LE(maxDiff(a.cam1.T_B_C, b.cam1.T_B_C), tol);
  EXPECT_LE(maxDiff(a.imu.T_B_I, b.imu.T_B_I), tol);
  EXPECT_DOUBLE_EQ(a.imu.rate_hz, b.imu.rate_hz);
  EXPECT_DOUBLE_EQ(a.imu.gyro_noise_density, b.imu.gyro_noise_density);
  EXPECT_DOUBLE_EQ(a.imu.gyro_random_walk, b.imu.gyro_random_walk);
  EXPECT_DOUBLE_EQ(a.imu.acc_noise_density, b.imu.acc_noise_density);
  EXPECT_DOUBLE_EQ(a.imu.acc_random_walk, b.imu.acc_random_walk);
}

/// Runs f, expects an InputError whose message contains every piece.
void expectError(const std::function<void()>& f, const std::vector<std::string>& pieces) {
  try {
    f();
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    for (const auto& p : pieces) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

class CalibrationFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("lmsckf_calib_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  /// The bundled camchain with `from` replaced by `to` (a regex), written to dir_.
  std::string editedCamchain(const std::string& from, const std::string& to) {
    std::ifstream in(kalibrDir() + "/camchain-imucam.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string out = (dir_ / "camchain-imucam.yaml").string();
    std::ofstream(out) << std::regex_replace(text, std::regex(from), to, std::regex_constants::format_first_only);
    fs::copy_file(kalibrDir() + "/imu.yaml", dir_ / "imu.yaml", fs::copy_options::overwrite_existing);
    return out;
  }
  fs::path dir_;
};

TEST_F(CalibrationFiles, KalibrCamchainOfEurocGivesTheFolderCalibration) {
  const StereoCalibration folder = loadStereoCalibration(excerpt());
  const StereoCalibration kalibr =
      loadKalibrCalibration(kalibrDir() + "/camchain-imucam.yaml", kalibrDir() + "/imu.yaml");
  expectSameCalibration(folder, kalibr, 1e-12);
  EXPECT_EQ(kalibr.cam0.name, "cam0");
  EXPECT_EQ(kalibr.cam1.name, "cam1");
  EXPECT_DOUBLE_EQ(kalibr.cam0.model.fu(), 458.654);
  EXPECT_DOUBLE_EQ(kalibr.imu.gyro_noise_density, 1.6968e-4);
  EXPECT_EQ(calibrationDifference(folder, kalibr), "");
}

TEST_F(CalibrationFiles, LoadCalibrationTellsTheFormatsApart) {
  const StereoCalibration folder = loadStereoCalibration(excerpt());
  expectSameCalibration(folder, loadCalibration(excerpt()), 0.0);
  expectSameCalibration(folder, loadCalibration(excerpt() + "/mav0"), 0.0);
  // imu.yaml found beside the camchain, or named explicitly.
  expectSameCalibration(folder, loadCalibration(kalibrDir() + "/camchain-imucam.yaml"), 1e-12);
  expectSameCalibration(folder, loadCalibration(kalibrDir() + "/camchain-imucam.yaml," + kalibrDir() + "/imu.yaml"),
                        1e-12);
  // The single-file format round-trips every double.
  const std::string one = (dir_ / "calib.yaml").string();
  writeCalibrationFile(one, folder);
  expectSameCalibration(folder, loadCalibration(one), 1e-15);
  expectSameCalibration(eurocDefaultCalibration(), loadCalibration("euroc"), 0.0);
  // The embedded values are the folder's.
  EXPECT_EQ(calibrationDifference(folder, eurocDefaultCalibration()), "");
}

TEST_F(CalibrationFiles, KalibrImuYamlNestedUnderImu0WithBodyTransform) {
  const std::string imu = (dir_ / "imu-run.yaml").string();
  std::ofstream(imu) << "imu0:\n  T_i_b:\n  - [1.0, 0.0, 0.0, 0.5]\n  - [0.0, 1.0, 0.0, 0.0]\n"
                        "  - [0.0, 0.0, 1.0, 0.0]\n  - [0.0, 0.0, 0.0, 1.0]\n"
                        "  accelerometer_noise_density: 0.01\n  accelerometer_random_walk: 0.0002\n"
                        "  gyroscope_noise_density: 0.001\n  gyroscope_random_walk: 4.0e-06\n"
                        "  model: calibrated\n  rostopic: /imu0\n  time_offset: 0.0\n  update_rate: 400.0\n";
  const ImuCalibration c = loadKalibrImu(imu);
  EXPECT_DOUBLE_EQ(c.rate_hz, 400.0);
  EXPECT_DOUBLE_EQ(c.gyro_noise_density, 0.001);
  EXPECT_DOUBLE_EQ(c.acc_random_walk, 0.0002);
  EXPECT_DOUBLE_EQ(c.T_B_I.translation().x(), -0.5);  // T_B_I = T_i_b^-1
}

TEST_F(CalibrationFiles, ErrorsNameTheFileAndTheKey) {
  const std::string no_k = editedCamchain("  intrinsics: \\[458", "  intrinsix: [458");
  expectError([&] { loadCalibration(no_k); }, {no_k, "(cam0)", "missing key 'intrinsics'"});
  const std::string omni = editedCamchain("camera_model: pinhole", "camera_model: omni");
  expectError([&] { loadCalibration(omni); }, {omni, "(cam0)", "camera_model 'omni'"});
  const std::string shift = editedCamchain("timeshift_cam_imu: 0.0", "timeshift_cam_imu: 0.02");
  expectError([&] { loadCalibration(shift); }, {shift, "(cam0)", "timeshift_cam_imu"});
  const std::string skew = editedCamchain("-0.11007380812711662", "-0.2");
  expectError([&] { loadCalibration(skew); }, {skew, "(cam1)", "T_cn_cnm1", "disagrees"});
  const std::string rows = editedCamchain("  - \\[0.0, 0.0, 0.0, 1.0\\]\n", "");
  expectError([&] { loadCalibration(rows); }, {rows, "(cam0)", "T_cam_imu", "4 rows"});
  fs::remove(dir_ / "imu.yaml");
  expectError([&] { loadCalibration(rows); }, {rows, "imu.yaml"});
  const std::string bad_imu = (dir_ / "imu.yaml").string();
  std::ofstream(bad_imu) << "gyroscope_noise_density: 1e-4\ngyroscope_random_walk: 1e-5\n"
                            "accelerometer_noise_density: -2e-3\naccelerometer_random_walk: 3e-3\nupdate_rate: 200\n";
  expectError([&] { loadCalibration(kalibrDir() + "/camchain-imucam.yaml," + bad_imu); },
              {bad_imu, "accelerometer_noise_density", "positive"});

  const std::string one = (dir_ / "calib.yaml").string();
  writeCalibrationFile(one, eurocDefaultCalibration());
  { std::ofstream(one, std::ios::app) << "cam2: {}\n"; }
  expectError([&] { loadCalibration(one); }, {one, "unknown key 'cam2'"});
  std::ofstream(one) << "cam0: {T_BS: {rows: 4, cols: 4, data: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}, "
                        "resolution: [752, 480], intrinsics: [1, 1, 1, 1], distortion_model: radtan, "
                        "distortion_coefficients: [0, 0, 0, 0], focal: 3}\n";
  expectError([&] { loadCalibration(one); }, {one, "(cam0)", "unknown key 'focal'"});
  expectError([&] { loadCalibration((dir_ / "none.yaml").string()); }, {"none.yaml", "does not exist"});
}

TEST(CameraInfoForm, RoundTripsTheEurocCameras) {
  const StereoCalibration c = loadStereoCalibration(excerpt());
  const CameraInfo info = toCameraInfo(c.cam0.model, "cam0");
  EXPECT_EQ(info.distortion_model, "plumb_bob");
  ASSERT_EQ(info.d.size(), 5u);
  EXPECT_DOUBLE_EQ(info.d[0], -0.28340811);
  EXPECT_DOUBLE_EQ(info.d[4], 0.0);
  EXPECT_DOUBLE_EQ(info.k[0], 458.654);
  EXPECT_DOUBLE_EQ(info.k[2], 367.215);
  EXPECT_DOUBLE_EQ(info.k[4], 457.296);
  EXPECT_DOUBLE_EQ(info.k[5], 248.375);
  EXPECT_DOUBLE_EQ(info.p[0], 458.654);
  EXPECT_DOUBLE_EQ(info.p[10], 1.0);
  EXPECT_EQ(info.width, 752u);
  EXPECT_EQ(info.height, 480u);
  expectSameCamera(c.cam0.model, cameraModelFromInfo(info, "t"));
  const CameraModel fisheye(640, 400, Eigen::Vector4d(300, 301, 320, 200), DistortionModel::kEquidistant,
                            Eigen::Vector4d(0.1, -0.02, 0.003, -0.0004));
  const CameraInfo fi = toCameraInfo(fisheye, "cam1");
  EXPECT_EQ(fi.distortion_model, "equidistant");
  expectSameCamera(fisheye, cameraModelFromInfo(fi, "t"));
}

TEST(CameraInfoForm, RejectsWhatIsNotACalibratedCamera) {
  const CameraInfo good = toCameraInfo(eurocDefaultCalibration().cam0.model, "cam0");
  auto with = [&](const std::function<void(CameraInfo&)>& f) {
    CameraInfo c = good;
    f(c);
    return c;
  };
  expectError([&] { cameraModelFromInfo(with([](CameraInfo& c) { c.k.fill(0.0); }), "/cam0/camera_info"); },
              {"/cam0/camera_info", "uncalibrated"});
  expectError([&] { cameraModelFromInfo(with([](CameraInfo& c) { c.d[4] = 0.01; }), "s"); }, {"k3"});
  expectError(
      [&] { cameraModelFromInfo(with([](CameraInfo& c) { c.distortion_model = "rational_polynomial"; }), "s"); },
      {"rational_polynomial"});
  expectError([&] { cameraModelFromInfo(with([](CameraInfo& c) { c.d.resize(3); }), "s"); }, {"5 coefficients"});
  expectError([&] { cameraModelFromInfo(with([](CameraInfo& c) { c.k[1] = 0.5; }), "s"); }, {"skew"});
  expectError([&] { cameraModelFromInfo(with([](CameraInfo& c) { c.width = 0; }), "s"); }, {"zero"});
  expectError([&] { cameraModelFromInfo(with([](CameraInfo& c) { c.k[2] = std::nan(""); }), "s"); }, {"non-finite"});
}

TEST(CalibrationAssembly, PiecesInAnyOrderGiveTheCalibration) {
  StereoCalibration c = loadStereoCalibration(excerpt());
  c.imu.T_B_I.translation() = Eigen::Vector3d(0.01, -0.02, 0.03);  // a body frame that is not the IMU's
  CalibrationAssembler a;
  EXPECT_EQ(a.missing(), "cam0 camera_info, cam1 camera_info, tf imu0->cam0, tf imu0->cam1, imu noise");
  const auto tfs = calibrationTransforms(c);
  ASSERT_EQ(tfs.size(), 3u);
  EXPECT_EQ(tfs[1].parent, "imu0");
  EXPECT_EQ(tfs[1].child, "cam0");
  EXPECT_LE(maxDiff(tfs[1].T_parent_child, c.T_C0_I().inverse()), 1e-15);
  a.setImuNoise(c.imu);
  a.setCameraInfo(1, toCameraInfo(c.cam1.model, "cam1"), "s");
  FrameTransform cam0_to_imu = tfs[1];  // given the other way round
  std::swap(cam0_to_imu.parent, cam0_to_imu.child);
  cam0_to_imu.T_parent_child = cam0_to_imu.T_parent_child.inverse();
  EXPECT_TRUE(a.setTransform(cam0_to_imu));
  EXPECT_FALSE(a.setTransform({"map", "odom", Eigen::Isometry3d::Identity()}));
  EXPECT_EQ(a.missing(), "cam0 camera_info, tf imu0->cam1");
  EXPECT_THROW(a.calibration(), std::logic_error);
  a.setCameraInfo(0, toCameraInfo(c.cam0.model, "cam0"), "s");
  for (const auto& t : tfs) a.setTransform(t);
  ASSERT_TRUE(a.complete());
  const StereoCalibration got = a.calibration();
  expectSameCalibration(c, got, 1e-12);
  EXPECT_EQ(calibrationDifference(c, got), "");

  CameraInfo smaller = toCameraInfo(c.cam0.model, "cam0");
  smaller.width = 640;
  expectError([&] { a.setCameraInfo(0, smaller, "/cam0/camera_info"); }, {"/cam0/camera_info", "640x480", "752x480"});
}

TEST(CalibrationAssembly, DifferenceNamesWhatChanged) {
  const StereoCalibration a = eurocDefaultCalibration();
  StereoCalibration b = a;
  b.cam0.model = CameraModel(752, 480, Eigen::Vector4d(460.0, 457.296, 367.215, 248.375),
                             DistortionModel::kRadialTangential, a.cam0.model.distortion());
  EXPECT_EQ(calibrationDifference(a, b), "cam0 fu 458.654 -> 460");
  b = a;
  b.cam1.T_B_C.translation().x() += 0.001;
  EXPECT_NE(calibrationDifference(a, b).find("T_cam1_imu differs"), std::string::npos);
  b = a;
  b.imu.gyro_noise_density = 2e-4;
  EXPECT_EQ(calibrationDifference(a, b), "imu gyroscope_noise_density 0.00016968 -> 0.0002");
  b = a;
  b.cam0.T_B_C.translation().x() += 1e-12;  // below the tolerance
  EXPECT_EQ(calibrationDifference(a, b), "");
}

}  // namespace
}  // namespace lmsckf
