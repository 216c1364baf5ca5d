#pragma once
// Continuous-time C2 trajectory of the body frame B in the world W (z up):
// uniform cubic B-spline on position and cumulative cubic B-spline on SO(3)
// (Lovegrove et al., "Spline Fusion", BMVC 2013; Sommer et al., CVPR 2020).
// Velocity, acceleration, body angular velocity and angular acceleration are
// analytic derivatives of the same representation, so an IMU synthesized
// from them integrates back onto the pose exactly (up to integration error).
//
// Time t_s is in seconds since the spline's origin (t0_ns).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "dataset/ground_truth.h"

namespace lmsckf::synth {

/// Pose and derivatives of B at one time.
struct TrajectoryState {
  double t_s = 0.0;                                       ///< s since t0_ns
  Eigen::Vector3d p_W_B = Eigen::Vector3d::Zero();        ///< m
  Eigen::Matrix3d R_W_B = Eigen::Matrix3d::Identity();    ///< maps B vectors into W
  Eigen::Vector3d v_W_B = Eigen::Vector3d::Zero();        ///< m/s, in W
  Eigen::Vector3d a_W_B = Eigen::Vector3d::Zero();        ///< m/s^2, in W (no gravity)
  Eigen::Vector3d w_B_radps = Eigen::Vector3d::Zero();    ///< angular velocity of B, in B
  Eigen::Vector3d dw_B_radps2 = Eigen::Vector3d::Zero();  ///< its time derivative, in B
  /// The pose as a transform (maps B coordinates to W).
  Eigen::Isometry3d T_W_B() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R_W_B;
    T.translation() = p_W_B;
    return T;
  }
};

/// A fitted spline; a plain value, const calls thread-safe.
class SplineTrajectory {
 public:
  /// Empty: evaluate() gives the identity at rest.
  SplineTrajectory() = default;
  /// Fits the spline to pose samples (strictly increasing stamps). Position
  /// control points are a least-squares fit to every sample; rotation control
  /// points are the tangent-space mean of the samples around each knot.
  /// `t0_ns` is the time origin of t_s. Throws InputError(source) when fewer
  /// than 4 knots fit into the samples.
  static SplineTrajectory fit(const std::vector<GroundTruthSample>& samples, double knot_dt_s, int64_t t0_ns,
                              const std::string& source);

  /// The state at t_s; outside [startTime, endTime] the spline is evaluated at the nearest end.
  TrajectoryState evaluate(double t_s) const;
  /// Valid time range [startTime, endTime] in t_s.
  double startTime() const { return start_s_; }
  double endTime() const { return start_s_ + knot_dt_s_ * static_cast<double>(numSegments()); }
  int64_t t0Ns() const { return t0_ns_; }       ///< stamp of t_s = 0, ns
  double knotDt() const { return knot_dt_s_; }  ///< knot spacing, s

 private:
  int numSegments() const { return static_cast<int>(pos_ctrl_.size()) - 3; }
  double start_s_ = 0.0;  // time of knot of control point 1 (first valid time)
  double knot_dt_s_ = 0.1;
  int64_t t0_ns_ = 0;
  std::vector<Eigen::Vector3d> pos_ctrl_;
  std::vector<Eigen::Matrix3d> rot_ctrl_;
  std::vector<Eigen::Vector3d> rot_delta_;  // Log(R_{k-1}^T R_k), k >= 1 (index 0 unused)
};

}  // namespace lmsckf::synth
