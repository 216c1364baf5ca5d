#pragma once
// Static initialization: a still window is detected by the one stillness
// detector (common/stillness.h; not "the first N samples"), then gravity gives roll and
// pitch (yaw = 0 defines the world frame), the mean gyro (or the bias
// corrector's estimate) the gyro bias, velocity = 0.
#include <optional>
#include <string>

#include "common/gyro_bias_estimate.h"
#include "common/stillness.h"
#include "common/types.h"
#include "msckf/msckf_config.h"
#include "msckf/state.h"

namespace lmsckf::msckf {

/// The yaw-free orientation whose gravity matches the mean specific force:
/// R_I_G e_z = a / |a| (the accelerometer measures -g, i.e. "up"), and the
/// IMU axis most orthogonal to gravity points along G's x axis (yaw = 0).
JplQuaternion gravityAlignedOrientation(const Eigen::Vector3d& mean_acc_I);

/// The initial state and its 21x21 covariance from a still window.
/// `bias` (if valid and wanted) replaces the mean-gyro bias.
void staticInitialState(const StillnessReport& still, int64_t t_ns, const MsckfConfig& config,
                        const ImuState& extrinsics, const std::optional<GyroBiasEstimate>& bias, ImuState& imu,
                        Eigen::MatrixXd& P);

/// The 21x21 initial covariance (orientation sigma in G rotated into the local error).
Eigen::MatrixXd initialCovariance(const ImuState& imu, const MsckfConfig& config,
                                  const std::optional<GyroBiasEstimate>& bias, double velocity_sigma_mps);

}  // namespace lmsckf::msckf
