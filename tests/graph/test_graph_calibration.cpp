// The calibration on the graph (dds/calibration_topics.h), with real processes:
//  * a component started after the replay still gets the calibration (transient local);
//  * a calibration that changes mid-run is refused, named in the log, counted in the status;
//  * the one-host launch graph runs from a bag, its calibration given as Kalibr files,
//    and gives lmsckf_run's trajectory of the folder (<= 1 mm per pose; test_graph.cpp
//    holds the folder graph to the same reference).
// Per-test domain id from the pid, shared-memory transport (as test_graph.cpp).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <string>

#include "common/test_paths.h"
#include "dataset/calibration.h"
#include "dataset/kalibr_calibration.h"
#include "dds/calibration_topics.h"
#include "dds/component.h"
#include "dds/endpoint.h"
#include "dds/participant.h"
#include "dds/topics.h"
#include "graph/graph_test_support.h"
#include "graph/status_watcher.h"

namespace {

using namespace lmsckf::test::graph;
using namespace std::chrono_literals;
namespace ldds = lmsckf::dds;

class GraphCalibration : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* exe : {"lmsckf_gyro_bias_corrector", "lmsckf_replay"})
      if (!fs::exists(kBin + "/" + exe)) GTEST_SKIP() << exe << " not built";
    dir_ = fs::temp_directory_path() / ("lmsckf_graph_calib_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    domain_ = std::to_string(1 + (getpid() + 101) % 232);
    pc_.domain_id = std::stoi(domain_);
    pc_.transport = ldds::TransportMode::kShmOnly;
  }
  void TearDown() override {
    for (const Child& c : children_) stop(c);
    if (!HasFailure() && !dir_.empty()) fs::remove_all(dir_);
  }
  std::string log(const std::string& name) const { return (dir_ / (name + ".log")).string(); }
  Child corrector() {
    return spawn("lmsckf_gyro_bias_corrector",
                 {"--domain", domain_, "--transport", "shm", "--params", kParams, "--name", "gyro_bias_corrector"},
                 log("gyro_bias_corrector"));
  }
  static bool waitingForCalibration(const StatusWatcher::Status& s) { return s.state == "waiting for calibration"; }
  static bool hasCalibration(const StatusWatcher::Status& s) {
    return !s.state.empty() && s.state != "starting" && s.state != "stopped" && !waitingForCalibration(s);
  }
  fs::path dir_;
  std::string domain_;
  ldds::ParticipantConfig pc_;
  std::vector<Child> children_;
};

TEST_F(GraphCalibration, ComponentStartedAfterTheReplayGetsTheCalibration) {
  ldds::Participant participant(pc_);
  StatusWatcher statuses(participant);
  // The corrector is ready once its output has a reader: stand in for tracker and backend.
  ldds::Reader<lmsckf_msgs::msg::GyroBias> bias(
      participant, ldds::rosTopic(ldds::topic::kGyroBias), ldds::StreamQos::sensor(true, 400),
      [](const lmsckf_msgs::msg::GyroBias&, const ldds::fdds::SampleInfo&) {});
  // The replay publishes the calibration, then waits for the corrector to be ready.
  children_.push_back(spawn(
      "lmsckf_replay",
      {"--domain", domain_, "--transport", "shm", "--dataset", lmsckf::test::testDataDir() + "/euroc_v101_excerpt",
       "--rate", "4x", "--wait-for", "gyro_bias_corrector", "--no-progress"},
      log("replay")));
  ASSERT_EQ(statuses
                .waitFor(
                    "replay", [](const auto& s) { return s.state == "waiting for graph"; }, 30s)
                .state,
            "waiting for graph")
      << slurp(log("replay"));
  children_.push_back(corrector());
  const auto got = statuses.waitFor("gyro_bias_corrector", hasCalibration, 30s);
  ASSERT_FALSE(got.state.empty()) << slurp(log("gyro_bias_corrector"));
  EXPECT_EQ(got.details.at("calibration"), "graph");
  EXPECT_EQ(reap(children_[0], 60s), 0) << slurp(log("replay"));
  EXPECT_NE(slurp(log("gyro_bias_corrector")).find("calibration received from the graph"), std::string::npos);
}

TEST_F(GraphCalibration, ACalibrationThatChangesMidRunIsRefused) {
  ldds::Participant participant(pc_);
  StatusWatcher statuses(participant);
  children_.push_back(corrector());
  const auto waiting = statuses.waitFor("gyro_bias_corrector", waitingForCalibration, 30s);
  ASSERT_EQ(waiting.state, "waiting for calibration") << slurp(log("gyro_bias_corrector"));
  EXPECT_EQ(waiting.details.at("calibration_missing"),
            "cam0 camera_info, cam1 camera_info, tf imu0->cam0, tf imu0->cam1, imu noise");

  ldds::ComponentOptions opt;
  opt.name = "calibration_test";
  ldds::CalibrationPublisher publisher(participant, opt);
  const lmsckf::StereoCalibration calib =
      lmsckf::loadStereoCalibration(lmsckf::test::testDataDir() + "/euroc_v101_excerpt");
  publisher.publish(calib, 1'000'000'000);
  ASSERT_FALSE(statuses.waitFor("gyro_bias_corrector", hasCalibration, 30s).state.empty())
      << slurp(log("gyro_bias_corrector"));

  lmsckf::StereoCalibration changed = calib;
  changed.cam0.model = lmsckf::CameraModel(752, 480, Eigen::Vector4d(460.0, 457.296, 367.215, 248.375),
                                           lmsckf::DistortionModel::kRadialTangential, calib.cam0.model.distortion());
  publisher.publish(changed, 2'000'000'000);
  const auto refused = statuses.waitFor(
      "gyro_bias_corrector", [](const auto& s) { return s.details.count("calibration_refused") > 0; }, 30s);
  ASSERT_FALSE(refused.state.empty()) << slurp(log("gyro_bias_corrector"));
  EXPECT_EQ(refused.details.at("calibration_refused"), "1");  // one change: cam0's camera_info
  EXPECT_EQ(waitpid(children_[0].pid, nullptr, WNOHANG), 0) << "the component must keep running";
  stop(children_[0]);
  children_[0].pid = -1;
  EXPECT_NE(slurp(log("gyro_bias_corrector"))
                .find("calibration changed mid-run on rt/cam0/camera_info stamp 2.000000000 (cam0 fu 458.654 -> 460): "
                      "refused, keeping the calibration this component started with"),
            std::string::npos)
      << slurp(log("gyro_bias_corrector"));
}

TEST_F(GraphCalibration, OneHostGraphFromABagWithKalibrCalibrationGivesTheFolderTrajectory) {
  for (const char* exe : {"lmsckf_launch", "lmsckf_folder_to_bag", "lmsckf_stereo_enhancer", "lmsckf_feature_tracker",
                          "lmsckf_msckf_backend", "lmsckf_odom_listener", "lmsckf_run", "lmsckf_synth"})
    if (!fs::exists(kBin + "/" + exe)) GTEST_SKIP() << exe << " not built";
  const std::string clip = (dir_ / "clip").string(), bag = (dir_ / "clip.bag").string();
  ASSERT_EQ(makeClip(clip, log("synth")), "");
  ASSERT_EQ(runCommand({kBin + "/lmsckf_folder_to_bag", "--dataset", clip, "--out", bag}, log("to_bag")), 0)
      << slurp(log("to_bag"));
  // The bag carries no calibration: give the clip's as Kalibr files.
  const std::string camchain = (dir_ / "camchain-imucam.yaml").string();
  lmsckf::writeKalibrCalibration(camchain, (dir_ / "imu.yaml").string(), lmsckf::loadStereoCalibration(clip));
  const std::string ref = (dir_ / "ref.tum").string();
  ASSERT_EQ(runReference(clip, ref, log("run")), "");
  const auto expected = readTum(ref);
  ASSERT_GT(expected.size(), 10u);

  const std::string got = (dir_ / "graph.tum").string();
  Child launch =
      spawn("lmsckf_launch",
            {kSrc + "/launch_cfg/one_host.yaml", "--domain", domain_, "--drain-s", "2", "--set", "dataset=" + bag,
             "--set", "calib=" + camchain, "--set", "rate=lossless", "--set", "tum=" + got},
            log("launch"));
  EXPECT_EQ(reap(launch, 150s), 0) << slurp(log("launch"));
  const std::string out = slurp(log("launch"));
  EXPECT_NE(out.find("replay summary: lossless, "), std::string::npos) << out;
  EXPECT_NE(out.find("dropped 0,"), std::string::npos) << out;
  EXPECT_NE(out.find("ack timeouts 0"), std::string::npos) << out;
  EXPECT_EQ(out.find("calibration changed"), std::string::npos) << out;
  const auto actual = readTum(got);
  ASSERT_EQ(actual.size(), expected.size()) << out;
  const TrajectoryDiff diff = comparePositions(expected, actual);
  ASSERT_TRUE(diff.missing_us.empty()) << "pose at t=" << diff.missing_us.front() << " us missing";
  std::cout << "bag graph (Kalibr calibration) vs lmsckf_run on the folder: " << diff.compared
            << " poses, max position difference " << diff.max_position_m * 1e3 << " mm\n";
  EXPECT_LE(diff.max_position_m, 1e-3);
}

}  // namespace
