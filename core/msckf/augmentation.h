#pragma once
// State augmentation (Mourikis & Roumeliotis 2007, eq. 14-16): a clone of the
// cam0 pose at every stereo frame, P <- [I; J] P [I; J]^T. With a time offset
// block the clone is the pose at the true capture time stamp + t_d and J has a
// column for t_d (OpenVINS' StateHelper::augment_clone; Li & Mourikis 2014).
#include <Eigen/Core>
#include <optional>

#include "msckf/state.h"

namespace lmsckf::msckf {

/// The cam0 pose implied by the IMU state: R_C0_G = R_C0_I R_I_G,
/// p_G_C0 = p_G_I + R_I_G^T p_I_C0.
CamState cloneFromImu(const ImuState& imu, int64_t t_ns);

/// d(clone error) / d(IMU error), 6 x 21 (the clone depends on the IMU
/// state only; its Jacobian wrt older clones is zero).
Eigen::Matrix<double, kCloneDim, kImuDim> cloneJacobian(const ImuState& imu);

/// When a clone is taken relative to the IMU state, and whether t_d is estimated.
struct CloneTiming {
  Eigen::Vector3d w_I = Eigen::Vector3d::Zero();  ///< the IMU's bias-corrected angular rate at the state time, rad/s
  /// Capture time - state time, s: a capture time the IMU propagation could not reach (beyond the last IMU
  /// sample received) is bridged to first order with the camera's velocity and angular rate.
  double dt_s = 0.0;
  int time_offset_index = -1;  ///< covariance row of the 1-D t_d block; -1: t_d not estimated
};

/// d(clone error) / d(capture time), 6 x 1: how the cam0 pose moves with the
/// capture time (and so with the t_d error), [R_C0_I w_I; v_G_I + R_I_G^T (w_I x p_I_C0)]
/// (the camera's angular rate in C0 and its velocity in G). Times a clone's
/// measurement Jacobian it is the image-plane velocity of the feature.
Eigen::Matrix<double, kCloneDim, 1> cloneTimeOffsetJacobian(const ImuState& imu, const Eigen::Vector3d& w_I);

/// Appends the clone of the current IMU pose with stamp t_ns (must be newer
/// than every clone; the frame stamp: the capture time may differ by t_d) and
/// grows the covariance. With `timing`, the clone is the pose at the state time
/// + timing.dt_s and, when t_d is estimated, its error also depends on the t_d
/// error: the clone stands for the pose at the true capture time.
void augmentState(FilterState& x, int64_t t_ns, const std::optional<CloneTiming>& timing = std::nullopt);

/// Removes a clone and its covariance rows/columns.
void removeClone(FilterState& x, int64_t t_ns);

}  // namespace lmsckf::msckf
