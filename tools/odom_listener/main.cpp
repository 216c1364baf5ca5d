// lmsckf_odom_listener: the example planner-side subscriber.
//
//   lmsckf_odom_listener [--topic /lmsckf/odometry]... [--tum FILE] [--count N]
//                        [--idle-exit S] [--quiet] [--stages] [--stats-every S]
//                        [common DDS flags]
//
// Subscribes nav_msgs/Odometry (reliable, transient-local: joining late still
// gives the latest poses), writes TUM lines "t[s] x y z qx qy qz qw", prints
// once a second the rate and the end-to-end latency: receipt time minus
// the time at which lmsckf_replay scheduled the frame's images (from
// the replay's status: clock_t0_ns, clock_steady0_ns, speed; both on
// CLOCK_MONOTONIC, so it is valid for realtime and <k>x replays on the same
// host, and a wall-clock step does not move it). Exits after --count
// poses, after --idle-exit seconds without a pose (once one arrived), or on
// Ctrl-C, with a summary (poses, rate, latency p50/p90/p95/p99/max, new
// world frames). A restarted backend is a new writer on the same topic: the
// subscription stays and poses come again; the first poses of its new world
// frame are flagged (dds/world_frame.h) and logged here as "new world frame".
// --stages also subscribes to /cam0/image_raw, /cam0/image_enhanced and
// /lmsckf/features and reports the same latency at each of them (cumulative:
// where along the graph the time goes; costs one more image reader each).
// --stats-every S prints every S seconds one machine-readable line of that
// window (tools/soak.sh): "odom_listener window: t_s T poses N p50_ms A
// p90_ms B p99_ms C max_ms D", with --stages also "raw_p50_ms E raw_p99_ms F"
// (the latency at /cam0/image_raw: how late the replay itself published);
// latency fields are "nan" when the window had none.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "common/statistics.h"
#include "dds/cli_helpers.h"
#include "dds/component.h"
#include "dds/conversions.h"
#include "dds/world_frame.h"

namespace {
namespace ldds = lmsckf::dds;

/// Latency percentile `p` in [0, 100] (nearest rank, common/statistics.h); NaN when nothing arrived.
double latencyPercentile(const std::vector<double>& v, double p) {
  return lmsckf::percentile(v, p).value_or(NAN);
}

int run(int argc, char** argv) {
  ldds::blockShutdownSignals();
  ldds::ComponentOptions opt = ldds::ComponentOptions::parse(argc, argv, "odom_listener");
  std::vector<std::string> topics;
  for (std::string t; !(t = ldds::takeOption(opt.extra, "--topic", "")).empty();) topics.push_back(t);
  if (topics.empty()) topics.push_back(ldds::topic::kOdometry);
  const std::string tum_file = ldds::takeOption(opt.extra, "--tum", "");
  const long count = std::stol(ldds::takeOption(opt.extra, "--count", "0"));
  const double idle_exit_s = std::atof(ldds::takeOption(opt.extra, "--idle-exit", "0").c_str());
  const bool quiet = ldds::takeFlag(opt.extra, "--quiet");
  const bool stages = ldds::takeFlag(opt.extra, "--stages");
  const double stats_every_s = std::atof(ldds::takeOption(opt.extra, "--stats-every", "0").c_str());
  ldds::rejectUnknown(opt.extra);
  if (!(stats_every_s >= 0.0) || !std::isfinite(stats_every_s))
    throw lmsckf::InputError("--stats-every", "expected seconds >= 0 (0 = off)");

  std::ofstream tum;
  if (!tum_file.empty()) {
    // Restarted by the launcher: the poses of the earlier run stay in the file.
    tum.open(tum_file, ldds::processRestarts() > 0 ? std::ios::out | std::ios::app : std::ios::out | std::ios::trunc);
    if (!tum) throw lmsckf::InputError(tum_file, "cannot open for writing");
    tum << std::fixed << std::setprecision(9);
  }
  ldds::Participant participant(opt.dds);
  std::mutex m;
  std::condition_variable cv;
  std::vector<double> latency_ms;
  uint64_t poses = 0, window_poses = 0, world_frames = 0;
  bool last_flagged = false;
  bool announced_running = false;
  bool have_clock = false;
  int64_t clock_t0 = 0, steady0 = 0;
  double speed = 0.0;
  auto last_rx = std::chrono::steady_clock::now();
  const auto t_begin = std::chrono::steady_clock::now();

  ldds::Reader<lmsckf_msgs::msg::ComponentStatus> statuses(
      participant, opt.topic(ldds::topic::kStatus), ldds::StreamQos::estimate(1),
      [&](const lmsckf_msgs::msg::ComponentStatus& s, const ldds::fdds::SampleInfo&) {
        if (s.name() != "replay") return;
        std::lock_guard<std::mutex> lock(m);
        for (const auto& kv : s.details()) {
          if (kv.key() == "clock_t0_ns") clock_t0 = std::stoll(kv.value());
          if (kv.key() == "clock_steady0_ns") steady0 = std::stoll(kv.value());
          if (kv.key() == "speed") speed = std::atof(kv.value().c_str());
        }
        have_clock = speed > 0.0 && steady0 != 0;
      });
  // Latency of a stamp received now, against the replay's schedule.
  auto latencyMs = [&](int64_t stamp_ns, int64_t rx_ns) {
    const double sched_ns = static_cast<double>(steady0) + static_cast<double>(stamp_ns - clock_t0) / speed;
    return (static_cast<double>(rx_ns) - sched_ns) * 1e-6;
  };
  // --stages: cumulative latency at intermediate topics.
  std::vector<std::pair<std::string, std::vector<double>>> stage_ms;
  std::vector<std::unique_ptr<ldds::Reader<sensor_msgs::msg::Image>>> stage_images;
  std::unique_ptr<ldds::Reader<lmsckf_msgs::msg::TrackedFeatures>> stage_features;
  if (stages) {
    stage_ms = {{ldds::topic::kCam0Raw, {}}, {ldds::topic::kCam0Enhanced, {}}, {ldds::topic::kFeatures, {}}};
    auto record = [&](size_t i, const builtin_interfaces::msg::Time& stamp) {
      const int64_t rx_ns = ldds::steadyNowNs();
      std::lock_guard<std::mutex> lock(m);
      if (have_clock) stage_ms[i].second.push_back(latencyMs(ldds::fromTimeMsg(stamp), rx_ns));
    };
    for (size_t i = 0; i < 2; ++i)
      stage_images.push_back(std::make_unique<ldds::Reader<sensor_msgs::msg::Image>>(
          participant, opt.topic(stage_ms[i].first), opt.sensorQos(4),
          [record, i](const sensor_msgs::msg::Image& msg, const ldds::fdds::SampleInfo&) {
            record(i, msg.header().stamp());
          }));
    stage_features = std::make_unique<ldds::Reader<lmsckf_msgs::msg::TrackedFeatures>>(
        participant, opt.topic(ldds::topic::kFeatures), opt.sensorQos(20),
        [record](const lmsckf_msgs::msg::TrackedFeatures& msg, const ldds::fdds::SampleInfo&) {
          record(2, msg.header().stamp());
        });
  }
  std::vector<std::unique_ptr<ldds::Reader<nav_msgs::msg::Odometry>>> readers;
  for (const auto& t : topics) {
    const std::string dds_topic = opt.topic(t);
    readers.push_back(std::make_unique<ldds::Reader<nav_msgs::msg::Odometry>>(
        participant, dds_topic, ldds::StreamQos::estimate(ldds::kOdometryHistoryDepth),
        [&, dds_topic](const nav_msgs::msg::Odometry& msg, const ldds::fdds::SampleInfo&) {
          const int64_t rx_ns = ldds::steadyNowNs();
          lmsckf::OdometryEstimate o;
          try {
            o = ldds::fromOdometryMsg(msg, dds_topic);
          } catch (const lmsckf::InputError& e) {
            std::cerr << "odom_listener: dropped: " << e.what() << "\n";
            return;
          }
          std::lock_guard<std::mutex> lock(m);
          // A flagged pose after unflagged ones (or first of all) starts a world frame.
          const bool flagged = ldds::isNewWorldFrame(o);
          if (flagged && (!last_flagged || poses == 0)) {
            ++world_frames;
            std::fprintf(stderr, "odom_listener: new world frame at t=%.3f s (%s)\n", lmsckf::toSeconds(o.t_ns),
                         dds_topic.c_str());
          }
          last_flagged = flagged;
          ++poses;
          ++window_poses;
          last_rx = std::chrono::steady_clock::now();
          if (have_clock) latency_ms.push_back(latencyMs(o.t_ns, rx_ns));
          if (tum) {
            const auto& q = o.q_W_B_hamilton;
            tum << lmsckf::toSeconds(o.t_ns) << ' ' << o.p_W_B.x() << ' ' << o.p_W_B.y() << ' ' << o.p_W_B.z() << ' '
                << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
          }
          cv.notify_all();
        }));
  }
  // Announce readiness like a component: a lossless replay that waits for
  // "odom_listener" (launch_cfg graphs) publishes nothing before every
  // odometry reader here has matched its writer. Without that wait a listener
  // that matches late gets only the last poses the transient-local history
  // holds (kOdometryHistoryDepth, dds/world_frame.h) and loses the ones before.
  ldds::StatusReporter status(participant, opt);
  status.setReadyCheck([&] {
    for (const auto& r : readers)
      if (r->matched() == 0) return false;
    return true;
  });
  status.setState("waiting");
  if (!quiet) {
    std::cerr << "odom_listener: listening on";
    for (const auto& r : readers) std::cerr << " " << r->topicName();
    std::cerr << " (domain " << opt.dds.domain_id << ")\n";
  }
  std::atomic<bool> stop{false};
  std::thread sig([&] {
    ldds::waitForShutdown();
    stop = true;
    cv.notify_all();
  });
  {
    std::unique_lock<std::mutex> lock(m);
    auto next_print = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    const auto stats_period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(stats_every_s > 0.0 ? stats_every_s : 1e9));
    auto next_stats = t_begin + stats_period;
    size_t printed_lat = 0, stats_lat = 0, stats_raw = 0;
    uint64_t stats_poses = 0;
    while (!stop) {
      cv.wait_until(lock, std::min(next_print, next_stats),
                    [&] { return stop.load() || (count > 0 && poses >= static_cast<uint64_t>(count)); });
      if (count > 0 && poses >= static_cast<uint64_t>(count)) break;
      if (poses > 0 && !announced_running) {
        status.setState("running");  // fed: a later stalled handshake no longer ends it
        announced_running = true;
      }
      const auto now = std::chrono::steady_clock::now();
      if (idle_exit_s > 0.0 && poses > 0 && now - last_rx > std::chrono::duration<double>(idle_exit_s)) break;
      if (stats_every_s > 0.0 && now >= next_stats) {
        next_stats += stats_period;
        const std::vector<double> win(latency_ms.begin() + static_cast<long>(stats_lat), latency_ms.end());
        stats_lat = latency_ms.size();
        std::printf("odom_listener window: t_s %.1f poses %llu p50_ms %.2f p90_ms %.2f p99_ms %.2f max_ms %.2f",
                    std::chrono::duration<double>(now - t_begin).count(),
                    static_cast<unsigned long long>(poses - stats_poses), latencyPercentile(win, 50),
                    latencyPercentile(win, 90), latencyPercentile(win, 99), latencyPercentile(win, 100));
        if (stages) {
          const std::vector<double>& raw = stage_ms[0].second;
          const std::vector<double> raw_win(raw.begin() + static_cast<long>(stats_raw), raw.end());
          stats_raw = raw.size();
          std::printf(" raw_p50_ms %.2f raw_p99_ms %.2f", latencyPercentile(raw_win, 50),
                      latencyPercentile(raw_win, 99));
        }
        std::printf("\n");
        std::fflush(stdout);
        stats_poses = poses;
      }
      if (now >= next_print) {
        next_print = now + std::chrono::seconds(1);
        if (!quiet && poses > 0) {
          std::vector<double> win(latency_ms.begin() + static_cast<long>(printed_lat), latency_ms.end());
          printed_lat = latency_ms.size();
          if (win.empty())
            std::fprintf(stderr, "odom_listener: %llu poses, %.1f Hz\n", static_cast<unsigned long long>(poses),
                         static_cast<double>(window_poses));
          else
            std::fprintf(stderr, "odom_listener: %llu poses, %.1f Hz, latency p50 %.2f ms p99 %.2f ms\n",
                         static_cast<unsigned long long>(poses), static_cast<double>(window_poses),
                         latencyPercentile(win, 50), latencyPercentile(win, 99));
          window_poses = 0;
        }
      }
    }
  }
  if (!stop) ldds::requestShutdown();
  sig.join();
  status.stop();  // its ready check reads `readers`
  readers.clear();
  stage_images.clear();
  stage_features.reset();
  std::lock_guard<std::mutex> lock(m);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
  std::printf("odom_listener summary: %llu poses in %.2f s, %llu new world frames",
              static_cast<unsigned long long>(poses), secs, static_cast<unsigned long long>(world_frames));
  if (!latency_ms.empty())
    std::printf(
        ", latency (image scheduled -> odometry received) p50 %.2f ms p90 %.2f ms p95 %.2f ms p99 %.2f ms max %.2f ms",
        latencyPercentile(latency_ms, 50), latencyPercentile(latency_ms, 90), latencyPercentile(latency_ms, 95),
        latencyPercentile(latency_ms, 99), latencyPercentile(latency_ms, 100));
  std::printf("\n");
  for (const auto& [topic, v] : stage_ms)
    if (!v.empty())
      std::printf("odom_listener stage %s: %zu samples, latency p50 %.2f ms p90 %.2f ms p99 %.2f ms max %.2f ms\n",
                  topic.c_str(), v.size(), latencyPercentile(v, 50), latencyPercentile(v, 90), latencyPercentile(v, 99),
                  latencyPercentile(v, 100));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "odom_listener: " << e.what() << "\n";
    return 1;
  }
}
