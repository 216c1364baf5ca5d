#pragma once
// Error of a bias track against ground-truth biases (EuRoC ground truth has
// them): per axis RMSE, final and max error, and the time after which the
// error stays within a tolerance ("time to converge").
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "dataset/ground_truth.h"

namespace lmsckf::bias {

/// One estimate of a bias track (e.g. a row of lmsckf_gyro_bias's CSV): bias and per-axis sigma in the IMU frame.
struct BiasTrackPoint {
  int64_t t_ns = 0;                                       ///< ns
  Eigen::Vector3d bias_radps = Eigen::Vector3d::Zero();   ///< estimate, rad/s
  Eigen::Vector3d sigma_radps = Eigen::Vector3d::Zero();  ///< 1-sigma per axis, rad/s (not used by the evaluation)
};

/// Errors of a track against the ground truth, per IMU axis, rad/s (times in s).
struct BiasEvaluation {
  std::size_t compared = 0;  ///< track points inside the ground truth's time span
  double track_start_s = 0;  ///< stamp of the first track point, s; the times below are relative to it
  /// Per axis: first time from which |error| <= tol until the end (NaN if never).
  Eigen::Vector3d converge_time_s = Eigen::Vector3d::Constant(NAN);
  Eigen::Vector3d rmse_after_converge = Eigen::Vector3d::Constant(NAN);  ///< over t >= converge_time (axis' own)
  Eigen::Vector3d rmse_after_t = Eigen::Vector3d::Constant(NAN);         ///< over t >= after_s
  Eigen::Vector3d max_abs_after_t = Eigen::Vector3d::Constant(NAN);      ///< max |error| over t >= after_s
  Eigen::Vector3d final_error = Eigen::Vector3d::Constant(NAN);  ///< estimate - truth at the last compared point
};

/// Linear interpolation of the ground-truth gyro bias (rad/s) at t_ns into *bias_radps (not null); false, and
/// *bias_radps untouched, outside the ground truth's span.
bool groundTruthBiasAt(const GroundTruth& gt, int64_t t_ns, Eigen::Vector3d* bias_radps);

/// Compares a time-ordered track with the ground truth at the track's stamps (points outside its span are
/// skipped). `after_s` (s) and the convergence times are relative to the first track point; `tol_radps` is the
/// convergence tolerance. An empty track or no overlap gives compared = 0 and NaN errors.
BiasEvaluation evaluateBiasTrack(const std::vector<BiasTrackPoint>& track, const GroundTruth& gt, double after_s,
                                 double tol_radps);

}  // namespace lmsckf::bias
