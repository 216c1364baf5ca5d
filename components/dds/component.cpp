#include "dds/component.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "common/error.h"
#include "dds/conversions.h"

namespace lmsckf::dds {

ComponentOptions ComponentOptions::parse(int argc, char** argv, const std::string& default_name) {
  ComponentOptions o;
  o.name = default_name;
  o.dds.name = default_name;
  if (const char* d = std::getenv("LMSCKF_DOMAIN_ID")) o.dds.domain_id = std::atoi(d);
  const char* ros_security = std::getenv("ROS_SECURITY_ENABLE");
  if (const char* k = std::getenv("ROS_SECURITY_KEYSTORE"); k && ros_security && std::string(ros_security) == "true")
    o.dds.keystore = k;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw InputError(a, "needs a value");
      return argv[++i];
    };
    if (a == "--params") {
      o.params_file = value();
    } else if (a == "--domain") {
      const std::string v = value();
      try {
        o.dds.domain_id = std::stoi(v);
      } catch (const std::exception&) {
        throw InputError("--domain", "not a number: '" + v + "'");
      }
    } else if (a == "--transport") {
      o.dds.transport = parseTransportMode(value());
    } else if (a == "--dds-profile") {
      o.dds.profile_file = value();
    } else if (a == "--peer") {
      o.dds.initial_peers.push_back(value());
    } else if (a == "--remap") {
      o.remaps.add(value());
    } else if (a == "--keystore") {
      o.dds.keystore = value();
    } else if (a == "--enclave") {
      o.dds.enclave = value();
    } else if (a == "--handshake-stall-s") {
      const std::string v = value();
      char* end = nullptr;
      o.dds.handshake_stall_s = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !(o.dds.handshake_stall_s >= 0.0))
        throw InputError("--handshake-stall-s", "must be a number >= 0 (seconds; 0 = wait for ever), got '" + v + "'");
    } else if (a == "--best-effort") {
      o.best_effort = true;
    } else if (a == "--name") {
      o.name = value();
      o.dds.name = o.name;
    } else if (a == "--status-period") {
      o.status_period_s = std::atof(value().c_str());
      if (!(o.status_period_s > 0.0)) throw InputError("--status-period", "must be > 0");
    } else {
      o.extra.push_back(a);
    }
  }
  if (o.dds.domain_id < 0 || o.dds.domain_id > 232)
    throw InputError("--domain", "must be in [0, 232], got " + std::to_string(o.dds.domain_id));
  if (o.dds.enclave.empty()) o.dds.enclave = "/lmsckf/" + o.name;
  return o;
}

namespace {
std::atomic<bool> g_shutdown_requested{false};
}

void blockShutdownSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGUSR1);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

int waitForShutdown() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGUSR1);
  int sig = 0;
  sigwait(&set, &sig);
  return g_shutdown_requested ? 0 : sig;
}

bool waitUntilOrShutdown(const std::function<bool()>& done) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGUSR1);
  const timespec poll{0, 50'000'000};
  while (!done())
    if (sigtimedwait(&set, nullptr, &poll) > 0) return false;
  return true;
}

void requestShutdown() {
  g_shutdown_requested = true;
  kill(getpid(), SIGUSR1);
}

int processRestarts() {
  const char* r = std::getenv("LMSCKF_RESTARTS");
  return r ? std::max(0, std::atoi(r)) : 0;
}

void RateMeter::tick() {
  ++total_;
  std::lock_guard<std::mutex> lock(m_);
  const auto now = std::chrono::steady_clock::now();
  t_.push_back(now);
  if (t_.size() > 4096) t_.erase(t_.begin(), t_.begin() + 2048);
}

double RateMeter::hz(double window_s) const {
  std::lock_guard<std::mutex> lock(m_);
  const auto now = std::chrono::steady_clock::now();
  const auto from =
      now - std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(window_s));
  size_t n = 0;
  for (auto it = t_.rbegin(); it != t_.rend() && *it >= from; ++it) ++n;
  return static_cast<double>(n) / window_s;
}

StatusReporter::StatusReporter(Participant& participant, const ComponentOptions& options)
    : participant_(participant),
      name_(options.name),
      period_s_(options.status_period_s),
      writer_(participant, options.topic(topic::kStatus), StreamQos::estimate(1)) {
  details_["pid"] = std::to_string(getpid());
  details_["restarts"] = std::to_string(processRestarts());
  thread_ = std::thread([this] { loop(); });
}

StatusReporter::~StatusReporter() {
  stop();
}

void StatusReporter::setState(const std::string& state) {
  {
    std::lock_guard<std::mutex> lock(m_);
    if (state == state_) return;
    state_ = state;
    dirty_ = true;
  }
  cv_.notify_all();
}

void StatusReporter::setDetail(const std::string& key, const std::string& value) {
  std::lock_guard<std::mutex> lock(m_);
  details_[key] = value;
}

void StatusReporter::setReadyCheck(std::function<bool()> check) {
  {
    std::lock_guard<std::mutex> lock(m_);
    ready_check_ = std::move(check);
  }
  cv_.notify_all();
}

void StatusReporter::stop() {
  {
    std::lock_guard<std::mutex> lock(m_);
    if (stop_) return;
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  publish(false);
  writer_.waitForAcknowledgments(std::chrono::milliseconds(200));
}

void StatusReporter::publish(bool alive) {
  lmsckf_msgs::msg::ComponentStatus s;
  const int64_t now_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  std_msgs::msg::Header h;
  h.stamp(toTimeMsg(now_ns));
  h.frame_id("");
  s.header(h);
  s.name(name_);
  s.alive(alive);
  s.rate_in_hz(in_.hz());
  s.rate_out_hz(out_.hz());
  s.messages_in(in_.total());
  s.messages_out(out_.total());
  s.queue_drops(drops_);
  {
    std::lock_guard<std::mutex> lock(m_);
    s.state(alive ? state_ : "stopped");
    for (const auto& kv : details_) {
      lmsckf_msgs::msg::KeyValue k;
      k.key(kv.first);
      k.value(kv.second);
      s.details().push_back(k);
    }
  }
  writer_.write(s);
}

void StatusReporter::giveUpOnStalledHandshakes(bool any_peer) const {
  std::vector<std::string> stalled = participant_.stalledHandshakes();
  if (!any_peer)
    stalled.erase(std::remove_if(stalled.begin(), stalled.end(), [](const std::string& n) { return n != "replay"; }),
                  stalled.end());
  static std::atomic<bool> leaving{false};  // one shutdown per process
  if (stalled.empty() || leaving.exchange(true)) return;
  // Fast DDS has no call to restart one handshake; a new process has a new
  // participant and handshakes afresh. Nothing is lost: not ready yet means
  // nothing was processed.
  std::string names;
  for (const auto& n : stalled) names += (names.empty() ? "" : ", ") + n;
  std::fprintf(stderr,
               "%s: DDS-Security handshake with %s not done after %.0f s while waiting for the graph (a Fast DDS "
               "2.9 stall, docs/dds.md): exiting with %d so that lmsckf_launch starts this process again\n",
               name_.c_str(), names.c_str(), participant_.config().handshake_stall_s, kExitHandshakeStalled);
  std::fflush(stderr);
  // Leave through main's ordinary shutdown: deleting the participant sends
  // its dispose, so every peer drops its endpoints at once. After a bare
  // _exit the peers kept them matched until the lease ran out (20 s): a
  // listener stayed "ready" on the dead backend's odometry writer while the
  // replay ran and never heard of the new backend (docs/dds.md, "Handshake
  // stalls"). The exit status stays kExitHandshakeStalled, also if the
  // shutdown hangs.
  std::atexit([] { _exit(kExitHandshakeStalled); });
  std::thread([] {
    std::this_thread::sleep_for(std::chrono::seconds(5));
    _exit(kExitHandshakeStalled);
  }).detach();
  requestShutdown();
}

void StatusReporter::loop() {
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s_));
  Clock::time_point next_periodic = Clock::now() + period;
  std::unique_lock<std::mutex> lock(m_);
  while (!stop_) {
    // "ready" before the first input is a promise that the data path is
    // matched: re-checked, so a peer that left (its writer unmatched) puts
    // this component back to "waiting" and a lossless replay waits again.
    const bool polling = (state_ == "waiting" || (state_ == "ready" && !had_input_)) && ready_check_;
    const Clock::time_point wake =
        polling ? std::min(next_periodic, Clock::now() + std::chrono::milliseconds(50)) : next_periodic;
    cv_.wait_until(lock, wake, [&] { return stop_ || dirty_; });
    if (stop_) break;
    if (polling) {
      auto check = ready_check_;
      lock.unlock();
      const bool ready = check();
      lock.lock();
      if (ready && state_ == "waiting") {
        state_ = "ready";
        dirty_ = true;
      } else if (!ready && state_ == "ready" && !had_input_) {
        state_ = "waiting";
        dirty_ = true;
      }
    }
    // Until it is ready (waiting for the calibration, for its peers) a
    // stalled handshake may be why; ready but not fed yet, only one with the
    // replay, which must hear this status to start (with any other peer a
    // restart now could lose the replay's first frame). After the first
    // input a stall with, say, a late planner must not end a component.
    const bool waiting = state_ == "starting" || state_.rfind("waiting", 0) == 0;
    if ((waiting || state_ == "ready") && !had_input_) {
      lock.unlock();
      giveUpOnStalledHandshakes(waiting);
      lock.lock();
    } else if (!waiting && state_ != "ready") {
      had_input_ = true;
    }
    const bool periodic = Clock::now() >= next_periodic;
    if (state_ == "starting" || (!dirty_ && !periodic)) continue;  // nothing announced / nothing due
    dirty_ = false;
    next_periodic = Clock::now() + period;
    lock.unlock();
    publish(true);
    lock.lock();
  }
}

}  // namespace lmsckf::dds
