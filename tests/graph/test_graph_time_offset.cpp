// The camera-IMU time offset t_d on the graph (msckf.time_offset.enabled), with
// real processes: a clip rendered with a known offset, replayed lossless
// through the four components, gives lmsckf_run's trajectory (<= 1 mm per pose,
// poses keyed by their IMU-time stamps), and the backend's status carries the
// same t_d estimate and its sigma (details time_offset_s, time_offset_sigma_s),
// which a consumer pairing odometry with image stamps needs.
// Per-test domain id from the pid, shared-memory transport (as test_graph.cpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <string>
#include <vector>

#include "graph/graph_test_support.h"
#include "graph/status_watcher.h"

namespace {

using namespace lmsckf::test::graph;
namespace ldds = lmsckf::dds;

constexpr double kOffsetMs = 10.0;

/// pipeline.yaml with msckf.time_offset.enabled: true (the rest unchanged).
std::string writeParamsWithTimeOffset(const fs::path& dir) {
  std::string yaml = slurp(kParams);
  const std::string key = "\nmsckf:\n";
  const size_t at = yaml.find(key);
  if (at == std::string::npos) return "";
  yaml.insert(at + key.size(), "  time_offset: {enabled: true}\n");
  const std::string out = (dir / "pipeline_td.yaml").string();
  std::ofstream(out) << yaml;
  return out;
}

TEST(GraphTimeOffset, EstimatedOnTheGraphAsByLmsckfRunAndOnTheBackendStatus) {
  for (const char* exe :
       {"lmsckf_stereo_enhancer", "lmsckf_feature_tracker", "lmsckf_gyro_bias_corrector", "lmsckf_msckf_backend",
        "lmsckf_replay", "lmsckf_odom_listener", "lmsckf_run", "lmsckf_synth"})
    if (!fs::exists(kBin + "/" + exe)) GTEST_SKIP() << exe << " not built";
  const fs::path dir = fs::temp_directory_path() / ("lmsckf_graph_td_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string domain = std::to_string(1 + (getpid() + 57) % 232);
  const std::string clip = (dir / "clip").string();
  ASSERT_EQ(runCommand({kBin + "/lmsckf_synth", "--builtin", "demo", "--out", clip, "--duration", "4", "--difficulty",
                        "easy", "--time-offset-ms", std::to_string(kOffsetMs), "--force"},
                       (dir / "synth.log").string(), std::chrono::seconds(120)),
            0)
      << slurp((dir / "synth.log").string());
  const std::string params = writeParamsWithTimeOffset(dir);
  ASSERT_FALSE(params.empty()) << kParams << " has no msckf: section";

  // The offline reference and its final estimate ("time offset t_d X ms (sigma Y ms)").
  const std::string ref = (dir / "ref.tum").string(), run_log = (dir / "run.log").string();
  ASSERT_EQ(runCommand({kBin + "/lmsckf_run", "--dataset", clip, "--config", params, "--out", ref, "--quiet"}, run_log,
                       std::chrono::seconds(120)),
            0)
      << slurp(run_log);
  std::smatch m;
  const std::string run_text = slurp(run_log);
  ASSERT_TRUE(std::regex_search(run_text, m, std::regex("time offset t_d (-?[0-9.]+) ms \\(sigma ([0-9.]+) ms\\)")))
      << run_text;
  const double run_td_ms = std::stod(m[1]), run_sigma_ms = std::stod(m[2]);
  const auto expected = readTum(ref);
  ASSERT_GT(expected.size(), 20u);
  std::cout << "lmsckf_run: t_d " << run_td_ms << " ms (sigma " << run_sigma_ms << " ms), true " << kOffsetMs << " ms, "
            << expected.size() << " poses\n";
  // 3 s after initialization the estimate is on its way from its 0 prior (sigma 10 ms): consistent with the
  // truth and already tighter than the prior (docs/msckf.md: within 1 ms after 20 s).
  EXPECT_GT(run_td_ms, 0.0);
  EXPECT_LT(std::abs(run_td_ms - kOffsetMs), 3.0 * run_sigma_ms);
  EXPECT_LT(run_sigma_ms, 5.0);

  ldds::ParticipantConfig pc;
  pc.domain_id = std::stoi(domain);
  pc.transport = ldds::TransportMode::kShmOnly;
  ldds::Participant participant(pc);
  StatusWatcher statuses(participant);

  const std::vector<Child> children = spawnGraphComponents(domain, params, dir);
  for (const Child& c : children) ASSERT_GT(c.pid, 0) << c.name;
  const std::string got = (dir / "graph.tum").string();
  LosslessRun run = spawnLosslessRun(domain, clip, got, expected.size(), dir);
  Child &listener = run.listener, &replay = run.replay;
  EXPECT_EQ(reap(replay, std::chrono::seconds(150)), 0) << slurp((dir / "replay.log").string());
  EXPECT_EQ(reap(listener, std::chrono::seconds(20)), 0) << slurp((dir / "listener.log").string());

  const auto actual = readTum(got);
  ASSERT_EQ(actual.size(), expected.size());
  const TrajectoryDiff diff = comparePositions(expected, actual);
  ASSERT_TRUE(diff.missing_us.empty()) << "pose at t=" << diff.missing_us.front()
                                       << " us (IMU time) missing from the graph's trajectory";
  EXPECT_LE(diff.max_position_m, 1e-3);

  // The status published with the last pose carries the final estimate.
  const std::string n_poses = std::to_string(expected.size());
  const StatusWatcher::Status be = statuses.waitFor(
      "msckf_backend",
      [&](const StatusWatcher::Status& s) {
        return s.details.count("odometry") && s.details.at("odometry") == n_poses;
      },
      std::chrono::seconds(10));
  ASSERT_FALSE(be.state.empty()) << "no backend status with odometry=" << n_poses;
  ASSERT_TRUE(be.details.count("time_offset_s") && be.details.count("time_offset_sigma_s"));
  const double td_ms = 1e3 * std::stod(be.details.at("time_offset_s"));
  const double sigma_ms = 1e3 * std::stod(be.details.at("time_offset_sigma_s"));
  std::cout << "graph: " << diff.compared << " poses, max position difference " << diff.max_position_m * 1e3
            << " mm; backend status t_d " << td_ms << " ms (sigma " << sigma_ms << " ms)\n";
  EXPECT_NEAR(td_ms, run_td_ms, 0.01);  // status: 1 us resolution; lmsckf_run prints 3 decimals of ms
  EXPECT_NEAR(sigma_ms, run_sigma_ms, 0.01);
  EXPECT_GT(sigma_ms, 0.0);

  for (const Child& c : children) stop(c);
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

}  // namespace
