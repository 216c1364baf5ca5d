#pragma once
// Small helpers shared by component mains: parameters, stamps.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "common/error.h"

namespace lmsckf::dds {

/// CLOCK_MONOTONIC (std::chrono::steady_clock on Linux) in ns: one clock for every process on a host, so it
/// measures latency across processes there; unlike the wall clock it does not step or slew when the time is
/// set (NTP, a VM's clock sync), which moved a 10-minute soak's latency by seconds. Meaningless across hosts.
inline int64_t steadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// Removes "--flag VALUE" from `extra`; returns VALUE or `fallback`.
inline std::string takeOption(std::vector<std::string>& extra, const std::string& flag, const std::string& fallback) {
  for (size_t i = 0; i < extra.size(); ++i) {
    if (extra[i] != flag) continue;
    if (i + 1 >= extra.size()) throw InputError(flag, "needs a value");
    const std::string v = extra[i + 1];
    extra.erase(extra.begin() + static_cast<long>(i), extra.begin() + static_cast<long>(i) + 2);
    return v;
  }
  return fallback;
}
/// Removes "--flag"; true when present.
inline bool takeFlag(std::vector<std::string>& extra, const std::string& flag) {
  for (size_t i = 0; i < extra.size(); ++i) {
    if (extra[i] == flag) {
      extra.erase(extra.begin() + static_cast<long>(i));
      return true;
    }
  }
  return false;
}
/// Throws InputError for any argument left over.
inline void rejectUnknown(const std::vector<std::string>& extra) {
  if (!extra.empty()) throw InputError(extra.front(), "unknown argument");
}

}  // namespace lmsckf::dds
