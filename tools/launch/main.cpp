// lmsckf_launch: starts the processes of a graph file that belong to this
// host, prefixes their output with "[name] ", and stops them all cleanly
// (SIGINT, then SIGKILL after a grace period) on Ctrl-C, when a component
// dies, or when an `ends_graph` component (the replay) finishes; a component
// with `restart: on-failure|always` is restarted instead (up to max_restarts).
// Every child gets LMSCKF_RESTARTS=<n> in its environment: how often the
// launcher has restarted it (0 at the first start), so that a component can
// announce that it came back (msckf_backend: a new world frame).
// --drain-s S: when the `ends_graph` component finishes, give the others S
// seconds to process what is still in flight (the last frames) before they
// are stopped (default 0: stop at once).
//
//   lmsckf_launch FILE.yaml [--only a,b] [--host NAME] [--set key=value]...
//                 [--domain N] [--grace-s S] [--drain-s S] [--dry-run]
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "common/error.h"
#include "launch_graph.h"

extern char** environ;

namespace {
using lmsckf::launch::ComponentSpec;
using lmsckf::launch::GraphSpec;

std::mutex g_out;

void say(const std::string& name, const std::string& line) {
  std::lock_guard<std::mutex> lock(g_out);
  std::fprintf(stdout, "[%s] %s\n", name.c_str(), line.c_str());
  std::fflush(stdout);
}

struct Proc {
  const ComponentSpec* spec = nullptr;
  pid_t pid = -1;
  int restarts = 0;
  std::thread reader;
};

/// Starts one component with stdout+stderr into a pipe read by a prefixing thread.
void start(Proc& p, const GraphSpec& g, const std::string& bin_dir) {
  const std::vector<std::string> cmd = g.commandLine(*p.spec, bin_dir);
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 2);
  posix_spawn_file_actions_addclose(&fa, fds[0]);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);  // children get normal signal handling
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  std::vector<char*> argv;
  std::vector<std::string> copy = cmd;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::string restarts = "LMSCKF_RESTARTS=" + std::to_string(p.restarts);
  std::vector<char*> envp;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "LMSCKF_RESTARTS=", 16) != 0) envp.push_back(*e);
  envp.push_back(restarts.data());
  envp.push_back(nullptr);
  const int rc = posix_spawn(&p.pid, argv[0], &fa, &attr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    p.pid = -1;
    throw std::runtime_error("cannot start " + cmd[0] + ": " + std::strerror(rc));
  }
  std::string shown;
  for (const auto& a : cmd) shown += (shown.empty() ? "" : " ") + a;
  say("launch", "started " + p.spec->name + " (pid " + std::to_string(p.pid) + "): " + shown);
  if (p.reader.joinable()) p.reader.join();
  const std::string name = p.spec->name;
  p.reader = std::thread([fd = fds[0], name] {
    std::string buf;
    char chunk[4096];
    for (;;) {
      const ssize_t n = read(fd, chunk, sizeof chunk);
      if (n <= 0) break;
      buf.append(chunk, static_cast<size_t>(n));
      size_t pos;
      while ((pos = buf.find('\n')) != std::string::npos) {
        say(name, buf.substr(0, pos));
        buf.erase(0, pos + 1);
      }
    }
    if (!buf.empty()) say(name, buf);
    close(fd);
  });
}

void stopAll(std::vector<Proc>& procs, double grace_s) {
  for (auto& p : procs)
    if (p.pid > 0) kill(p.pid, SIGINT);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
  for (;;) {
    bool any = false;
    for (auto& p : procs) {
      if (p.pid <= 0) continue;
      int st = 0;
      if (waitpid(p.pid, &st, WNOHANG) == p.pid) {
        say("launch", p.spec->name + " stopped");
        p.pid = -1;
      } else {
        any = true;
      }
    }
    if (!any) break;
    if (std::chrono::steady_clock::now() > end) {
      for (auto& p : procs)
        if (p.pid > 0) {
          say("launch", p.spec->name + " did not stop within the grace period: SIGKILL");
          kill(p.pid, SIGKILL);
          waitpid(p.pid, nullptr, 0);
          p.pid = -1;
        }
      break;
    }
    // Polling children's exits during shutdown (waitpid has no timeout).
    usleep(20000);
  }
  for (auto& p : procs)
    if (p.reader.joinable()) p.reader.join();
}

std::set<std::string> split(const std::string& s) {
  std::set<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.insert(item);
  return out;
}

int run(int argc, char** argv) {
  std::string file, host;
  std::set<std::string> only;
  std::map<std::string, std::string> sets;
  int domain = -1;
  double grace_s = 5.0;
  double drain_s = 0.0;
  bool dry = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw lmsckf::InputError(a, "needs a value");
      return argv[++i];
    };
    if (a == "--only") {
      only = split(value());
    } else if (a == "--host") {
      host = value();
    } else if (a == "--set") {
      const std::string kv = value();
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) throw lmsckf::InputError("--set", "expected key=value, got '" + kv + "'");
      sets[kv.substr(0, eq)] = kv.substr(eq + 1);
    } else if (a == "--domain") {
      domain = std::stoi(value());
    } else if (a == "--grace-s") {
      grace_s = std::stod(value());
    } else if (a == "--drain-s") {
      drain_s = std::stod(value());
      if (!(drain_s >= 0.0)) throw lmsckf::InputError("--drain-s", "must be >= 0");
    } else if (a == "--dry-run") {
      dry = true;
    } else if (a == "-h" || a == "--help") {
      std::cout << "usage: lmsckf_launch FILE.yaml [--only a,b] [--host NAME] [--set key=value]... [--domain N] "
                   "[--grace-s S] [--drain-s S] [--dry-run]\n";
      return 0;
    } else if (file.empty() && a.rfind("--", 0) != 0) {
      file = a;
    } else {
      throw lmsckf::InputError(a, "unknown argument");
    }
  }
  if (file.empty()) throw lmsckf::InputError("lmsckf_launch", "a graph file is required");
  GraphSpec g = GraphSpec::load(file, sets);
  if (domain >= 0) {
    if (domain > 232) throw lmsckf::InputError("--domain", "must be in [0, 232]");
    g.domain_id = domain;
  }
  for (const auto& n : only) {
    bool found = false;
    for (const auto& c : g.components) found = found || c.name == n;
    if (!found) throw lmsckf::InputError("--only", "no component '" + n + "' in " + file);
  }
  if (!host.empty() && !g.hosts.empty() && !g.hosts.count(host))
    throw lmsckf::InputError("--host", "'" + host + "' is not a host of " + file);
  const std::string bin_dir = std::filesystem::canonical("/proc/self/exe").parent_path().string();

  std::vector<Proc> procs;
  procs.reserve(g.components.size());
  for (const auto& c : g.components) {
    if (!only.empty() && !only.count(c.name)) continue;
    if (!host.empty() && !c.host.empty() && c.host != host) continue;
    Proc p;
    p.spec = &c;
    procs.push_back(std::move(p));
  }
  if (procs.empty()) throw lmsckf::InputError(file, "no component to run on this host");
  if (dry) {
    for (const auto& p : procs) {
      std::string shown;
      for (const auto& a : g.commandLine(*p.spec, bin_dir)) shown += (shown.empty() ? "" : " ") + a;
      std::cout << shown << "\n";
    }
    return 0;
  }

  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGCHLD);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  say("launch", "graph " + file + ", domain " + std::to_string(g.domain_id) + ", transport " + g.transport + ", " +
                    std::to_string(procs.size()) + " processes" + (host.empty() ? "" : " on host " + host));
  // A component that cannot be started (binary missing, or being replaced: ETXTBSY) stops the graph
  // the usual way, instead of the launcher dying and leaving the others running.
  auto started = [&](Proc& p) {
    try {
      start(p, g, bin_dir);
      return true;
    } catch (const std::runtime_error& e) {
      say("launch", std::string(e.what()) + ": stopping the graph");
      return false;
    }
  };
  for (auto& p : procs)
    if (!started(p)) {
      stopAll(procs, grace_s);
      return 1;
    }

  int exit_code = 0;
  bool graph_ended = false;
  for (;;) {
    int sig = 0;
    sigwait(&set, &sig);
    if (sig == SIGINT || sig == SIGTERM) {
      say("launch", std::string("got ") + (sig == SIGINT ? "SIGINT" : "SIGTERM") + ": stopping the graph");
      break;
    }
    bool stop = false;
    for (auto& p : procs) {
      if (p.pid <= 0) continue;
      int st = 0;
      if (waitpid(p.pid, &st, WNOHANG) != p.pid) continue;
      const bool clean = WIFEXITED(st) && WEXITSTATUS(st) == 0;
      const std::string how = WIFEXITED(st) ? "exited with " + std::to_string(WEXITSTATUS(st))
                                            : "was killed by signal " + std::to_string(WTERMSIG(st));
      p.pid = -1;
      const auto r = p.spec->restart;
      const bool restart =
          (r == ComponentSpec::Restart::kAlways || (r == ComponentSpec::Restart::kOnFailure && !clean)) &&
          p.restarts < p.spec->max_restarts;
      if (restart) {
        ++p.restarts;
        say("launch", p.spec->name + " " + how + ": restart " + std::to_string(p.restarts) + "/" +
                          std::to_string(p.spec->max_restarts));
        if (!started(p)) {
          exit_code = 1;
          stop = true;
        }
      } else if (clean && p.spec->ends_graph) {
        char drain[64] = "";
        if (drain_s > 0.0) std::snprintf(drain, sizeof drain, " after a %.1f s drain", drain_s);
        say("launch", p.spec->name + " finished: stopping the graph" + drain);
        graph_ended = true;
        stop = true;
      } else {
        say("launch", p.spec->name + " " + how + ": stopping the graph");
        exit_code = clean ? 0 : 1;
        stop = true;
      }
    }
    if (stop) break;
  }
  if (graph_ended && drain_s > 0.0) {
    // The drain period: a signal ends it early (SIGCHLD is left for stopAll).
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(drain_s);
    for (auto now = std::chrono::steady_clock::now(); now < end; now = std::chrono::steady_clock::now()) {
      const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(end - now).count();
      const timespec ts{static_cast<time_t>(left / 1'000'000'000), static_cast<long>(left % 1'000'000'000)};
      const int sig = sigtimedwait(&set, nullptr, &ts);
      if (sig == SIGINT || sig == SIGTERM) break;
    }
  }
  stopAll(procs, grace_s);
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "lmsckf_launch: " << e.what() << "\n";
    return 2;
  }
}
