// The written EuRoC folder: readable by the project's reader, deterministic
// per seed, dark episodes darken the images as the profile says, clear errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <sstream>

#include "common/error.h"
#include "common/test_paths.h"
#include "dataset/euroc_dataset.h"
#include "synth/generator.h"

namespace lmsckf::synth {
namespace {
namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("lmsckf_test_synth_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

SynthConfig clipConfig() {
  SynthConfig c;
  c.builtin = "circle";
  c.duration_s = 1.0;
  c.difficulty = "difficult";
  c.bright_lead_s = 0.2;
  c.seed = 11;
  c.threads = 2;
  return c;
}

TEST(SynthGenerate, OutputIsAEurocFolderTheReaderAccepts) {
  const fs::path out = freshDir("euroc");
  const GenerateSummary s = generate(clipConfig(), out.string());
  EXPECT_EQ(s.frames, 21u);
  EXPECT_EQ(s.imu_samples, 201u);
  EXPECT_GE(s.min_clearance_m, clipConfig().scene.clearance_m - 1e-9);

  const EurocDataset ds = EurocDataset::open(out.string());
  EXPECT_TRUE(ds.warnings().empty());
  ASSERT_EQ(ds.cam0().size(), 21u);
  ASSERT_EQ(ds.stereoPairs().size(), 21u);
  const StereoCalibration def = eurocDefaultCalibration();
  EXPECT_LT((ds.calibration().cam0.T_B_C.matrix() - def.cam0.T_B_C.matrix()).norm(), 1e-9);
  EXPECT_LT((ds.calibration().cam1.model.distortion() - def.cam1.model.distortion()).norm(), 1e-12);
  EXPECT_NEAR(ds.calibration().imu.gyro_noise_density, def.imu.gyro_noise_density, 1e-12);
  const cv::Mat img = loadMonoImage(ds.cam0()[3].path, 752, 480);
  EXPECT_EQ(img.type(), CV_8UC1);

  // Camera stamps are every 10th IMU stamp (EuRoC alignment).
  ImuCsvReader imu = ds.openImu();
  ImuSample sample;
  std::vector<int64_t> imu_ns;
  while (imu.next(sample)) imu_ns.push_back(sample.t_ns);
  ASSERT_EQ(imu_ns.size(), 201u);
  for (size_t k = 0; k < ds.cam0().size(); ++k) EXPECT_EQ(ds.cam0()[k].t_ns, imu_ns[10 * k]);

  ASSERT_TRUE(ds.hasGroundTruth());
  const GroundTruth gt = ds.loadGroundTruth();
  EXPECT_TRUE(gt.has_velocity_and_biases);
  ASSERT_EQ(gt.samples.size(), 201u);
  EXPECT_GT(gt.samples[0].gyro_bias_radps.norm(), 0.01);  // realistic non-zero bias
  EXPECT_TRUE(fs::exists(out / "mav0/body.yaml"));
  EXPECT_TRUE(fs::exists(out / "mav0/light_profile.csv"));

  // The lead's info tool accepts it too.
  const fs::path tool = fs::path(test::binDir()) / "lmsckf_dataset_info";
  if (fs::exists(tool)) {
    const std::string cmd = tool.string() + " " + out.string() + " > /dev/null 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
  }
  fs::remove_all(out);
}

TEST(SynthGenerate, TimeOffsetShiftsTheCameraStampsNotTheImages) {
  // t_d = +10 ms: a frame exposed at IMU stamp t is written with stamp t - 10 ms (stamp + t_d = IMU time); its
  // pixels are those of the frame exposed at t without an offset. IMU and ground truth do not move.
  const fs::path plain = freshDir("td_plain"), shifted = freshDir("td_shifted");
  SynthConfig cfg = clipConfig();
  cfg.duration_s = 0.5;
  generate(cfg, plain.string());
  cfg.time_offset_ms = 10.0;
  generate(cfg, shifted.string());
  const EurocDataset a = EurocDataset::open(plain.string()), b = EurocDataset::open(shifted.string());
  EXPECT_TRUE(b.warnings().empty());
  ASSERT_EQ(a.cam0().size(), 11u);
  ASSERT_EQ(b.cam0().size(), a.cam0().size());
  ImuCsvReader imu = b.openImu();
  ImuSample sample;
  std::vector<int64_t> imu_ns;
  while (imu.next(sample)) imu_ns.push_back(sample.t_ns);
  ASSERT_EQ(imu_ns.size(), 101u);
  for (size_t k = 0; k < b.cam0().size(); ++k) {
    EXPECT_EQ(b.cam0()[k].t_ns + 10'000'000, imu_ns[10 * k]);
    EXPECT_EQ(b.cam0()[k].t_ns + 10'000'000, a.cam0()[k].t_ns);
    EXPECT_EQ(readAll(b.cam0()[k].path), readAll(a.cam0()[k].path)) << "frame " << k;
    EXPECT_EQ(readAll(b.cam1()[k].path), readAll(a.cam1()[k].path)) << "frame " << k;
  }
  EXPECT_EQ(readAll(shifted / "mav0/imu0/data.csv"), readAll(plain / "mav0/imu0/data.csv"));
  EXPECT_EQ(readAll(shifted / "mav0/state_groundtruth_estimate0/data.csv"),
            readAll(plain / "mav0/state_groundtruth_estimate0/data.csv"));
  const SyntheticWorld world(cfg);
  EXPECT_EQ(world.timeOffsetNs(), 10'000'000);
  EXPECT_DOUBLE_EQ(world.captureSeconds(world.frameStamps()[3]), world.toSeconds(world.imuStamps()[30]));
  fs::remove_all(plain);
  fs::remove_all(shifted);
}

TEST(SynthConfig, TimeOffsetKeyIsReadAndChecked) {
  EXPECT_DOUBLE_EQ(SynthConfig::fromYaml(ConfigNode::parse("time_offset_ms: -7.5")).time_offset_ms, -7.5);
  try {
    SynthConfig::fromYaml(ConfigNode::parse("time_offset_ms: 500", "s.yaml"));
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "s.yaml: time_offset_ms: must be in [-100, 100], got 500");
  }
  SynthConfig c;
  c.time_offset_ms = -250.0;  // the command line's --time-offset-ms bypasses the YAML range
  EXPECT_THROW(c.validate(), ConfigError);
}

TEST(SynthGenerate, SameSeedGivesByteIdenticalOutput) {
  const fs::path a = freshDir("seed_a"), b = freshDir("seed_b"), c = freshDir("seed_c");
  SynthConfig cfg = clipConfig();
  cfg.duration_s = 0.5;
  generate(cfg, a.string());
  cfg.threads = 1;  // thread count must not matter either
  generate(cfg, b.string());
  cfg.seed = 12;
  generate(cfg, c.string());
  size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    EXPECT_EQ(readAll(e.path()), readAll(b / rel)) << rel;
    ++files;
  }
  EXPECT_GE(files, 2u * 11u + 8u);
  EXPECT_NE(readAll(a / "mav0/imu0/data.csv"), readAll(c / "mav0/imu0/data.csv"));
  for (const auto& d : {a, b, c}) fs::remove_all(d);
}

TEST(SynthGenerate, DarkEpisodesDarkenTheImagesAsTheProfileSays) {
  // The demo trajectory stands still for 2 s, so the view is fixed and the
  // mean grey can only change with the light.
  SynthConfig cfg;
  cfg.builtin = "demo";
  cfg.duration_s = 2.0;
  cfg.difficulty = "difficult";
  cfg.bright_lead_s = 0.1;
  cfg.seed = 3;
  const SyntheticWorld world(cfg);
  ASSERT_FALSE(world.light().episodes().empty());
  std::vector<double> ratios;
  double min_factor = 1.0;
  const double black = cfg.sensor.black_level_dn;
  double bright_mean = 0.0;
  for (size_t k = 0; k < world.frameStamps().size(); k += 4) {
    const double f = world.illumination(k);
    const StereoImages st = world.renderStereo(k);
    const double m0 = cv::mean(st.cam0)[0], m1 = cv::mean(st.cam1)[0];
    ratios.push_back((m0 - black) / f);
    ratios.push_back((m1 - black) / f);
    min_factor = std::min(min_factor, f);
    if (k == 0) bright_mean = m0;
  }
  ASSERT_LT(min_factor, 0.1) << "the seed should give a deep episode inside the still phase";
  EXPECT_GT(bright_mean, 60.0);  // normal light: a well exposed frame
  const double ref = ratios[0];
  for (double r : ratios) EXPECT_NEAR(r / ref, 1.0, 0.12);  // cam1 sees almost the same view
}

TEST(SynthGenerate, ClearErrorsForBadInput) {
  const fs::path out = freshDir("errors");
  fs::create_directories(out);
  { std::ofstream(out / "something.txt") << "x"; }
  SynthConfig cfg = clipConfig();
  cfg.duration_s = 0.2;
  EXPECT_THROW(generate(cfg, out.string()), InputError);  // non-empty without force
  cfg.force = true;
  EXPECT_NO_THROW(generate(cfg, out.string()));
  EXPECT_TRUE(fs::exists(out / "something.txt"));  // only mav0 is replaced

  SynthConfig bad = clipConfig();
  bad.traj_file = "/nonexistent/trajectory.txt";
  try {
    SyntheticWorld w(bad);
    FAIL() << "no error for a missing trajectory";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/trajectory.txt"), std::string::npos);
  }
  // A window outside the trajectory (a TUM file of 3 s).
  const fs::path tum = out / "short.txt";
  {
    std::ofstream f(tum);
    for (int k = 0; k <= 600; ++k) f << 100.0 + k * 0.005 << " " << 0.001 * k << " 0 1 0 0 0 1\n";
  }
  SynthConfig win = clipConfig();
  win.traj_file = tum.string();
  win.start_s = 1.0;
  win.duration_s = 5.0;
  try {
    SyntheticWorld w(win);
    FAIL() << "no error for a window outside the trajectory";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("outside the trajectory"), std::string::npos);
  }
  win.duration_s = 1.0;
  EXPECT_NO_THROW(SyntheticWorld w(win));
  fs::remove_all(out);
}

TEST(SynthConfig, FromYamlReadsAndRejectsUnknownKeys) {
  const SynthConfig c = SynthConfig::fromYaml(
      ConfigNode::parse("builtin: figure8\nduration_s: 3\ndifficulty: easy\nseed: 9\nimu: {noise: false}\n"
                        "sensor: {gain: 2.0}\nscene: {objects: 4}\n"));
  EXPECT_EQ(c.builtin, "figure8");
  EXPECT_DOUBLE_EQ(c.duration_s, 3.0);
  EXPECT_EQ(c.seed, 9u);
  EXPECT_FALSE(c.imu.noise);
  EXPECT_DOUBLE_EQ(c.sensor.gain, 2.0);
  EXPECT_EQ(c.scene.objects, 4);
  EXPECT_THROW(SynthConfig::fromYaml(ConfigNode::parse("duraton_s: 3\n")), ConfigError);
  EXPECT_THROW(SynthConfig::fromYaml(ConfigNode::parse("difficulty: hard\n")), ConfigError);
  EXPECT_THROW(SynthConfig::fromYaml(ConfigNode::parse("sensor: {gian: 1}\n")), ConfigError);
}

TEST(SynthGenerate, MissingTexturesFallBackToProcedural) {
  SynthConfig cfg = clipConfig();
  cfg.textures_dir = "/nonexistent/textures";
  cfg.duration_s = 0.2;
  const SyntheticWorld w(cfg);
  EXPECT_TRUE(w.textures().isProcedural());
  const StereoImages st = w.renderStereo(0);
  cv::Scalar mean, stddev;
  cv::meanStdDev(st.cam0, mean, stddev);
  EXPECT_GT(stddev[0], 10.0);  // textured, not flat
}

}  // namespace
}  // namespace lmsckf::synth

namespace lmsckf::synth {
namespace {

TEST(SynthConfig, ShippedParameterFileHoldsTheDefaults) {
  const SynthConfig c =
      SynthConfig::fromYaml(ConfigNode::loadFile(std::string(LMSCKF_SOURCE_DIR) + "/launch_cfg/params/synth.yaml"));
  const SynthConfig d;
  EXPECT_EQ(c.builtin, d.builtin);
  EXPECT_EQ(c.difficulty, d.difficulty);
  EXPECT_DOUBLE_EQ(c.imu.gyro_noise_density, d.imu.gyro_noise_density);
  EXPECT_DOUBLE_EQ(c.sensor.full_well_e, d.sensor.full_well_e);
  EXPECT_EQ(c.scene.objects, d.scene.objects);
}

}  // namespace
}  // namespace lmsckf::synth
