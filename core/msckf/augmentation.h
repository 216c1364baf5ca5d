#pragma once
// State augmentation (Mourikis & Roumeliotis 2007, eq. 14-16): a clone of the
// cam0 pose at every stereo frame, P <- [I; J] P [I; J]^T.
#include <Eigen/Core>

#include "msckf/state.h"

namespace lmsckf::msckf {

/// The cam0 pose implied by the IMU state: R_C0_G = R_C0_I R_I_G,
/// p_G_C0 = p_G_I + R_I_G^T p_I_C0.
CamState cloneFromImu(const ImuState& imu, int64_t t_ns);

/// d(clone error) / d(IMU error), 6 x 21 (the clone depends on the IMU
/// state only; its Jacobian wrt older clones is zero).
Eigen::Matrix<double, kCloneDim, kImuDim> cloneJacobian(const ImuState& imu);

/// Appends the clone of the current IMU pose with stamp t_ns (must be newer
/// than every clone) and grows the covariance.
void augmentState(FilterState& x, int64_t t_ns);

/// Removes a clone and its covariance rows/columns.
void removeClone(FilterState& x, int64_t t_ns);

}  // namespace lmsckf::msckf
