#pragma once
// Feature ids on /lmsckf/features must stay unique across a restart of the
// tracker: the backend keys its tracks by id (msckf/estimator.h), and a
// restarted tracker numbers its features from 1 again, so without an offset its
// new tracks would continue old ones still alive in the backend's window.
#include <cstdint>

namespace lmsckf::dds {

/// Offset added to every feature id a tracker publishes: `restarts` (how often
/// lmsckf_launch restarted the process, processRestarts()) times 2^32. A
/// tracker's own ids stay below 2^32 (4e9 features: 2 years at 60 new features
/// per frame and 20 Hz), so ids of different generations never meet. 0 at the
/// first start: the graph publishes lmsckf_run's ids there.
inline uint64_t featureIdOffset(int restarts) {
  return restarts > 0 ? static_cast<uint64_t>(restarts) << 32 : 0;
}

}  // namespace lmsckf::dds
