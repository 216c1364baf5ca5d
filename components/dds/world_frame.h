#pragma once
// How /lmsckf/odometry announces a new world frame.
//
// The backend's world frame is gravity aligned with the origin and yaw of the
// IMU at initialization (msckf/estimator.h). A backend that initializes from
// scratch again - a process restarted by lmsckf_launch, or an online reset that
// had no finite state to keep - publishes in a new world frame that does not
// continue the old one (position and yaw jump). Its first kNewWorldFramePoses
// poses carry kNewWorldFrameVariance on the x, y, z and yaw (rotZ) diagonal of
// the pose covariance: "unknown relative to what you had". A planner that sees
// a flagged pose after unflagged ones (or a first pose that is flagged) re-anchors
// its map; one that only weighs poses by their covariance ignores them for
// half a second. The first initialization of a process that was not restarted
// starts the only frame there is and is not flagged.
#include <cstdint>

#include "common/odometry.h"

namespace lmsckf::dds {

/// Position (m^2) and yaw (rad^2) variance of a pose that starts a new world frame.
inline constexpr double kNewWorldFrameVariance = 1e6;
/// Poses flagged per new world frame (0.5 s at 20 Hz).
inline constexpr int kNewWorldFramePoses = 10;
/// Keep-last depth of /lmsckf/odometry (transient local; writer and this graph's readers): 5 s at 20 Hz.
/// A reader subscribed before a backend restart matches the new process only when it discovers it, which
/// can take a participant announcement period (Fast DDS: 3 s) if the first announcements are missed on a
/// loaded host; the history must outlast that so such a reader still gets every flagged pose.
inline constexpr int kOdometryHistoryDepth = 100;

inline void markNewWorldFrame(OdometryEstimate& o) {
  for (int i : {0, 1, 2, 5}) o.pose_covariance(i, i) = kNewWorldFrameVariance;
}

inline bool isNewWorldFrame(const OdometryEstimate& o) {
  return o.pose_covariance(0, 0) >= kNewWorldFrameVariance && o.pose_covariance(5, 5) >= kNewWorldFrameVariance;
}

/// The backend's side: counts the world frames its estimator started and says
/// which poses to flag.
class WorldFrameAnnouncer {
 public:
  /// `restarted`: this process replaces one that published (lmsckf_launch restart).
  explicit WorldFrameAnnouncer(bool restarted) : restarted_(restarted) {}

  /// Call once per frame with the estimator's `initialized` after the frame:
  /// a false -> true transition starts a world frame.
  void update(bool initialized) {
    if (initialized && !initialized_) {
      ++frames_;
      if (restarted_ || frames_ > 1) flag_left_ = kNewWorldFramePoses;
    }
    initialized_ = initialized;
  }
  /// Marks `o` when it is one of the first poses of a new world frame.
  void apply(OdometryEstimate& o) {
    if (flag_left_ <= 0) return;
    markNewWorldFrame(o);
    --flag_left_;
    ++flagged_;
  }
  /// True while the poses of the current world frame are still being flagged (the IMU-rate odometry
  /// marks its poses over the same span without counting them).
  bool flagging() const { return flag_left_ > 0; }
  /// World frames started by this process (0 before the first initialization).
  int worldFrames() const { return frames_; }
  uint64_t flaggedPoses() const { return flagged_; }
  /// True while this process has published in no world frame yet although it, or
  /// its predecessor, had one: after a restart or a reset that lost the state.
  bool reinitializing() const { return !initialized_ && (restarted_ || frames_ > 0); }

 private:
  bool restarted_;
  bool initialized_ = false;
  int frames_ = 0;
  int flag_left_ = 0;
  uint64_t flagged_ = 0;
};

}  // namespace lmsckf::dds
