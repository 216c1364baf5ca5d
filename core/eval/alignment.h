#pragma once
// Aligning an estimated trajectory to ground truth before computing the
// absolute error: x_gt ≈ s * R * x_est + t.
//
//   se3     Umeyama (1991) without scale: the 6-DoF rigid transform minimizing
//           sum |p_gt - (R p_est + t)|^2 (evo `-a`, rpg "se3").
//   posyaw  4-DoF: translation + rotation about gravity (z) only, the gauge
//           freedom of VIO (position and yaw are unobservable, roll/pitch are
//           not): rpg_trajectory_evaluation "posyaw". A roll/pitch error of
//           the estimate stays in the error instead of being aligned away.
//   sim3    Umeyama with scale (evo `-as`, rpg "sim3"), for monocular VO.
//   none    identity.
// All modes use every associated pose (rpg's n_aligned = -1, evo's default);
// positions only (orientation does not enter the fit), as both tools do.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace lmsckf::eval {

/// The alignments of the file comment.
enum class AlignmentMode { kSe3, kPosYaw, kSim3, kNone };

/// "se3" | "posyaw" | "sim3" | "none"; throws InputError otherwise.
AlignmentMode parseAlignmentMode(const std::string& name);
/// The name parseAlignmentMode accepts.
std::string toString(AlignmentMode mode);

/// x_gt = scale * R_gt_est * x_est + t_gt_est.
struct Alignment {
  Eigen::Matrix3d R_gt_est = Eigen::Matrix3d::Identity();  ///< rotation estimate world -> ground-truth world
  Eigen::Vector3d t_gt_est = Eigen::Vector3d::Zero();      ///< m, in the ground-truth world
  double scale = 1.0;                                      ///< 1 except for kSim3

  /// A position of the estimate (m) in the ground-truth world.
  Eigen::Vector3d applyToPoint(const Eigen::Vector3d& p_est) const { return scale * R_gt_est * p_est + t_gt_est; }
  /// Orientation of the body in the ground-truth world after alignment.
  Eigen::Matrix3d applyToRotation(const Eigen::Matrix3d& R_est) const { return R_gt_est * R_est; }
};

/// Umeyama's closed form (IEEE PAMI 13(4), 1991, eqs. 40–42). Needs >= 3
/// points with a non-degenerate spread; throws InputError("alignment") else.
Alignment umeyama(const std::vector<Eigen::Vector3d>& p_est, const std::vector<Eigen::Vector3d>& p_gt, bool with_scale);

/// Translation + yaw: R = Rz(theta) with theta maximizing
/// sum (p_gt,c)^T Rz(theta) (p_est,c) over centred points, i.e.
/// theta = atan2(sum(y_g x_e - x_g y_e), sum(x_g x_e + y_g y_e)). Needs >= 1 point (InputError("alignment")
/// otherwise or when the two lists differ in length).
Alignment alignPositionYaw(const std::vector<Eigen::Vector3d>& p_est, const std::vector<Eigen::Vector3d>& p_gt);

/// The alignment of `mode` mapping p_est[k] onto p_gt[k] (same length, m); throws InputError("alignment") with
/// too few points for the mode (kNone: 1).
Alignment align(const std::vector<Eigen::Vector3d>& p_est, const std::vector<Eigen::Vector3d>& p_gt,
                AlignmentMode mode);

}  // namespace lmsckf::eval
