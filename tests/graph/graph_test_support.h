#pragma once
// Shared by the component-graph tests (test_graph.cpp, test_graph_netns.cpp):
// spawning and reaping processes with logs, the synthetic clip, the
// lmsckf_run reference trajectory and the TUM comparison.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/spawn_logged.h"

namespace lmsckf::test::graph {

namespace fs = std::filesystem;
inline const std::string kBin = LMSCKF_BIN_DIR;
inline const std::string kSrc = LMSCKF_SOURCE_DIR;
inline const std::string kParams = kSrc + "/launch_cfg/params/pipeline.yaml";

struct Child {
  pid_t pid = -1;
  std::string name;
};

/// Starts argv[0] (searched in PATH when it has no '/') with stdout+stderr appended to `log`.
inline Child spawnCommand(std::vector<std::string> argv_strings, const std::string& log) {
  Child c;
  c.name = argv_strings.front();
  c.pid = spawnLogged(std::move(argv_strings), log, /*append=*/true);
  return c;
}

/// Starts build/bin/<name> <args>.
inline Child spawn(const std::string& name, std::vector<std::string> args, const std::string& log) {
  args.insert(args.begin(), kBin + "/" + name);
  Child c = spawnCommand(std::move(args), log);
  c.name = name;
  return c;
}

/// Waits for the child; SIGKILL after `timeout`. Returns the exit status (-1: killed/failed).
inline int waitChild(const Child& c, std::chrono::seconds timeout) {
  if (c.pid <= 0) return -1;
  const auto end = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  for (;;) {
    const pid_t r = waitpid(c.pid, &status, WNOHANG);
    if (r == c.pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (r < 0) return -1;  // not our child (already reaped)
    if (std::chrono::steady_clock::now() > end) {
      kill(c.pid, SIGKILL);
      waitpid(c.pid, &status, 0);
      return -1;
    }
    // Polling a child's exit: waitpid has no timeout variant.
    usleep(20000);
  }
}

/// waitChild, then forgets the pid (so that a later stop() cannot signal a reused pid).
inline int reap(Child& c, std::chrono::seconds timeout) {
  const int rc = waitChild(c, timeout);
  c.pid = -1;
  return rc;
}

/// SIGINT, then SIGKILL after 10 s.
inline void stop(const Child& c) {
  if (c.pid > 0) {
    kill(c.pid, SIGINT);
    waitChild(c, std::chrono::seconds(10));
  }
}

/// Runs a command to completion (timeout `t`); returns its exit status, output appended to `log`.
inline int runCommand(const std::vector<std::string>& argv, const std::string& log,
                      std::chrono::seconds t = std::chrono::seconds(30)) {
  return waitChild(spawnCommand(argv, log), t);
}

/// TUM file -> {t in microseconds: [x y z qx qy qz qw]}.
inline std::map<long long, std::vector<double>> readTum(const std::string& file) {
  std::map<long long, std::vector<double>> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    double t = 0;
    std::vector<double> v(7);
    ss >> t;
    for (double& x : v) ss >> x;
    if (ss) out[std::llround(t * 1e6)] = v;  // microsecond key
  }
  return out;
}

inline std::string slurp(const std::string& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Writes the short synthetic clip every graph test uses into `clip` (3 s,
/// 61 stereo frames, 601 IMU samples; deterministic). Returns "" or the error.
inline std::string makeClip(const std::string& clip, const std::string& log) {
  const int rc =
      waitChild(spawn("lmsckf_synth",
                      {"--builtin", "demo", "--out", clip, "--duration", "3", "--difficulty", "easy", "--force"}, log),
                std::chrono::seconds(120));
  return rc == 0 ? "" : "lmsckf_synth failed (" + std::to_string(rc) + "):\n" + slurp(log);
}

/// lmsckf_run on `clip` with the graph's parameter file, trajectory into `tum`. Returns "" or the error.
inline std::string runReference(const std::string& clip, const std::string& tum, const std::string& log) {
  const int rc = waitChild(spawn("lmsckf_run", {"--dataset", clip, "--config", kParams, "--out", tum, "--quiet"}, log),
                           std::chrono::seconds(120));
  return rc == 0 ? "" : "lmsckf_run failed (" + std::to_string(rc) + "):\n" + slurp(log);
}

/// The four components of the one-host graph over shared memory on `domain`, parameters `params`, calibration
/// from the replay (on the graph), logs `<dir>/<component>.log`. A pid <= 0 in the result: not started.
inline std::vector<Child> spawnGraphComponents(const std::string& domain, const std::string& params,
                                               const fs::path& dir) {
  std::vector<Child> out;
  for (const char* c : {"stereo_enhancer", "gyro_bias_corrector", "feature_tracker", "msckf_backend"}) {
    std::vector<std::string> args = {"--domain", domain, "--transport", "shm", "--params", params, "--name", c};
    // Releases the last frame (no IMU after it) well before the replay's 5 s ack timeout;
    // mid-stream, lossless pacing never relies on it (the next IMU sample is already published).
    if (std::string(c) == "feature_tracker" || std::string(c) == "msckf_backend")
      args.insert(args.end(), {"--max-wait-ms", "1000"});
    out.push_back(spawn(std::string("lmsckf_") + c, args, (dir / (std::string(c) + ".log")).string()));
  }
  return out;
}

/// An odometry listener writing `count` poses to `tum`, and a lossless replay of `clip` that waits for it and
/// the four components (logs `<dir>/listener.log`, `<dir>/replay.log`).
struct LosslessRun {
  Child listener, replay;
};
inline LosslessRun spawnLosslessRun(const std::string& domain, const std::string& clip, const std::string& tum,
                                    size_t count, const fs::path& dir) {
  LosslessRun r;
  r.listener =
      spawn("lmsckf_odom_listener",
            {"--domain", domain, "--transport", "shm", "--tum", tum, "--count", std::to_string(count), "--quiet"},
            (dir / "listener.log").string());
  r.replay = spawn("lmsckf_replay",
                   {"--domain", domain, "--transport", "shm", "--dataset", clip, "--rate", "lossless", "--wait-for",
                    "stereo_enhancer,gyro_bias_corrector,feature_tracker,msckf_backend,odom_listener", "--no-progress"},
                   (dir / "replay.log").string());
  return r;
}

/// Position comparison of two trajectories keyed by stamp.
struct TrajectoryDiff {
  size_t compared = 0;
  std::vector<long long> missing_us;  ///< stamps of `expected` absent from `actual`
  double max_position_m = 0.0;
};

inline TrajectoryDiff comparePositions(const std::map<long long, std::vector<double>>& expected,
                                       const std::map<long long, std::vector<double>>& actual) {
  TrajectoryDiff d;
  for (const auto& [t_us, e] : expected) {
    const auto it = actual.find(t_us);
    if (it == actual.end()) {
      d.missing_us.push_back(t_us);
      continue;
    }
    ++d.compared;
    const double dist = std::sqrt(std::pow(it->second[0] - e[0], 2) + std::pow(it->second[1] - e[1], 2) +
                                  std::pow(it->second[2] - e[2], 2));
    d.max_position_m = std::max(d.max_position_m, dist);
  }
  return d;
}

}  // namespace lmsckf::test::graph
