#pragma once
// What every component process shares: command-line options, the
// participant, signal handling and health (ComponentStatus) publishing.
//
//   <component> [--params FILE] [--domain N] [--transport shm+udp|udp|shm]
//               [--dds-profile FILE.xml] [--peer IPv4]... [--remap from:=to]...
//               [--best-effort] [--name NAME] [--status-period S]
//               [--keystore DIR [--enclave /lmsckf/NAME] [--handshake-stall-s S]]
// --keystore turns DDS-Security on (dds/security.h); the enclave defaults to
// /lmsckf/<name>; --handshake-stall-s (15; 0 = never) is how long a component
// that is not ready waits for a stalled handshake before it exits (75). As in ROS 2, ROS_SECURITY_ENABLE=true with
// ROS_SECURITY_KEYSTORE=DIR in the environment does the same.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "dds/endpoint.h"
#include "dds/participant.h"
#include "dds/qos.h"
#include "dds/topics.h"

namespace lmsckf::dds {

struct ComponentOptions {
  std::string name;         ///< component name (status, logs)
  std::string params_file;  ///< module parameters (launch_cfg/params/*.yaml); "" = defaults
  ParticipantConfig dds;
  Remaps remaps;
  /// Sensor streams best-effort (ROS 2 sensor-data QoS) instead of reliable.
  bool best_effort = false;
  double status_period_s = 1.0;
  /// Arguments this parser did not consume (component-specific flags).
  std::vector<std::string> extra;

  /// Parses the common flags; LMSCKF_DOMAIN_ID in the environment sets the
  /// default domain. Throws InputError naming the bad flag.
  static ComponentOptions parse(int argc, char** argv, const std::string& default_name);
  /// Sensor stream QoS for this run (reliable unless --best-effort).
  StreamQos sensorQos(int depth) const { return StreamQos::sensor(!best_effort, depth); }
  /// DDS name of a ROS topic after remapping.
  std::string topic(const std::string& ros_name) const { return rosTopic(remaps.resolve(ros_name)); }
};

/// Blocks SIGINT/SIGTERM in every thread (call first in main, before any
/// thread exists) so that waitForShutdown() receives them synchronously.
void blockShutdownSignals();
/// Waits for SIGINT/SIGTERM or requestShutdown(); returns the signal (0 if requested).
int waitForShutdown();
void requestShutdown();
/// Waits until `done()` holds (polled every 50 ms) or a shutdown signal /
/// requestShutdown() arrives (consumed: returns false). For start-up waits of
/// the main thread (e.g. for the calibration) that must stay interruptible.
bool waitUntilOrShutdown(const std::function<bool()>& done);

/// How often lmsckf_launch has restarted this process (LMSCKF_RESTARTS in the
/// environment; 0 when absent, i.e. a first start or a process not started by
/// the launcher).
int processRestarts();

/// Exit code of a component that gave up waiting for a stalled DDS-Security
/// handshake (StatusReporter, dds/peer_monitor.h); the launcher's
/// `restart: on-failure` starts it again.
constexpr int kExitHandshakeStalled = 75;

/// Rate over a sliding window of the last `window_s` seconds.
class RateMeter {
 public:
  void tick();
  double hz(double window_s = 2.0) const;
  uint64_t total() const { return total_; }

 private:
  mutable std::mutex m_;
  std::vector<std::chrono::steady_clock::time_point> t_;
  std::atomic<uint64_t> total_{0};
};

/// Publishes lmsckf_msgs/ComponentStatus on /lmsckf/status every period and
/// on every state change; a last message with alive=false at stop(). Every
/// status carries the details `pid` (so that a supervisor or a fault test can
/// tell a restarted process from the old one) and `restarts` (processRestarts()).
class StatusReporter {
 public:
  StatusReporter(Participant& participant, const ComponentOptions& options);
  ~StatusReporter();
  void countIn() { in_.tick(); }
  void countOut() { out_.tick(); }
  void countDrop(uint64_t n = 1) { drops_ += n; }
  void setState(const std::string& state);
  void setDetail(const std::string& key, const std::string& value);
  /// While the state is "waiting", `check` is polled every 50 ms; once it
  /// holds (every reader/writer of the data path matched) the state becomes
  /// "ready". Lossless replay waits for "ready" before publishing anything.
  /// Until the first input `check` is polled in "ready" too: when it fails
  /// again (a matched peer left) the state goes back to "waiting".
  /// Until ready (also while it waits for the calibration), and until its
  /// first input for a stall with the replay, a DDS-Security handshake stalled for
  /// ParticipantConfig::handshake_stall_s ends the process with
  /// kExitHandshakeStalled (a message on stderr names the peers) after an
  /// ordinary shutdown (requestShutdown(): the participant is deleted, so its
  /// peers unmatch its endpoints at once).
  void setReadyCheck(std::function<bool()> check);
  void stop();

 private:
  void publish(bool alive);
  void loop();
  /// `any_peer` false: only a stall with the participant named "replay" counts.
  void giveUpOnStalledHandshakes(bool any_peer) const;

  Participant& participant_;
  std::string name_;
  double period_s_;
  Writer<lmsckf_msgs::msg::ComponentStatus> writer_;
  RateMeter in_, out_;
  std::atomic<uint64_t> drops_{0};
  std::mutex m_;
  std::condition_variable cv_;
  std::string state_ = "starting";
  std::map<std::string, std::string> details_;
  std::function<bool()> ready_check_;
  bool stop_ = false;
  bool dirty_ = false;      // nothing is published before the first setState()
  bool had_input_ = false;  // a state past "ready" was seen
  std::thread thread_;
};

}  // namespace lmsckf::dds
