#pragma once
// JPL quaternion (Trawny & Roumeliotis, "Indirect Kalman Filter for 3D
// Attitude Estimation", 2005), the convention of MSCKF/S-MSCKF and of the
// paper's gyro-bias filter.
//
//   storage  q = [x, y, z, w] = [k*sin(theta/2); cos(theta/2)]   (vector first)
//   meaning  q_A_B rotates vectors from frame B into frame A:
//            C(q_A_B) = R_A_B,  v_A = C(q_A_B) * v_B
//   product  C(q ⊗ p) = C(q) * C(p)          (JPL ⊗, not Hamilton's)
//   error    q = dq ⊗ q_hat,  dq ≈ [dtheta/2; 1],  C(q) ≈ (I - [dtheta]x) C(q_hat)
//   motion   d/dt q_I_G = 1/2 * Omega(omega_I) * q_I_G        (Trawny eq. 108)
//
// Eigen::Quaterniond is Hamilton; convert only through toHamilton/fromHamilton.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "common/math.h"

namespace lmsckf {

/// A unit JPL quaternion q_A_B (see the file comment), kept normalized with w >= 0. A plain value type.
class JplQuaternion {
 public:
  /// Identity rotation.
  JplQuaternion() : q_(0.0, 0.0, 0.0, 1.0) {}
  /// From [x, y, z, w]; normalized and sign-fixed (w >= 0).
  explicit JplQuaternion(const Eigen::Vector4d& xyzw) : q_(xyzw) { normalize(); }

  static JplQuaternion identity() { return JplQuaternion(); }

  /// The JPL quaternion whose C(q) equals R (R maps B-vectors into A: R = R_A_B).
  static JplQuaternion fromRotationMatrix(const Eigen::Matrix3d& R_A_B) {
    // Hamilton q_h with q_h.toRotationMatrix() == R^T has the same numbers as
    // JPL q with C(q) == R (JPL C(q) is the transpose of Hamilton's R(q)).
    const Eigen::Quaterniond qh(R_A_B.transpose());
    return JplQuaternion(Eigen::Vector4d(qh.x(), qh.y(), qh.z(), qh.w()));
  }

  /// From a rotation vector (axis * angle): C = exp(-[theta]x) in JPL terms,
  /// i.e. dq = [sin(|theta|/2) * theta/|theta|; cos(|theta|/2)].
  static JplQuaternion fromRotationVector(const Eigen::Vector3d& theta) {
    const double angle = theta.norm();
    if (angle < 1e-12) return JplQuaternion(Eigen::Vector4d(0.5 * theta.x(), 0.5 * theta.y(), 0.5 * theta.z(), 1.0));
    const Eigen::Vector3d axis = theta / angle;
    const double s = std::sin(0.5 * angle);
    return JplQuaternion(Eigen::Vector4d(s * axis.x(), s * axis.y(), s * axis.z(), std::cos(0.5 * angle)));
  }

  /// Small-angle error quaternion [dtheta/2; 1], normalized (MSCKF state update).
  static JplQuaternion fromSmallAngle(const Eigen::Vector3d& dtheta) {
    Eigen::Vector4d dq;
    dq << 0.5 * dtheta, 1.0;
    const double n2 = dq.head<3>().squaredNorm();
    if (n2 < 1.0) {
      dq(3) = std::sqrt(1.0 - n2);
      return JplQuaternion(dq);
    }
    return JplQuaternion(dq);  // normalized in the constructor
  }

  /// C(q) = (2w^2 - 1) I - 2w[v]x + 2 v v^T   (Trawny eq. 78): maps B into A.
  Eigen::Matrix3d toRotationMatrix() const {
    const Eigen::Vector3d v = q_.head<3>();
    const double w = q_(3);
    return (2.0 * w * w - 1.0) * Eigen::Matrix3d::Identity() - 2.0 * w * skew(v) + 2.0 * v * v.transpose();
  }

  /// JPL product: C(this ⊗ p) = C(this) C(p)   (Trawny eq. 10).
  JplQuaternion operator*(const JplQuaternion& p) const { return JplQuaternion(leftMatrix() * p.q_); }

  /// L(q) with q ⊗ p = L(q) p.
  Eigen::Matrix4d leftMatrix() const {
    Eigen::Matrix4d L;
    const Eigen::Vector3d v = q_.head<3>();
    const double w = q_(3);
    L.topLeftCorner<3, 3>() = w * Eigen::Matrix3d::Identity() - skew(v);
    L.topRightCorner<3, 1>() = v;
    L.bottomLeftCorner<1, 3>() = -v.transpose();
    L(3, 3) = w;
    return L;
  }

  /// q_B_A: the conjugate, C(q^-1) = C(q)^T.
  JplQuaternion inverse() const { return JplQuaternion(Eigen::Vector4d(-q_(0), -q_(1), -q_(2), q_(3))); }

  /// Hamilton quaternion of the same rotation R_A_B (q_h * v_B = v_A).
  Eigen::Quaterniond toHamilton() const {
    // JPL numbers are those of the Hamilton quaternion of R^T; conjugate it.
    return Eigen::Quaterniond(q_(3), -q_(0), -q_(1), -q_(2));
  }
  /// From the Hamilton quaternion of R_A_B (normalized first); inverse of toHamilton().
  static JplQuaternion fromHamilton(const Eigen::Quaterniond& q_A_B) {
    return fromRotationMatrix(q_A_B.normalized().toRotationMatrix());
  }

  const Eigen::Vector4d& coeffs() const { return q_; }  ///< [x, y, z, w]
  double x() const { return q_(0); }
  double y() const { return q_(1); }
  double z() const { return q_(2); }
  double w() const { return q_(3); }

  /// Unit norm and w >= 0; a zero vector becomes the identity.
  void normalize() {
    const double n = q_.norm();
    q_ = (n > 0.0) ? Eigen::Vector4d(q_ / n) : Eigen::Vector4d(0.0, 0.0, 0.0, 1.0);
    if (q_(3) < 0.0) q_ = -q_;
  }

 private:
  Eigen::Vector4d q_;  // [x, y, z, w]
};

/// Omega(w) = [-[w]x  w; -w^T  0], so that d/dt q = 1/2 Omega(w) q (JPL).
inline Eigen::Matrix4d omegaMatrix(const Eigen::Vector3d& w) {
  Eigen::Matrix4d O;
  O.topLeftCorner<3, 3>() = -skew(w);
  O.topRightCorner<3, 1>() = w;
  O.bottomLeftCorner<1, 3>() = -w.transpose();
  O(3, 3) = 0.0;
  return O;
}

}  // namespace lmsckf
