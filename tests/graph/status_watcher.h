// StatusWatcher: the latest lmsckf_msgs/ComponentStatus of every component on
// a domain, and a wait for a condition on one of them (graph tests).
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <string>

#include "dds/component.h"
#include "dds/endpoint.h"
#include "dds/participant.h"
#include "dds/topics.h"

namespace lmsckf::test::graph {

/// The latest ComponentStatus of every component on the domain.
class StatusWatcher {
 public:
  struct Status {
    std::string state;
    std::map<std::string, std::string> details;
  };
  explicit StatusWatcher(dds::Participant& p)
      : reader_(p, dds::rosTopic(dds::topic::kStatus), dds::StreamQos::estimate(10),
                [this](const lmsckf_msgs::msg::ComponentStatus& s, const dds::fdds::SampleInfo&) {
                  std::lock_guard<std::mutex> lock(m_);
                  Status& st = latest_[s.name()];
                  st.state = s.alive() ? s.state() : "stopped";
                  for (const auto& kv : s.details()) st.details[kv.key()] = kv.value();
                  cv_.notify_all();
                }) {}
  /// Waits until `name`'s latest status satisfies `pred`; returns that status (state "" on timeout).
  Status waitFor(const std::string& name, const std::function<bool(const Status&)>& pred,
                 std::chrono::seconds timeout) {
    std::unique_lock<std::mutex> lock(m_);
    const bool ok = cv_.wait_for(lock, timeout, [&] {
      const auto it = latest_.find(name);
      return it != latest_.end() && pred(it->second);
    });
    return ok ? latest_[name] : Status{};
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::map<std::string, Status> latest_;
  dds::Reader<lmsckf_msgs::msg::ComponentStatus> reader_;
};

}  // namespace lmsckf::test::graph
