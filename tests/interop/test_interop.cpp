// ROS 2 interoperability of the Fast DDS graph with Eclipse Cyclone DDS (the
// DDS under rmw_cyclonedds), with ROS 2's topic names ("rt/..."), type names
// ("nav_msgs::msg::dds_::Odometry_") and default QoS profiles:
//  1. lmsckf_replay (lossless) feeds the four components; a Cyclone subscriber
//     (ROS 2 default QoS: reliable, volatile, keep last 10) receives
//     /lmsckf/odometry with the same content as lmsckf_odom_listener (Fast DDS);
//  2. a Cyclone driver publishes /imu0, /cam0/image_raw, /cam1/image_raw of the
//     same clip with ROS 2's sensor-data QoS (best effort, volatile, keep last
//     5) into freshly started components (--best-effort readers): the graph's
//     trajectory equals the one of part 1 (<= 1 mm per pose; 0 mm measured).
// Fast DDS uses shared memory between its own processes and UDPv4 towards
// Cyclone (shm+udp, the deployment default). Every process gets this test's
// own domain id; Cyclone runs with its default configuration.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "graph/graph_test_support.h"

namespace {

using namespace lmsckf::test::graph;
using namespace std::chrono_literals;

class Interop : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* exe : {"lmsckf_stereo_enhancer", "lmsckf_feature_tracker", "lmsckf_gyro_bias_corrector",
                            "lmsckf_msckf_backend", "lmsckf_replay", "lmsckf_odom_listener", "lmsckf_run",
                            "lmsckf_synth", "lmsckf_cyclone_listener", "lmsckf_cyclone_driver"})
      if (!fs::exists(kBin + "/" + exe)) GTEST_SKIP() << exe << " not built";
    dir_ = fs::temp_directory_path() / ("lmsckf_interop_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    domain_ = std::to_string(1 + (getpid() + 116) % 232);
    clip_ = (dir_ / "clip").string();
    const std::string err = makeClip(clip_, (dir_ / "synth.log").string());
    ASSERT_TRUE(err.empty()) << err;
  }
  void TearDown() override {
    stopAll();
    if (!HasFailure() && !dir_.empty()) fs::remove_all(dir_);
  }
  void stopAll() {
    for (const Child& c : children_) stop(c);
    children_.clear();
  }
  std::string log(const std::string& name) const { return (dir_ / (name + ".log")).string(); }
  /// The four components on shm+udp; `tag` separates the logs of the two parts.
  void startComponents(bool best_effort, const std::string& tag) {
    for (const std::string c : {"stereo_enhancer", "gyro_bias_corrector", "feature_tracker", "msckf_backend"}) {
      std::vector<std::string> args = {"--domain", domain_, "--transport", "shm+udp", "--params", kParams, "--name", c};
      if (c != "stereo_enhancer") args.insert(args.end(), {"--calib", clip_});
      if (c == "feature_tracker" || c == "msckf_backend") args.insert(args.end(), {"--max-wait-ms", "1000"});
      if (best_effort) args.push_back("--best-effort");
      children_.push_back(spawn("lmsckf_" + c, args, log(tag + "_" + c)));
      ASSERT_GT(children_.back().pid, 0);
    }
  }
  Child fastListener(const std::string& tum, size_t count, const std::string& tag) {
    return spawn(
        "lmsckf_odom_listener",
        {"--domain", domain_, "--transport", "shm+udp", "--tum", tum, "--count", std::to_string(count), "--quiet"},
        log(tag + "_odom_listener"));
  }
  fs::path dir_;
  std::string domain_, clip_;
  std::vector<Child> children_;
};

TEST_F(Interop, CycloneReadsTheOdometryAndFeedsTheSensorsOfTheFastDdsGraphAsRos2NodesWould) {
  // The pose count of this clip (the graph reproduces lmsckf_run: test_graph).
  const std::string ref = (dir_ / "ref.tum").string();
  const std::string err = runReference(clip_, ref, log("run"));
  ASSERT_TRUE(err.empty()) << err;
  const size_t n = readTum(ref).size();
  ASSERT_GT(n, 10u);

  // Part 1: replay -> graph -> Fast DDS listener and Cyclone listener.
  startComponents(/*best_effort=*/false, "replay");
  const std::string fast_tum = (dir_ / "replay_fast.tum").string(), cyc_tum = (dir_ / "replay_cyclone.tum").string();
  const Child fast = fastListener(fast_tum, n, "replay");
  const Child cyclone =
      spawn("lmsckf_cyclone_listener",
            {"--domain", domain_, "--tum", cyc_tum, "--count", std::to_string(n), "--timeout-s", "150"},
            log("cyclone_listener"));
  // --wait-for cyclone_listener: it reports "ready" on /lmsckf/status (from Cyclone) once matched.
  const Child replay =
      spawn("lmsckf_replay",
            {"--domain", domain_, "--transport", "shm+udp", "--dataset", clip_, "--rate", "lossless", "--wait-for",
             "stereo_enhancer,gyro_bias_corrector,feature_tracker,msckf_backend,odom_listener,cyclone_listener",
             "--no-progress"},
            log("replay"));
  EXPECT_EQ(waitChild(replay, 150s), 0) << slurp(log("replay"));
  EXPECT_EQ(waitChild(fast, 20s), 0) << slurp(log("replay_odom_listener"));
  EXPECT_EQ(waitChild(cyclone, 20s), 0) << slurp(log("cyclone_listener"));
  const std::string cyc_log = slurp(log("cyclone_listener"));
  EXPECT_NE(
      cyc_log.find("cyclone_listener summary: " + std::to_string(n) + " poses, frame_id world, child_frame_id imu0"),
      std::string::npos)
      << cyc_log;
  const auto from_fast = readTum(fast_tum), from_cyclone = readTum(cyc_tum);
  ASSERT_EQ(from_fast.size(), n);
  ASSERT_EQ(from_cyclone.size(), n);
  double max_diff = 0.0;  // over all seven TUM values (9 decimals)
  for (const auto& [t_us, v] : from_fast) {
    const auto it = from_cyclone.find(t_us);
    ASSERT_NE(it, from_cyclone.end()) << "pose at t=" << t_us << " us not received by the Cyclone listener";
    for (size_t k = 0; k < v.size(); ++k) max_diff = std::max(max_diff, std::fabs(v[k] - it->second[k]));
  }
  EXPECT_EQ(max_diff, 0.0);
  stopAll();

  // Part 2: Cyclone driver (ROS 2 sensor-data QoS) -> fresh graph -> Fast DDS listener.
  startComponents(/*best_effort=*/true, "driver");
  const std::string driven_tum = (dir_ / "driver_fast.tum").string();
  const Child fast2 = fastListener(driven_tum, n, "driver");
  const Child driver = spawn("lmsckf_cyclone_driver",
                             {"--domain", domain_, "--dataset", clip_, "--wait-for",
                              "stereo_enhancer,gyro_bias_corrector,feature_tracker,msckf_backend,odom_listener"},
                             log("cyclone_driver"));
  EXPECT_EQ(waitChild(driver, 150s), 0) << slurp(log("cyclone_driver"));
  EXPECT_EQ(waitChild(fast2, 20s), 0) << slurp(log("driver_odom_listener"));
  const std::string drv_log = slurp(log("cyclone_driver"));
  EXPECT_NE(drv_log.find("write failures 0, skipped 0, ack timeouts 0"), std::string::npos) << drv_log;
  const auto driven = readTum(driven_tum);
  ASSERT_EQ(driven.size(), n) << slurp(log("driver_msckf_backend"));
  const TrajectoryDiff diff = comparePositions(from_fast, driven);
  ASSERT_TRUE(diff.missing_us.empty()) << "pose at t=" << diff.missing_us.front() << " us missing";
  std::cout << "Cyclone listener vs Fast DDS listener: " << n << " poses, max difference " << max_diff
            << "; Cyclone-driven graph vs replay-driven graph: " << diff.compared << " poses, max position difference "
            << diff.max_position_m * 1e3 << " mm\n";
  EXPECT_LE(diff.max_position_m, 1e-3);
}

}  // namespace
