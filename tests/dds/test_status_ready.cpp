// dds/component.h StatusReporter: "ready" before the first input is re-checked,
// so a component whose matched peer leaves goes back to "waiting" (a lossless
// replay then waits again instead of feeding a graph with a hole in it: the
// secure two-host test lost every pose of a listener that was "ready" on a
// backend that had just been restarted, docs/dds.md "Handshake stalls").
// Three participants in this process, shared memory only: the component, a
// peer with the writer it needs, and an observer of /lmsckf/status.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "dds/component.h"
#include "dds/endpoint.h"
#include "dds/participant.h"
#include "dds/qos.h"
#include "dds/topics.h"
#include "shm_only.h"

namespace lmsckf::dds {
namespace {

using namespace std::chrono_literals;

ParticipantConfig shmOnly(const std::string& name) {
  return shmOnlyConfig(name, 61);
}

/// The states one component announced on /lmsckf/status, in order.
class StateLog {
 public:
  StateLog(Participant& p, const std::string& status_topic, std::string name)
      : name_(std::move(name)),
        reader_(p, status_topic, StreamQos::estimate(1),
                [this](const lmsckf_msgs::msg::ComponentStatus& s, const fdds::SampleInfo&) {
                  if (s.name() != name_) return;
                  std::lock_guard<std::mutex> lock(m_);
                  if (states_.empty() || states_.back() != s.state()) states_.push_back(s.state());
                  cv_.notify_all();
                }) {}
  /// True once the last announced state is `state` (within `timeout`).
  bool waitFor(const std::string& state, std::chrono::seconds timeout) {
    std::unique_lock<std::mutex> lock(m_);
    return cv_.wait_for(lock, timeout, [&] { return !states_.empty() && states_.back() == state; });
  }
  std::vector<std::string> states() {
    std::lock_guard<std::mutex> lock(m_);
    return states_;
  }

 private:
  std::string name_;
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<std::string> states_;
  Reader<lmsckf_msgs::msg::ComponentStatus> reader_;
};

TEST(StatusReporter, ReadyGoesBackToWaitingWhenTheMatchedWriterLeavesBeforeTheFirstInput) {
  const std::string data_topic = "rt/test_status_ready_" + std::to_string(getpid()) + "/imu";
  ComponentOptions opt;
  opt.name = "ready_listener";
  opt.status_period_s = 0.2;
  opt.remaps.set("/lmsckf/status", "/test_status_ready_" + std::to_string(getpid()) + "/status");
  Participant observer(shmOnly("observer"));
  StateLog log(observer, opt.topic(topic::kStatus), opt.name);

  Participant component(shmOnly(opt.name));
  Reader<sensor_msgs::msg::Imu> input(component, data_topic, StreamQos::sensor(true, 10),
                                      [](const sensor_msgs::msg::Imu&, const fdds::SampleInfo&) {});
  StatusReporter status(component, opt);
  status.setReadyCheck([&] { return input.matched() > 0; });
  status.setState("waiting");
  ASSERT_TRUE(log.waitFor("waiting", 10s));

  auto peer = std::make_unique<Participant>(shmOnly("peer"));
  auto writer = std::make_unique<Writer<sensor_msgs::msg::Imu>>(*peer, data_topic, StreamQos::sensor(true, 10));
  ASSERT_TRUE(log.waitFor("ready", 10s));
  // The peer leaves (as a process restarted for a stalled handshake does):
  // nothing was received yet, so the component is no longer ready.
  writer.reset();
  peer.reset();
  ASSERT_TRUE(log.waitFor("waiting", 10s)) << "still " << log.states().back();
  // A new peer: ready again.
  peer = std::make_unique<Participant>(shmOnly("peer2"));
  writer = std::make_unique<Writer<sensor_msgs::msg::Imu>>(*peer, data_topic, StreamQos::sensor(true, 10));
  ASSERT_TRUE(log.waitFor("ready", 10s));
  EXPECT_EQ(log.states(), (std::vector<std::string>{"waiting", "ready", "waiting", "ready"}));
  status.stop();
}

}  // namespace
}  // namespace lmsckf::dds
