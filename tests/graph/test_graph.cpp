// The component graph as separate processes on one host:
//  * lossless replay of a short synthetic clip with bad items in it (a
//    truncated PNG, a NaN gyro sample, an out-of-order IMU stamp) through the
//    four components gives the trajectory of lmsckf_run on the same clip
//    (<= 1 mm per pose): both drop the same items (pipeline/input_guard.h);
//  * a listener that joins after the run still receives odometry
//    (transient-local durability).
// Every process gets this test's own domain id (from the pid) and the
// shared-memory-only transport, so parallel ctest runs cannot cross-talk.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <string>
#include <vector>

#include "dds/conversions.h"
#include "dds/endpoint.h"
#include "dds/participant.h"
#include "dds/topics.h"
#include "graph/graph_test_support.h"

namespace {

using namespace lmsckf::test::graph;

class Graph : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* exe :
         {"lmsckf_stereo_enhancer", "lmsckf_feature_tracker", "lmsckf_gyro_bias_corrector", "lmsckf_msckf_backend",
          "lmsckf_replay", "lmsckf_odom_listener", "lmsckf_run", "lmsckf_synth"})
      if (!fs::exists(kBin + "/" + exe)) GTEST_SKIP() << exe << " not built";
    dir_ = fs::temp_directory_path() / ("lmsckf_graph_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    domain_ = std::to_string(1 + getpid() % 232);
    clip_ = (dir_ / "clip").string();
    params_ = kParams;
    // A short clip (3 s) keeps the test at seconds; the synthetic generator is deterministic.
    const std::string err = makeClip(clip_, (dir_ / "synth.log").string());
    ASSERT_TRUE(err.empty()) << err;
  }
  void TearDown() override {
    for (const Child& c : children_) stop(c);
    if (!HasFailure() && !dir_.empty()) fs::remove_all(dir_);
  }
  std::vector<std::string> common(const std::string& name) {
    return {"--domain", domain_, "--transport", "shm", "--params", params_, "--name", name};
  }
  void startComponents() {
    children_ = spawnGraphComponents(domain_, params_, dir_);
    for (const Child& c : children_) ASSERT_GT(c.pid, 0) << c.name;
  }
  fs::path dir_;
  std::string domain_, clip_, params_;
  std::vector<Child> children_;
};

/// Breaks three items of the clip: frame 20's cam0 PNG truncated, a NaN gyro
/// sample at IMU data line 102, line 352 stamped 1 ms before line 351.
void injectFaults(const std::string& clip) {
  const fs::path mav0 = fs::path(clip) / "mav0";
  std::vector<std::string> cam0, imu;
  {
    std::ifstream c(mav0 / "cam0" / "data.csv"), i(mav0 / "imu0" / "data.csv");
    for (std::string l; std::getline(c, l);) cam0.push_back(l);
    for (std::string l; std::getline(i, l);) imu.push_back(l);
  }
  const std::string png = (mav0 / "cam0" / "data" / cam0.at(21).substr(cam0.at(21).find(',') + 1)).string();
  const std::string bytes = slurp(png);
  std::ofstream(png, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
  std::string& nan = imu.at(101);
  const size_t c1 = nan.find(','), c2 = nan.find(',', c1 + 1);
  nan = nan.substr(0, c1 + 1) + "nan" + nan.substr(c2);
  const long long t_prev = std::stoll(imu.at(350).substr(0, imu.at(350).find(',')));
  imu.at(351) = std::to_string(t_prev - 1'000'000) + imu.at(351).substr(imu.at(351).find(','));
  std::ofstream out(mav0 / "imu0" / "data.csv", std::ios::trunc);
  for (const auto& l : imu) out << l << "\n";
}

TEST_F(Graph, LosslessReplayWithBadInputsReproducesLmsckfRunAndLateListenerGetsOdometry) {
  injectFaults(clip_);
  const std::string ref = (dir_ / "ref.tum").string();
  const std::string err = runReference(clip_, ref, (dir_ / "run.log").string());
  ASSERT_TRUE(err.empty()) << err;
  const std::string run_log = slurp((dir_ / "run.log").string());
  EXPECT_NE(run_log.find("dropped inputs: 3 (non_finite 1, out_of_order 1, undecodable 1)"), std::string::npos)
      << run_log;
  const auto expected = readTum(ref);
  ASSERT_GT(expected.size(), 10u) << "lmsckf_run produced too few poses to compare";

  startComponents();
  const std::string got = (dir_ / "graph.tum").string();
  const LosslessRun run = spawnLosslessRun(domain_, clip_, got, expected.size(), dir_);
  const Child &listener = run.listener, &replay = run.replay;
  EXPECT_EQ(waitChild(replay, std::chrono::seconds(150)), 0) << slurp((dir_ / "replay.log").string());
  EXPECT_EQ(waitChild(listener, std::chrono::seconds(20)), 0) << slurp((dir_ / "listener.log").string());
  const std::string replay_log = slurp((dir_ / "replay.log").string());
  EXPECT_NE(replay_log.find("dropped 0"), std::string::npos) << replay_log;
  EXPECT_NE(replay_log.find("dropped inputs: 3 (non_finite 1, out_of_order 1, undecodable 1)"), std::string::npos)
      << replay_log;

  const auto actual = readTum(got);
  ASSERT_EQ(actual.size(), expected.size());
  const TrajectoryDiff diff = comparePositions(expected, actual);
  ASSERT_TRUE(diff.missing_us.empty()) << "pose at t=" << diff.missing_us.front()
                                       << " us missing from the graph's trajectory";
  std::cout << "graph vs lmsckf_run: " << diff.compared << " poses, max position difference "
            << diff.max_position_m * 1e3 << " mm\n";
  EXPECT_LE(diff.max_position_m, 1e-3);

  // A listener joining after the run still gets odometry (transient local).
  const std::string late = (dir_ / "late.tum").string();
  const Child late_listener = spawn(
      "lmsckf_odom_listener", {"--domain", domain_, "--transport", "shm", "--tum", late, "--count", "1", "--quiet"},
      (dir_ / "late.log").string());
  EXPECT_EQ(waitChild(late_listener, std::chrono::seconds(20)), 0) << slurp((dir_ / "late.log").string());
  const auto late_poses = readTum(late);
  ASSERT_FALSE(late_poses.empty());
  EXPECT_TRUE(expected.count(late_poses.rbegin()->first)) << "late listener got a pose not in the trajectory";
}

TEST_F(Graph, TrackerAndBackendKeepGoingWhenTheEnhancerStopsAndRestarts) {
  namespace ldds = lmsckf::dds;
  using namespace std::chrono_literals;
  ldds::ParticipantConfig pc;
  pc.domain_id = std::stoi(domain_);
  pc.transport = ldds::TransportMode::kShmOnly;
  ldds::Participant participant(pc);
  std::mutex m;
  std::condition_variable cv;
  size_t poses = 0;
  ldds::Reader<nav_msgs::msg::Odometry> odom(participant, ldds::rosTopic(ldds::topic::kOdometry),
                                             ldds::StreamQos::estimate(10),
                                             [&](const nav_msgs::msg::Odometry&, const ldds::fdds::SampleInfo&) {
                                               std::lock_guard<std::mutex> lock(m);
                                               ++poses;
                                               cv.notify_all();
                                             });
  startComponents();
  // Real time, looped so that the run outlasts the restart: the test ends as soon as the poses after
  // the restart arrive, so a long replay costs nothing. Odometry resumes 1.5-5 s after the restart
  // (discovery of the new enhancer; measured by replicating this graph by hand: the backend got
  // every frame the restarted enhancer sent, no divergence); with 4 loops (12 s) the replay sometimes
  // ended before that, about one run in ten.
  children_.push_back(
      spawn("lmsckf_replay",
            {"--domain", domain_, "--transport", "shm", "--dataset", clip_, "--rate", "realtime", "--loop", "12",
             "--wait-for", "stereo_enhancer,gyro_bias_corrector,feature_tracker,msckf_backend", "--no-progress"},
            (dir_ / "replay.log").string()));
  auto waitPoses = [&](size_t n, std::chrono::seconds t) {
    std::unique_lock<std::mutex> lock(m);
    return cv.wait_for(lock, t, [&] { return poses >= n; });
  };
  const auto t_start = std::chrono::steady_clock::now();
  ASSERT_TRUE(waitPoses(5, 60s)) << "no odometry before the restart; backend log:\n"
                                 << slurp((dir_ / "msckf_backend.log").string());
  // Stop the enhancer (it is children_[0]) and start it again.
  kill(children_[0].pid, SIGKILL);
  waitChild(children_[0], 10s);
  size_t before;
  {
    std::lock_guard<std::mutex> lock(m);
    before = poses;
  }
  const auto t_restart = std::chrono::steady_clock::now();
  children_[0] = spawn("lmsckf_stereo_enhancer", common("stereo_enhancer"), (dir_ / "stereo_enhancer2.log").string());
  ASSERT_TRUE(waitPoses(before + 5, 60s)) << "no odometry after the enhancer restart; tracker log:\n"
                                          << slurp((dir_ / "feature_tracker.log").string()) << "\nreplay log:\n"
                                          << slurp((dir_ / "replay.log").string());
  const auto s = [](auto d) { return std::chrono::duration<double>(d).count(); };
  std::printf("first 5 poses after %.1f s, 5 more %.1f s after the restart\n", s(t_restart - t_start),
              s(std::chrono::steady_clock::now() - t_restart));
  // Tracker and backend survived the gap.
  for (size_t i = 1; i < 4; ++i) EXPECT_EQ(waitpid(children_[i].pid, nullptr, WNOHANG), 0) << children_[i].name;
}

}  // namespace
