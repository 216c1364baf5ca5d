#pragma once
// The input policy (pipeline/input_guard.h) in a component: bad messages are
// dropped, counted by fault in the status and logged with topic and stamp,
// exactly as lmsckf_run drops them. Components never stop on bad input.
#include <cstdio>
#include <iostream>
#include <string>

#include "dds/component.h"
#include "dds/messages.h"
#include "pipeline/input_guard.h"

namespace lmsckf::dds {

/// A non-strict guard that logs "<component>: dropped <fault>: <topic ...>: <what>" to stderr.
inline pipeline::InputGuard makeInputGuard(const std::string& component) {
  return pipeline::InputGuard(false,
                              [component](const std::string& line) { std::cerr << component << ": " << line << "\n"; });
}

/// How a message is named in drop logs: "<topic> stamp <sec>.<nanosec>" (the
/// raw header stamp, printed even when it is invalid).
inline std::string messageName(const std::string& topic, const builtin_interfaces::msg::Time& stamp) {
  char buf[48];
  std::snprintf(buf, sizeof buf, " stamp %d.%09u", stamp.sec(), stamp.nanosec());
  return topic + buf;
}

/// Status details: bad_input = all dropped inputs, and dropped_<fault> for
/// each fault seen (dropped_non_finite, dropped_out_of_order, ...).
inline void reportInputDrops(StatusReporter& status, const pipeline::InputGuard& guard) {
  status.setDetail("bad_input", std::to_string(guard.dropped()));
  for (size_t f = 0; f < pipeline::InputGuard::kFaults; ++f) {
    const auto fault = static_cast<InputFault>(f);
    if (guard.dropped(fault) > 0)
      status.setDetail(std::string("dropped_") + toString(fault), std::to_string(guard.dropped(fault)));
  }
}

}  // namespace lmsckf::dds
