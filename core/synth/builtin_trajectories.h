#pragma once
// Parametric trajectories so that the demo and tests need no file. They use
// EuRoC's body-frame convention (the IMU/body x axis points up, the cameras
// look along body z), so the default calibration gives level, forward-looking
// cameras. Poses are sampled at 200 Hz and fitted by SplineTrajectory like a
// real ground-truth file.
#include <string>
#include <vector>

#include "dataset/ground_truth.h"

namespace lmsckf::synth {

/// Names accepted by builtinTrajectory().
std::vector<std::string> builtinTrajectoryNames();

/// Poses of `name` from t = 0 to `duration_s` at 200 Hz, stamps from `t0_ns`:
///  - "demo":    still for 2 s (IMU initialization), then a gentle take-off and a slow wander;
///  - "circle":  1.5 m radius circle at 1.2 m height, 12 s period, with head motion;
///  - "figure8": a 4 m x 2 m figure eight with yaw sweeps, 14 s period;
///  - "stopgo":  still for 2 s, then hops between four waypoints (2.5 s moving, 1.5 s still) so that
///               a backend can initialize statically again after a restart (tests/faults).
/// Throws InputError for an unknown name.
std::vector<GroundTruthSample> builtinTrajectory(const std::string& name, double duration_s, int64_t t0_ns);

}  // namespace lmsckf::synth
