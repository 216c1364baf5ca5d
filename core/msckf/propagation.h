#pragma once
// IMU propagation of the nominal state (RK4) and of the error-state
// covariance (S-MSCKF's processModel: F, G of Sun et al. 2018, Appendix;
// Phi by the 3rd-order series of exp(F dt)), with the observability-constrained
// modification of Phi (Hesch et al. 2014 / S-MSCKF).
#include <Eigen/Core>

#include "common/imu_buffer.h"  // interpolateImu
#include "common/types.h"
#include "dataset/calibration.h"
#include "msckf/msckf_config.h"
#include "msckf/state.h"

namespace lmsckf::msckf {

using Matrix21d = Eigen::Matrix<double, kImuDim, kImuDim>;
using Matrix21x12d = Eigen::Matrix<double, kImuDim, 12>;

/// Continuous-time noise densities (sigma^2 per Hz) of [n_g, n_wg, n_a, n_wa].
struct ImuNoise {
  double gyro_var = 0.0;       ///< (rad/s)^2 / Hz
  double gyro_bias_var = 0.0;  ///< (rad/s^2)^2 / Hz
  double acc_var = 0.0;        ///< (m/s^2)^2 / Hz
  double acc_bias_var = 0.0;   ///< (m/s^3)^2 / Hz
};
/// Continuous-time densities squared from the calibration, each multiplied by its MsckfConfig noise scale squared.
ImuNoise imuNoiseFrom(const ImuCalibration& calib, const MsckfConfig& config);

/// RK4 of q_I_G, v_G_I, p_G_I from a.t_ns to b.t_ns; the bias-corrected
/// measurements vary linearly between a and b. Sets s.t_ns = b.t_ns.
void integrateNominal(ImuState& s, const ImuSample& a, const ImuSample& b, const Eigen::Vector3d& g_G);

/// Continuous error-state dynamics d(dx)/dt = F dx + G n at state s with the
/// bias-corrected rate w_I and specific force a_I (S-MSCKF eq. in Appendix A).
void errorStateDynamics(const ImuState& s, const Eigen::Vector3d& w_I, const Eigen::Vector3d& a_I, Matrix21d& F,
                        Matrix21x12d& G);

/// Phi = exp(F dt) by its 3rd-order series (F is nilpotent enough for IMU steps).
Matrix21d transitionMatrix(const Matrix21d& F, double dt_s);

/// S-MSCKF's OC-EKF modification of Phi (Hesch et al. 2014, eq. 39-42): makes
/// Phi map the unobservable directions at the previous first estimates onto
/// those at the new ones (global position; yaw about g).
/// `before` holds the previous first estimates (the *_null fields), `after`
/// the propagated nominal state.
void constrainTransition(Matrix21d& Phi, const ImuState& before, const ImuState& after, double dt_s,
                         const Eigen::Vector3d& g_G);

/// One propagation step of the whole filter from a.t_ns to b.t_ns: nominal
/// RK4, covariance P <- Phi P Phi^T + Q (IMU block) and Phi P (IMU-clone
/// blocks), first estimates updated. Returns the Phi that was used.
Matrix21d propagate(FilterState& x, const ImuSample& a, const ImuSample& b, const ImuNoise& noise,
                    const Eigen::Vector3d& g_G, bool observability_constraint);

/// As propagate(), but leaves the IMU-clone blocks alone: the caller
/// accumulates the returned Phi over a frame and applies the product once
/// (applyToCrossCovariance), which is cheaper than per IMU sample.
Matrix21d propagateImuBlock(FilterState& x, const ImuSample& a, const ImuSample& b, const ImuNoise& noise,
                            const Eigen::Vector3d& g_G, bool observability_constraint);
/// P_IC <- Phi P_IC (and its transpose).
void applyToCrossCovariance(FilterState& x, const Matrix21d& Phi);

}  // namespace lmsckf::msckf
