#pragma once
// Static initialization: a still window is detected from the accelerometer
// and gyro spread (not "the first N samples"), then gravity gives roll and
// pitch (yaw = 0 defines the world frame), the mean gyro (or the bias
// corrector's estimate) the gyro bias, velocity = 0.
#include <optional>
#include <string>

#include "common/gyro_bias_estimate.h"
#include "common/imu_buffer.h"
#include "common/types.h"
#include "msckf/msckf_config.h"
#include "msckf/state.h"

namespace lmsckf::msckf {

/// The still detector's verdict on a window of IMU samples (means and spreads of its block means).
struct StillnessReport {
  bool enough_data = false;  ///< the buffer spans the whole window
  bool still = false;
  int samples = 0;
  Eigen::Vector3d mean_acc_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_gyro_radps = Eigen::Vector3d::Zero();
  double acc_std_mps2 = 0.0;  ///< sqrt(trace of the sample covariance)
  double gyro_std_radps = 0.0;
  std::string reason;  ///< why not still (for the status)
};

/// Looks at the samples in (t_end - still_window_s, t_end].
StillnessReport detectStill(const ImuBuffer& imu, int64_t t_end_ns, const MsckfConfig& config);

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
