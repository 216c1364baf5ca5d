// The fault-injection suite (issue 17, docs/reliability.md). Each test runs the
// launch graph launch_cfg/one_host.yaml (lmsckf_launch, restart policy and all)
// without its replay; the test starts lmsckf_replay itself, paced in real time,
// on the synthetic stop-and-go clip (lmsckf_synth --builtin stopgo: still 2 s,
// then hops with 1.5 s stops), and injects one fault: a kill -9 of a component,
// or input faults through `lmsckf_replay --inject`. For every fault it checks:
//  * no process crashed: the launcher restarted only what the test killed, and
//    every component stops cleanly at the end (a last alive=false status);
//  * nothing grew without bound: resident memory of every component stays
//    under a bound;
//  * every dropped input is counted in the status of the components that saw it;
//  * the backend continued (same process, one world frame) or re-initialized
//    (a new process, a new world frame flagged in the odometry) as expected;
//  * the ATE after the fault, in the world frame the backend publishes then,
//    stays under the bound each test states (measured: docs/reliability.md).
// The test waits on status and odometry messages and on process exits, never on time;
// the only timed waits are the faults themselves (a 5 s vanished replay).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "dds/conversions.h"
#include "dds/endpoint.h"
#include "dds/participant.h"
#include "dds/topics.h"
#include "dds/world_frame.h"
#include "eval/evaluate.h"
#include "eval/trajectory.h"
#include "graph/graph_test_support.h"

namespace {

using namespace lmsckf::test::graph;
using namespace std::chrono_literals;
namespace ldds = lmsckf::dds;

const std::vector<std::string> kComponents = {"stereo_enhancer", "gyro_bias_corrector", "feature_tracker",
                                              "msckf_backend", "odom_listener"};
/// Seconds of the clip (lmsckf_synth --builtin stopgo --duration): stops at [0, 2], [4.5, 6], [8.5, 10].
constexpr double kClipS = 11.0;
/// Every fault starts here (clip seconds): in the first hop, 1 s after the static initialization.
constexpr double kFaultS = 3.0;
/// Resident memory no component may exceed (measured: 30-60 MiB each, docs/reliability.md).
constexpr double kMaxRssMiB = 256.0;

/// The clip, generated once per build tree (deterministic; a file lock lets parallel tests share it).
std::string sharedClip() {
  const fs::path dir = fs::path(kBin).parent_path() / "test_faults_clip";
  const fs::path clip = dir / "stopgo_11s";
  fs::create_directories(dir);
  const int fd = ::open((dir / "lock").c_str(), O_CREAT | O_RDWR, 0644);
  flock(fd, LOCK_EX);
  if (!fs::exists(clip / "done")) {
    const fs::path tmp = dir / ("tmp_" + std::to_string(getpid()));
    const int rc = waitChild(spawn("lmsckf_synth",
                                   {"--builtin", "stopgo", "--out", tmp.string(), "--duration", std::to_string(kClipS),
                                    "--difficulty", "easy", "--seed", "3", "--force"},
                                   (dir / "synth.log").string()),
                             std::chrono::seconds(300));
    if (rc == 0) {
      fs::remove_all(clip);
      fs::rename(tmp, clip);
      std::ofstream(clip / "done") << "ok\n";
    }
  }
  flock(fd, LOCK_UN);
  ::close(fd);
  return fs::exists(clip / "done") ? clip.string() : "";
}

struct Status {
  bool alive = false;
  std::string state;
  std::map<std::string, std::string> details;
  uint64_t messages_in = 0, messages_out = 0, queue_drops = 0;
  long detail(const std::string& k) const {
    const auto it = details.find(k);
    return it == details.end() ? 0 : std::stol(it->second);
  }
};

struct Pose {
  lmsckf::OdometryEstimate o;
  bool new_world_frame = false;
};

double residentMiB(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0.0;
}

class Faults : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* exe :
         {"lmsckf_stereo_enhancer", "lmsckf_feature_tracker", "lmsckf_gyro_bias_corrector", "lmsckf_msckf_backend",
          "lmsckf_replay", "lmsckf_odom_listener", "lmsckf_synth", "lmsckf_launch"})
      if (!fs::exists(kBin + "/" + exe)) GTEST_SKIP() << exe << " not built";
    clip_ = sharedClip();
    ASSERT_FALSE(clip_.empty()) << "lmsckf_synth failed";
    gt_ = lmsckf::eval::loadTrajectory(clip_);
    const auto info = ::testing::UnitTest::GetInstance()->current_test_info();
    // Per test (tests of one binary run one after the other, parallel ctest runs have other pids).
    static int test_index = 0;
    dir_ = fs::temp_directory_path() / ("lmsckf_faults_" + std::string(info->name()) + "_" + std::to_string(getpid()) +
                                        "_" + std::to_string(test_index));
    fs::create_directories(dir_);
    domain_ = 1 + (getpid() * 7 + 31 * test_index++) % 232;
    ldds::ParticipantConfig pc;
    pc.domain_id = domain_;
    participant_ = std::make_unique<ldds::Participant>(pc);
    status_reader_ = std::make_unique<ldds::Reader<lmsckf_msgs::msg::ComponentStatus>>(
        *participant_, ldds::rosTopic(ldds::topic::kStatus), ldds::StreamQos::estimate(1),
        [this](const lmsckf_msgs::msg::ComponentStatus& s, const ldds::fdds::SampleInfo&) { onStatus(s); });
    odom_reader_ = std::make_unique<ldds::Reader<nav_msgs::msg::Odometry>>(
        *participant_, ldds::rosTopic(ldds::topic::kOdometry), ldds::StreamQos::estimate(ldds::kOdometryHistoryDepth),
        [this](const nav_msgs::msg::Odometry& msg, const ldds::fdds::SampleInfo&) {
          Pose p;
          p.o = ldds::fromOdometryMsg(msg, "odometry");
          p.new_world_frame = ldds::isNewWorldFrame(p.o);
          std::lock_guard<std::mutex> lock(m_);
          poses_.push_back(p);
          cv_.notify_all();
        });
    std::string names;
    for (const auto& c : kComponents) names += (names.empty() ? "" : ",") + c;
    listener_tum_ = (dir_ / "listener.tum").string();
    launcher_ = spawn("lmsckf_launch",
                      {kSrc + "/launch_cfg/one_host.yaml", "--only", names, "--domain", std::to_string(domain_),
                       "--set", "dataset=" + clip_, "--set", "tum=" + listener_tum_},
                      log("launch"));
    ASSERT_GT(launcher_.pid, 0);
    ASSERT_TRUE(waitStatus(60s,
                           [&] {
                             for (const auto& c : kComponents)
                               if (!status_.count(c)) return false;  // "waiting" for the replay's writers is fine
                             return true;
                           }))
        << "the graph did not come up:\n"
        << slurp(log("launch"));
    for (const auto& c : kComponents) first_pid_[c] = status_[c].detail("pid");
  }

  void TearDown() override {
    if (replay_.pid > 0) {
      kill(replay_.pid, SIGKILL);
      reap(replay_, 10s);
    }
    if (launcher_.pid > 0) {
      stop(launcher_);
      launcher_.pid = -1;
    }
    odom_reader_.reset();
    status_reader_.reset();
    participant_.reset();
    if (HasFailure()) {
      // Which hop stopped: every component's last status, as the test saw it.
      std::lock_guard<std::mutex> lock(m_);
      for (const auto& [name, st] : status_) {
        std::printf("  last status of %s (%s): in %lu, out %lu, queue drops %lu", name.c_str(), st.state.c_str(),
                    static_cast<unsigned long>(st.messages_in), static_cast<unsigned long>(st.messages_out),
                    static_cast<unsigned long>(st.queue_drops));
        for (const auto& [k, v] : st.details) std::printf(", %s %s", k.c_str(), v.c_str());
        std::printf("\n");
      }
    }
    if (!HasFailure() && !dir_.empty()) fs::remove_all(dir_);
  }

  std::string log(const std::string& name) const { return (dir_ / (name + ".log")).string(); }
  int64_t clipNs(double s) const { return gt_.front().t_ns + static_cast<int64_t>(s * 1e9); }

  void onStatus(const lmsckf_msgs::msg::ComponentStatus& s) {
    Status v;
    v.alive = s.alive();
    v.state = s.alive() ? s.state() : "stopped";
    for (const auto& kv : s.details()) v.details[kv.key()] = kv.value();
    v.messages_in = s.messages_in();
    v.messages_out = s.messages_out();
    v.queue_drops = s.queue_drops();
    std::lock_guard<std::mutex> lock(m_);
    // Another graph on this domain (a parallel test that drew the same domain id) would mix its streams in.
    if (s.name() == "replay" && v.details.count("pid") && !replay_pids_.count(std::stol(v.details["pid"])))
      foreign_ = "a replay with pid " + v.details["pid"];
    if (v.alive && v.details.count("pid")) {
      const double rss = residentMiB(static_cast<pid_t>(std::stol(v.details["pid"])));
      max_rss_mib_[s.name()] = std::max(max_rss_mib_[s.name()], rss);
    }
    status_[s.name()] = v;
    cv_.notify_all();
  }

  template <typename Pred>
  bool waitStatus(std::chrono::seconds t, Pred pred) {
    std::unique_lock<std::mutex> lock(m_);
    return cv_.wait_for(lock, t, pred);
  }

  /// Starts the paced replay (the launcher's graph waits for it; it waits for the graph).
  void startReplay(std::vector<std::string> extra) {
    std::vector<std::string> args = {"--domain",
                                     std::to_string(domain_),
                                     "--dataset",
                                     clip_,
                                     "--rate",
                                     "realtime",
                                     "--no-progress",
                                     "--wait-for",
                                     "stereo_enhancer,gyro_bias_corrector,"
                                     "feature_tracker,msckf_backend,odom_listener"};
    args.insert(args.end(), extra.begin(), extra.end());
    {
      std::lock_guard<std::mutex> lock(m_);
      replay_ = spawn("lmsckf_replay", args, log("replay"));
      replay_pids_.insert(replay_.pid);
    }
    ASSERT_GT(replay_.pid, 0);
  }

  /// Waits until odometry (any world frame) has reached clip second `s`.
  bool waitPoseAt(double s, std::chrono::seconds t) {
    const int64_t t_ns = clipNs(s);
    std::unique_lock<std::mutex> lock(m_);
    return cv_.wait_for(lock, t, [&] { return !poses_.empty() && poses_.back().o.t_ns >= t_ns; });
  }

  /// kill -9 of a component once odometry reached kFaultS; waits for the launcher's restart (a status
  /// from a new pid that is past "waiting").
  void killComponent(const std::string& name) {
    ASSERT_TRUE(waitPoseAt(kFaultS, 60s)) << "no odometry up to the fault time\n" << slurp(log("launch"));
    long pid = 0;
    {
      std::lock_guard<std::mutex> lock(m_);
      pid = status_[name].detail("pid");
    }
    ASSERT_GT(pid, 0);
    {
      // Counted before the signal: a restarted component may publish before its status says it is ready.
      std::lock_guard<std::mutex> lock(m_);
      poses_at_kill_ = poses_.size();
    }
    const auto t_kill = std::chrono::steady_clock::now();
    ASSERT_EQ(kill(static_cast<pid_t>(pid), SIGKILL), 0);
    killed_.insert(name);
    ASSERT_TRUE(waitStatus(60s,
                           [&] {
                             const auto it = status_.find(name);
                             // "waiting", "waiting for calibration", "starting": not ready yet.
                             return it != status_.end() && it->second.alive && it->second.detail("pid") != pid &&
                                    it->second.state.rfind("waiting", 0) != 0 && it->second.state != "starting";
                           }))
        << name << " was not restarted, or not ready (its state: " << statesLine() << ")\n"
        << slurp(log("launch"));
    std::printf("  %s killed at clip %.1f s, back (ready) %.1f s later\n", name.c_str(), kFaultS,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t_kill).count());
  }

  /// The replay ends, the graph drains the last frames, the launcher stops it; then the common checks.
  void finish() {
    const int replay_rc = reap(replay_, 120s);
    EXPECT_EQ(replay_rc, 0) << slurp(log("replay")) << "states seen by the test: " << statesLine();
    {
      std::lock_guard<std::mutex> lock(m_);
      ASSERT_TRUE(foreign_.empty()) << "domain " << domain_ << " is used by another graph (" << foreign_
                                    << "): its streams were mixed into this one; rerun";
    }
    // Without a kill, every image the replay published and did not drop reaches the enhancer: wait
    // until its status says so (it publishes every second), so the final counts are complete.
    if (killed_.empty() && replay_pids_.size() == 1)
      waitStatus(20s, [&] {
        const Status& e = status_["stereo_enhancer"];
        const Status& r = status_["replay"];
        return !r.alive &&
               static_cast<long>(e.messages_in) + e.detail("transport_lost") + r.detail("injected_dropped_images") >=
                   2 * static_cast<long>(r.messages_out);
      });
    // The last frame's pose (the backend releases it on the IMU sample at its stamp).
    EXPECT_TRUE(waitPoseAt(kClipS - 0.5, 30s)) << "odometry did not reach the end of the clip\n"
                                               << slurp(log("launch"));
    kill(launcher_.pid, SIGINT);
    const bool all_stopped = waitStatus(30s, [&] {
      for (const auto& c : kComponents)
        if (status_[c].alive) return false;
      return true;
    });
    EXPECT_EQ(reap(launcher_, 30s), 0) << slurp(log("launch"));
    EXPECT_TRUE(all_stopped) << "a component did not stop cleanly\n" << slurp(log("launch"));
    const std::string launch_log = slurp(log("launch"));
    // No crash: the only restarts are those of the killed components.
    size_t restarts = 0;
    for (size_t pos = 0; (pos = launch_log.find("[launch] ", pos)) != std::string::npos; ++pos) {
      const size_t eol = launch_log.find('\n', pos);
      const std::string line = launch_log.substr(pos, eol - pos);
      if (line.find(": restart ") != std::string::npos) {
        ++restarts;
        bool ours = false;
        for (const auto& k : killed_) ours = ours || line.find("[launch] " + k + " was killed by signal 9") == 0;
        EXPECT_TRUE(ours) << "unexpected restart: " << line;
      }
      if (line.find("stopping the graph") != std::string::npos) {
        EXPECT_EQ(line.rfind("[launch] got SIGINT", 0), 0u) << "the graph stopped on its own: " << line;
      }
    }
    EXPECT_EQ(restarts, killed_.size()) << launch_log;
    for (const auto& [name, rss] : max_rss_mib_) {
      EXPECT_LT(rss, kMaxRssMiB) << name;
      std::printf("  %s: max RSS %.1f MiB\n", name.c_str(), rss);
    }
    const Status& be = status_["msckf_backend"];
    std::printf("  backend: %s, restarts %ld, world frames %ld, online resets %ld, divergences %ld, odometry %ld\n",
                killed_.count("msckf_backend")  ? "re-initialized (restarted)"
                : be.detail("world_frames") > 1 ? "re-initialized (same process, new world frame)"
                : be.detail("resets") > 0       ? "continued after an online reset"
                                                : "continued",
                be.detail("restarts"), be.detail("world_frames"), be.detail("resets"), be.detail("divergences"),
                be.detail("odometry"));
    const auto d = [&](const char* k) { return be.details.count(k) ? be.details.at(k) : std::string("-"); };
    std::printf("  backend: frames %s, imu_in %s, order_drops %s, released_by_timeout %s, bad_input %s: %s\n",
                d("frames").c_str(), d("imu_in").c_str(), d("order_drops").c_str(), d("released_by_timeout").c_str(),
                d("bad_input").c_str(), d("message").c_str());
  }

  /// "name state pid, ..." of every component as the test last saw it (for failure messages).
  std::string statesLine() {
    std::lock_guard<std::mutex> lock(m_);
    std::string out;
    for (const auto& [name, st] : status_)
      out +=
          name + " " + st.state + " pid " + std::to_string(st.detail("pid")) + (st.alive ? "" : " (not alive)") + "; ";
    return out;
  }

  /// ATE (pos-yaw aligned, RMSE, m) of the last world frame's poses stamped after clip second `from_s`,
  /// the alignment fitted on the whole of that world frame.
  double ateAfter(double from_s, size_t* n = nullptr) {
    std::lock_guard<std::mutex> lock(m_);
    size_t begin = 0;
    for (size_t i = 0; i < poses_.size(); ++i)
      if (poses_[i].new_world_frame && (i == 0 || !poses_[i - 1].new_world_frame)) begin = i;
    lmsckf::eval::Trajectory est;
    for (size_t i = begin; i < poses_.size(); ++i) {
      lmsckf::eval::StampedPose p;
      p.t_ns = poses_[i].o.t_ns;
      p.p_W_B = poses_[i].o.p_W_B;
      p.q_W_B_hamilton = poses_[i].o.q_W_B_hamilton;
      if (est.empty() || p.t_ns > est.back().t_ns) est.push_back(p);
    }
    const auto ev = lmsckf::eval::evaluateSequence("faults", est, gt_);
    double sum = 0.0;
    size_t k = 0;
    for (size_t i = 0; i < ev.aligned_pairs.size(); ++i)
      if (ev.aligned_pairs[i].t_ns >= clipNs(from_s)) {
        sum += ev.ate.translation_errors_m[i] * ev.ate.translation_errors_m[i];
        ++k;
      }
    if (n) *n = k;
    return k > 0 ? std::sqrt(sum / static_cast<double>(k)) : 1e9;
  }

  /// The common end of a test whose backend keeps its process: one world frame, no
  /// restart, ATE after the fault under `bound_m`.
  void expectBackendContinuedWithAte(double bound_m) {
    const Status be = status_["msckf_backend"];
    EXPECT_EQ(be.detail("pid"), first_pid_["msckf_backend"]);
    EXPECT_EQ(be.detail("restarts"), 0);
    EXPECT_EQ(be.detail("world_frames"), 1);
    EXPECT_EQ(be.detail("new_world_frame_poses"), 0);
    size_t n = 0;
    const double ate = ateAfter(kFaultS, &n);
    std::printf("  ATE after the fault: %.3f m over %zu poses (bound %.2f m)\n", ate, n, bound_m);
    EXPECT_GT(n, 20u);  // 1 s of odometry after the fault (a killed stage is back after 2-8 s under load)
    EXPECT_LT(ate, bound_m);
  }

  /// The common end of a test whose backend had to start a new world frame (same process): the
  /// flagged poses, then ATE of that world frame under `bound_m`.
  void expectBackendReinitializedWithAte(double bound_m) {
    const Status be = status_["msckf_backend"];
    EXPECT_EQ(be.detail("pid"), first_pid_["msckf_backend"]);
    EXPECT_EQ(be.detail("world_frames"), 2);
    EXPECT_EQ(be.detail("new_world_frame_poses"), ldds::kNewWorldFramePoses);
    size_t n = 0;
    const double ate = ateAfter(0.0, &n);
    std::printf("  ATE of the new world frame: %.3f m over %zu poses (bound %.2f m)\n", ate, n, bound_m);
    EXPECT_GT(n, 20u);
    EXPECT_LT(ate, bound_m);
  }

  /// Every stereo frame the enhancer published is accounted for down to the backend (final statuses;
  /// docs/reliability.md, "Frame accounting"): received or lost in transport at each hop, then tracked,
  /// dropped by the ordering (late or beyond the queue), unpaired, still pending, or given to the
  /// estimator, which accepted it, had not initialized yet or refused it. For runs without bad input.
  void expectFramesAccountedFor() {
    const Status& e = status_["stereo_enhancer"];
    const Status& t = status_["feature_tracker"];
    const Status& b = status_["msckf_backend"];
    for (const Status* st : {&t, &b}) EXPECT_EQ(st->detail("bad_input"), 0);
    const long enhanced = e.detail("frames"), tracked = t.detail("frames");
    const long images_in = static_cast<long>(t.messages_in), features_in = static_cast<long>(b.messages_in);
    std::printf(
        "  frames: enhancer %ld -> tracker images %ld (lost %ld, unpaired %ld), tracked %ld, dropped %ld, pending %ld"
        " -> backend %ld (lost %ld), dropped %ld, pending %ld, processed %ld = accepted %ld + before init %ld + "
        "refused %ld\n",
        enhanced, images_in, t.detail("transport_lost"), t.detail("pair_drops"), tracked, t.detail("frame_drops"),
        t.detail("frames_pending"), features_in, b.detail("transport_lost"), b.detail("frame_drops"),
        b.detail("frames_pending"), b.detail("frames_processed"), b.detail("frames"), b.detail("frames_uninitialized"),
        b.detail("frames_rejected"));
    EXPECT_EQ(images_in + t.detail("transport_lost"), 2 * enhanced);
    EXPECT_EQ(images_in, 2 * (tracked + t.detail("frame_drops") + t.detail("frames_pending")) + t.detail("pair_drops"));
    EXPECT_EQ(static_cast<long>(t.messages_out), tracked);
    EXPECT_EQ(features_in + b.detail("transport_lost"), tracked);
    EXPECT_EQ(features_in, b.detail("frames_processed") + b.detail("frame_drops") + b.detail("frames_pending"));
    EXPECT_EQ(b.detail("frames_processed"),
              b.detail("frames") + b.detail("frames_uninitialized") + b.detail("frames_rejected"));
  }

  /// Bad-input counter `key` of component `c` (final status).
  long drops(const std::string& c, const std::string& key) { return status_[c].detail(key); }
  long injected(const std::string& key) { return status_["replay"].detail("injected_" + key); }

  std::string clip_;
  lmsckf::eval::Trajectory gt_;
  fs::path dir_;
  int domain_ = 0;
  std::string listener_tum_;
  Child launcher_, replay_;
  std::unique_ptr<ldds::Participant> participant_;
  std::unique_ptr<ldds::Reader<lmsckf_msgs::msg::ComponentStatus>> status_reader_;
  std::unique_ptr<ldds::Reader<nav_msgs::msg::Odometry>> odom_reader_;
  std::mutex m_;
  std::condition_variable cv_;
  std::map<std::string, Status> status_;
  std::map<std::string, long> first_pid_;
  std::map<std::string, double> max_rss_mib_;
  std::vector<Pose> poses_;
  size_t poses_at_kill_ = 0;  ///< poses_.size() just before the last killComponent's signal
  std::set<std::string> killed_;
  std::set<long> replay_pids_;
  std::string foreign_;
};

/// ATE bound of the tests whose backend continues (measured without faults: docs/reliability.md).
constexpr double kAteBoundM = 0.10;
/// A replay killed and started again by hand leaves an IMU gap of about 1 s whose length depends on the wall
/// clock of the restart: the online reset that follows gave 0.05-0.115 m over many runs. A divergence is metres.
constexpr double kReplayRestartAteBoundM = 0.25;

TEST_F(Faults, NoFaultBaseline) {
  startReplay({});
  finish();
  expectBackendContinuedWithAte(kAteBoundM);
  for (const char* c : {"stereo_enhancer", "feature_tracker", "msckf_backend"}) EXPECT_EQ(drops(c, "bad_input"), 0);
  expectFramesAccountedFor();
}

TEST_F(Faults, KillEnhancer) {
  startReplay({});
  killComponent("stereo_enhancer");
  finish();
  expectBackendContinuedWithAte(kAteBoundM);
}

TEST_F(Faults, KillGyroBiasCorrector) {
  startReplay({});
  killComponent("gyro_bias_corrector");
  finish();
  expectBackendContinuedWithAte(kAteBoundM);
}

TEST_F(Faults, KillTracker) {
  startReplay({});
  killComponent("feature_tracker");
  finish();
  expectBackendContinuedWithAte(kAteBoundM);
  // The new tracker's ids cannot continue tracks of the old one still in the backend's window.
  EXPECT_EQ(status_["feature_tracker"].detail("feature_id_offset"), 1L << 32);
}

TEST_F(Faults, KillBackendRestartsInANewWorldFrameAndThePlannerKeepsItsSubscription) {
  startReplay({});
  killComponent("msckf_backend");
  const size_t before = poses_at_kill_;
  finish();
  const Status be = status_["msckf_backend"];
  EXPECT_NE(be.detail("pid"), first_pid_["msckf_backend"]);
  EXPECT_EQ(be.detail("restarts"), 1);
  EXPECT_EQ(be.detail("world_frames"), 1);
  EXPECT_EQ(be.detail("new_world_frame_poses"), ldds::kNewWorldFramePoses);
  // The new world frame: flagged poses after the restart, then unflagged ones.
  size_t flagged = 0, after = 0;
  {
    std::lock_guard<std::mutex> lock(m_);
    for (size_t i = before; i < poses_.size(); ++i) (poses_[i].new_world_frame ? flagged : after) += 1;
  }
  EXPECT_EQ(flagged, static_cast<size_t>(ldds::kNewWorldFramePoses));
  // At least 1 s of odometry: the restarted backend initializes statically if it is back in a stop, in motion
  // (dynamic_init on in pipeline.yaml) otherwise, so it never waits for a stop.
  EXPECT_GT(after, 20u);
  size_t n = 0;
  const double ate = ateAfter(0.0, &n);
  std::printf("  ATE of the new world frame: %.3f m over %zu poses\n", ate, n);
  EXPECT_LT(ate, kAteBoundM);
  // The planner (lmsckf_odom_listener, subscribed before the crash, untouched) got poses on both sides of it.
  const auto tum = readTum(listener_tum_);
  const auto launch_log = slurp(log("launch"));
  EXPECT_NE(launch_log.find("odom_listener: new world frame at t="), std::string::npos) << launch_log;
  EXPECT_NE(launch_log.find("1 new world frames"), std::string::npos) << launch_log;
  size_t tum_before = 0, tum_after = 0;
  const long long restart_us = (clipNs(kFaultS) + 500'000'000) / 1000;
  for (const auto& [t_us, v] : tum) (t_us < restart_us ? tum_before : tum_after) += 1;
  EXPECT_GT(tum_before, 10u);
  EXPECT_GT(tum_after, 20u);
  std::printf("  listener: %zu poses before the restart, %zu after\n", tum_before, tum_after);
}

TEST_F(Faults, KillReplayAndStartItAgain) {
  startReplay({});
  ASSERT_TRUE(waitPoseAt(kFaultS, 60s));
  kill(replay_.pid, SIGKILL);
  reap(replay_, 10s);
  // A sensor driver restarted by hand: it publishes from where the clip is 1 s later.
  startReplay({"--start", std::to_string(kFaultS + 1.0)});
  finish();
  expectBackendContinuedWithAte(kReplayRestartAteBoundM);
}

TEST_F(Faults, ReplayVanishesFor5s) {
  startReplay({});
  ASSERT_TRUE(waitPoseAt(kFaultS, 60s));
  kill(replay_.pid, SIGKILL);
  reap(replay_, 10s);
  std::this_thread::sleep_for(5s);  // the fault: no sensor data for 5 s (not a synchronization)
  startReplay({"--start", std::to_string(kFaultS + 5.0)});
  finish();
  // 5 s blind: too long to extrapolate, the backend initializes again (a new world frame).
  EXPECT_EQ(status_["msckf_backend"].detail("imu_gap_reinits"), 1);
  expectBackendReinitializedWithAte(kAteBoundM);
}

TEST_F(Faults, ReplayStartedMidMotionGivesOdometryWithin2s) {
  // A bag played from the middle (issue 16: `lmsckf_replay --start 40`): the clip from 6.3 s is in a hop until
  // 8.5 s, so only a dynamic initialization in motion starts the backend before the stop (static: >= 9.5 s).
  constexpr double kStartS = 6.3;
  startReplay({"--start", std::to_string(kStartS)});
  ASSERT_TRUE(waitPoseAt(kStartS, 60s)) << "no odometry\n" << slurp(log("launch"));
  int64_t first_t_ns = 0;
  {
    std::lock_guard<std::mutex> lock(m_);
    first_t_ns = poses_.front().o.t_ns;
  }
  const double first_s = lmsckf::toSeconds(first_t_ns - clipNs(kStartS));
  std::printf("  first pose %.2f s after the replay's first frame\n", first_s);
  EXPECT_LT(first_s, 2.0);
  finish();
  expectBackendContinuedWithAte(kAteBoundM);
}

TEST_F(Faults, TenPercentOfImagesDropped) {
  startReplay({"--inject", "drop-images=0.1", "--seed", "5"});
  finish();
  expectBackendContinuedWithAte(kAteBoundM);
  const long dropped = injected("dropped_images");
  EXPECT_GT(dropped, 20);
  // Every image the replay did not drop arrived; the halves left without a partner are counted.
  const long images = 2 * static_cast<long>(status_["replay"].messages_out);
  EXPECT_EQ(static_cast<long>(status_["stereo_enhancer"].messages_in) + drops("stereo_enhancer", "transport_lost"),
            images - dropped);
  EXPECT_GT(drops("stereo_enhancer", "pair_drops"), 0);
  std::printf("  %ld of %ld images dropped, enhancer received %lu, transport lost %ld, pair drops %ld, frames %ld\n",
              dropped, images, static_cast<unsigned long>(status_["stereo_enhancer"].messages_in),
              drops("stereo_enhancer", "transport_lost"), drops("stereo_enhancer", "pair_drops"),
              drops("stereo_enhancer", "frames"));
}

TEST_F(Faults, ImuGap0p3s) {
  startReplay({"--inject", "imu-gap=" + std::to_string(kFaultS) + ":0.3"});
  finish();
  EXPECT_EQ(injected("imu_gap_samples"), 60);
  expectBackendContinuedWithAte(kAteBoundM);
}

TEST_F(Faults, ImuGap1s) {
  startReplay({"--inject", "imu-gap=" + std::to_string(kFaultS) + ":1"});
  finish();
  EXPECT_EQ(injected("imu_gap_samples"), 200);
  expectBackendContinuedWithAte(kAteBoundM);
}

TEST_F(Faults, DuplicatedAndReorderedImu) {
  startReplay({"--inject",
               "imu-duplicate=" + std::to_string(kFaultS) + ":5,imu-reorder=" + std::to_string(kFaultS + 1.0) + ":5"});
  finish();
  EXPECT_EQ(injected("imu_duplicates"), 5);
  EXPECT_EQ(injected("imu_swaps"), 5);
  for (const char* c : {"gyro_bias_corrector", "feature_tracker", "msckf_backend"})
    EXPECT_EQ(drops(c, "dropped_out_of_order"), 10) << c;
  expectBackendContinuedWithAte(kAteBoundM);
}

TEST_F(Faults, NonFiniteImu) {
  startReplay({"--inject", "imu-nan=" + std::to_string(kFaultS) + ",imu-inf=" + std::to_string(kFaultS + 1.0)});
  finish();
  EXPECT_EQ(injected("imu_nan"), 1);
  EXPECT_EQ(injected("imu_inf"), 1);
  for (const char* c : {"gyro_bias_corrector", "feature_tracker", "msckf_backend"})
    EXPECT_EQ(drops(c, "dropped_non_finite"), 2) << c;
  expectBackendContinuedWithAte(kAteBoundM);
}

TEST_F(Faults, CorruptImages) {
  startReplay(
      {"--inject", "corrupt-image=" + std::to_string(kFaultS) + ",noise-image=" + std::to_string(kFaultS + 1.0)});
  finish();
  EXPECT_EQ(injected("corrupt_image"), 1);
  EXPECT_EQ(injected("noise_image"), 1);
  EXPECT_EQ(drops("stereo_enhancer", "dropped_wrong_format"), 1);  // data length != step x height
  EXPECT_EQ(drops("stereo_enhancer", "bad_input"), 1);             // the noise image is a valid message
  expectBackendContinuedWithAte(kAteBoundM);
}

TEST_F(Faults, WrongEncodingAndStep) {
  startReplay(
      {"--inject", "wrong-encoding=" + std::to_string(kFaultS) + ",wrong-step=" + std::to_string(kFaultS + 1.0)});
  finish();
  EXPECT_EQ(injected("wrong_encoding"), 1);
  EXPECT_EQ(injected("wrong_step"), 1);
  EXPECT_EQ(drops("stereo_enhancer", "bad_input"), 2);
  expectBackendContinuedWithAte(kAteBoundM);
}

TEST_F(Faults, BurstAt4xFor2s) {
  startReplay({"--inject", "burst=" + std::to_string(kFaultS) + ":2:4"});
  finish();
  expectBackendContinuedWithAte(kAteBoundM);
  // Nothing lost uncounted: every image arrived; frames the graph shed are in the queue drops.
  const long frames = static_cast<long>(status_["replay"].messages_out);
  EXPECT_EQ(static_cast<long>(status_["stereo_enhancer"].messages_in) + drops("stereo_enhancer", "transport_lost"),
            2 * frames);
  EXPECT_EQ(drops("stereo_enhancer", "frames") + drops("stereo_enhancer", "queue_drops") +
                drops("stereo_enhancer", "pair_drops") / 2,
            frames);
  std::printf("  burst: %ld frames, enhancer queue drops %ld, backend frames %ld\n", frames,
              drops("stereo_enhancer", "queue_drops"), drops("msckf_backend", "frames"));
  expectFramesAccountedFor();
}

}  // namespace
