#pragma once
// The MSCKF state (Mourikis & Roumeliotis 2007; stereo as in Sun et al. 2018).
//
// Nominal IMU state (JPL quaternions, see common/jpl_quaternion.h):
//   q_I_G   JplQuaternion, C(q_I_G) = R_I_G maps world (G) vectors into the IMU frame I
//   b_g     gyro bias (rad/s, in I)
//   v_G_I   IMU velocity in G (m/s)
//   b_a     accelerometer bias (m/s^2, in I)
//   p_G_I   IMU position in G (m)
//   q_C0_I  JplQuaternion, C(q_C0_I) = R_C0_I maps IMU vectors into cam0
//   p_I_C0  cam0 origin in the IMU frame (m)   [S-MSCKF's t_cam0_imu]
//
// Error state, in blocks, in this order (the IMU block in S-MSCKF's order):
//   IMU block, 21 rows at 0 (offsets within it: kTheta ... kPosExt):
//     [0,3) dtheta_I  q_I_G = dq(dtheta_I) ⊗ q_hat,  R_I_G ≈ (I - [dtheta_I]x) R_hat  (local, IMU frame)
//     [3,6) db_g  [6,9) dv_G_I  [9,12) db_a  [12,15) dp_G_I
//     [15,18) dtheta_E  q_C0_I = dq(dtheta_E) ⊗ q_hat
//     [18,21) dp_I_C0
//   parameter blocks (FilterState::params, in insertion order; none by default): additive vector parameters
//     without dynamics, e.g. a camera-IMU time offset;
//   then per clone k (time order), 6 rows: [+0, +3) dtheta_C  q_C0_G = dq ⊗ q_hat,  [+3, +6) dp_G_C0.
// Each block knows its size and how a correction dx of its rows changes its nominal value (update(dx));
// FilterState gives each block's first row (its id in P). Adding a block = adding a ParamBlock
// (FilterState::addParam): propagation, augmentation, the updates and clone removal work on ids.
// Clones are cam0 poses (q_C0_G, p_G_C0), S-MSCKF's choice: the measurement
// model then depends on the clones only, and the extrinsics are estimated
// through the cross-covariance that the augmentation Jacobian creates.
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/jpl_quaternion.h"

namespace lmsckf::msckf {

inline constexpr int kImuDim = 21;
inline constexpr int kCloneDim = 6;
inline constexpr int kTheta = 0, kBg = 3, kVel = 6, kBa = 9, kPos = 12, kThetaExt = 15, kPosExt = 18;
/// Name of the parameter block of the camera-IMU time offset t_d (1-D, s; camera stamp + t_d = IMU time).
inline constexpr char kTimeOffsetBlock[] = "t_d_s";

/// The IMU part of the filter state at t_ns (G = world, gravity along -z; I = IMU; C0 = cam0), with the
/// cam0-IMU extrinsics it estimates; error-state order given by the k* offsets above.
struct ImuState {
  int64_t t_ns = 0;
  JplQuaternion q_I_G;  ///< JPL: C(q_I_G) = R_I_G
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_G_I = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_G_I = Eigen::Vector3d::Zero();
  JplQuaternion q_C0_I;  ///< JPL: C(q_C0_I) = R_C0_I
  Eigen::Vector3d p_I_C0 = Eigen::Vector3d::Zero();

  // First estimates used by the observability constraint (S-MSCKF's *_null):
  // the propagated values, never overwritten by an update.
  JplQuaternion q_I_G_null;
  Eigen::Vector3d v_G_I_null = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_G_I_null = Eigen::Vector3d::Zero();

  Eigen::Matrix3d R_I_G() const { return q_I_G.toRotationMatrix(); }
  Eigen::Matrix3d R_C0_I() const { return q_C0_I.toRotationMatrix(); }
  /// Applies the block's error-state correction (kImuDim rows): q <- dq(dtheta) ⊗ q for the JPL
  /// quaternions, additive for the rest. The first estimates (*_null) are not touched.
  void update(const Eigen::Ref<const Eigen::VectorXd>& dx);
};

/// A clone of the cam0 pose at one stereo frame, keyed by the frame stamp.
struct CamState {
  int64_t t_ns = 0;
  JplQuaternion q_C0_G;  ///< JPL: C(q_C0_G) = R_C0_G
  Eigen::Vector3d p_G_C0 = Eigen::Vector3d::Zero();
  JplQuaternion q_C0_G_null;  ///< value at cloning (first estimate), for the OC
  Eigen::Vector3d p_G_C0_null = Eigen::Vector3d::Zero();

  Eigen::Matrix3d R_C0_G() const { return q_C0_G.toRotationMatrix(); }
  /// Applies the clone's correction (kCloneDim rows): q_C0_G <- dq(dtheta) ⊗ q_C0_G, p_G_C0 += dp.
  void update(const Eigen::Ref<const Eigen::VectorXd>& dx);
};

/// A calibration parameter estimated alongside the IMU (e.g. a time offset): additive error, no dynamics
/// (propagation leaves its covariance and correlations as the IMU transition makes them), no process noise.
struct ParamBlock {
  std::string name;
  Eigen::VectorXd value;  ///< nominal value, in the units the block's name says
  int size() const { return static_cast<int>(value.size()); }
  void update(const Eigen::Ref<const Eigen::VectorXd>& dx) { value += dx; }
};

/// Nominal state + error-state covariance P over the blocks IMU, params, clones (in this order; clone k of
/// `clones`, map order = time order, owns rows cloneBegin() + 6k .. +5).
struct FilterState {
  ImuState imu;
  std::vector<ParamBlock> params;
  std::map<int64_t, CamState> clones;
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(kImuDim, kImuDim);

  static constexpr int imuId() { return 0; }
  /// First covariance row of the parameter blocks (= kImuDim).
  static constexpr int paramBegin() { return kImuDim; }
  /// Total size of the parameter blocks.
  int paramDim() const;
  /// First covariance row of the clones.
  int cloneBegin() const { return paramBegin() + paramDim(); }
  int dim() const { return cloneBegin() + kCloneDim * static_cast<int>(clones.size()); }
  /// Covariance index of the clone with stamp t_ns; -1 if absent.
  int cloneIndex(int64_t t_ns) const;
  /// Covariance index of the parameter block `name`; -1 if absent.
  int paramIndex(const std::string& name) const;
  const ParamBlock* param(const std::string& name) const;

  /// Appends a parameter block after the existing ones (before the clones) with covariance P0 (size x size),
  /// uncorrelated with the rest. The clones' rows move down by its size. The name must be new.
  void addParam(const std::string& name, const Eigen::VectorXd& value, const Eigen::MatrixXd& P0);
  /// Applies an error-state correction dx (size dim()) to every block (their update(dx)).
  void applyCorrection(const Eigen::VectorXd& dx);
};

/// Gravity in G (z up): g_G = [0, 0, -g].
inline Eigen::Vector3d gravityVector(double g_mps2) {
  return Eigen::Vector3d(0.0, 0.0, -g_mps2);
}

}  // namespace lmsckf::msckf
