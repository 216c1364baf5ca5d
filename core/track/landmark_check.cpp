#include "track/landmark_check.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "common/math.h"
#include "common/statistics.h"

namespace lmsckf::track {

namespace {

constexpr double kMinDepthM = 0.05;

double huberWeight(double r, double k) {
  return r <= k ? 1.0 : k / r;
}

bool finite(const LandmarkObservation& o) {
  return o.xy0.allFinite() && std::isfinite(o.depth_m) && (!o.has_cam1 || o.xy1.allFinite());
}

}  // namespace

LandmarkCheck::LandmarkCheck(const Eigen::Matrix3d& R_C1_C0, const Eigen::Vector3d& t_C1_C0, double f0_px, double f1_px,
                             const LandmarkCheckOptions& options)
    : R_C1_C0_(R_C1_C0), t_C1_C0_(t_C1_C0), f0_(f0_px), f1_(f1_px), options_(options) {}

void LandmarkCheck::reset() {
  has_pose_ = false;
  R_O_C_.setIdentity();
  p_O_C_.setZero();
  v_O_.setZero();
  landmarks_.clear();
}

void LandmarkCheck::fuse(Landmark& l, const LandmarkObservation& o, bool fresh) const {
  const double z = o.depth_m;
  // Stereo depth sigma: sigma_z = z^2 sigma_d / (f b).
  const double sigma_z = z * z * options_.disparity_sigma_px / (f1_ * t_C1_C0_.norm());
  const double w = 1.0 / (sigma_z * sigma_z);
  const Eigen::Vector3d p_O = R_O_C_ * (z * o.xy0.homogeneous()) + p_O_C_;
  if (fresh) {
    l.p_O = p_O;
    l.weight = w;
    return;
  }
  l.p_O = (l.weight * l.p_O + w * p_O) / (l.weight + w);
  l.weight += w;
}

int LandmarkCheck::estimatePose(const Eigen::Matrix3d& R_prior, double prior_sigma_rad,
                                const std::vector<LandmarkObservation>& observations) {
  const double w_prior = 1.0 / (prior_sigma_rad * prior_sigma_rad);
  int used = 0;
  for (int it = 0; it < options_.iterations; ++it) {
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    // Rotation prior, residual Log(R_prior^T R) with Jacobian ~I on dtheta.
    const Eigen::Vector3d r_rot = logSO3(R_prior.transpose() * R_O_C_);
    H.block<3, 3>(3, 3) += w_prior * Eigen::Matrix3d::Identity();
    g.segment<3>(3) += w_prior * r_rot;
    used = 0;
    for (const LandmarkObservation& o : observations) {
      if (!finite(o)) continue;
      const auto it_l = landmarks_.find(o.id);
      if (it_l == landmarks_.end()) continue;
      const Eigen::Vector3d p_C = R_O_C_.transpose() * (it_l->second.p_O - p_O_C_);
      if (p_C.z() < kMinDepthM) continue;
      ++used;
      // Perturbation R <- R Exp(dtheta), p <- p + R dp: d p_C = -dp + [p_C]x dtheta.
      Eigen::Matrix<double, 3, 6> dp_C;
      dp_C.leftCols<3>() = -Eigen::Matrix3d::Identity();
      dp_C.rightCols<3>() = skew(p_C);
      // Residual r = f (measured - predicted), Jacobian J = -f dpi dp_C.
      const Eigen::Vector2d r0 = f0_ * (o.xy0 - p_C.head<2>() / p_C.z());
      const Eigen::Matrix<double, 2, 6> J0 = -f0_ * projectionJacobian(p_C) * dp_C;
      const double w0 = huberWeight(r0.norm(), options_.huber_px);
      H += w0 * J0.transpose() * J0;
      g += w0 * J0.transpose() * r0;
      if (o.has_cam1) {
        const Eigen::Vector3d q = R_C1_C0_ * p_C + t_C1_C0_;
        if (q.z() < kMinDepthM) continue;
        const Eigen::Vector2d r1 = f1_ * (o.xy1 - q.head<2>() / q.z());
        const Eigen::Matrix<double, 2, 6> J1 = -f1_ * projectionJacobian(q) * R_C1_C0_ * dp_C;
        const double w1 = huberWeight(r1.norm(), options_.huber_px);
        H += w1 * J1.transpose() * J1;
        g += w1 * J1.transpose() * r1;
      }
    }
    if (used < options_.min_landmarks) return used;
    const Eigen::Matrix<double, 6, 1> delta = -H.ldlt().solve(g);
    if (!delta.allFinite()) return 0;
    p_O_C_ += R_O_C_ * delta.head<3>();
    R_O_C_ = R_O_C_ * expSO3(delta.tail<3>());
    if (delta.norm() < 1e-7) break;
  }
  return used;
}

LandmarkCheckResult LandmarkCheck::process(const Eigen::Matrix3d& R_Ccur_Cprev, bool has_rotation_prior,
                                           const std::vector<LandmarkObservation>& observations) {
  LandmarkCheckResult result;
  result.verdicts.resize(observations.size());

  // Start from the gyro rotation and a constant velocity.
  const Eigen::Matrix3d R_prev = R_O_C_;
  const Eigen::Vector3d p_prev = p_O_C_;
  const Eigen::Matrix3d R_pred = R_prev * R_Ccur_Cprev.transpose();
  R_O_C_ = R_pred;
  p_O_C_ = p_prev + v_O_;
  const double sigma = has_rotation_prior ? options_.rotation_prior_sigma_rad : options_.rotation_no_prior_sigma_rad;
  if (has_pose_) result.landmarks_used = estimatePose(R_pred, sigma, observations);
  if (!R_O_C_.allFinite() || !p_O_C_.allFinite()) {  // never keep a poisoned pose: no test, fresh map
    R_O_C_ = R_pred.allFinite() ? R_pred : Eigen::Matrix3d::Identity();
    p_O_C_ = p_prev.allFinite() ? p_prev : Eigen::Vector3d::Zero();
    result.landmarks_used = 0;
  }

  // Residuals against the landmarks at the estimated pose.
  std::vector<double> r0_all;
  for (size_t i = 0; i < observations.size(); ++i) {
    const LandmarkObservation& o = observations[i];
    const auto it = landmarks_.find(o.id);
    if (it == landmarks_.end() || !finite(o)) continue;
    LandmarkVerdict& v = result.verdicts[i];
    const Eigen::Vector3d p_C = R_O_C_.transpose() * (it->second.p_O - p_O_C_);
    if (p_C.z() < kMinDepthM) {
      v.residual_cam0_px = 1e9;  // behind the camera: inconsistent whatever the pose
      continue;
    }
    v.predicted_depth_m = p_C.z();
    v.residual_cam0_px = f0_ * (o.xy0 - p_C.head<2>() / p_C.z()).norm();
    r0_all.push_back(v.residual_cam0_px);
    if (o.has_cam1) {
      const Eigen::Vector3d q = R_C1_C0_ * p_C + t_C1_C0_;
      if (q.z() < kMinDepthM) {
        v.residual_cam1_px = v.residual_cam1_along_px = 1e9;
      } else {
        const Eigen::Vector2d r1 = f1_ * (o.xy1 - q.head<2>() / q.z());
        v.residual_cam1_px = r1.norm();
        // Along the epipolar line (the image of cam0's ray through xy0): the
        // disparity, i.e. depth, error. Across it is the epipolar test's job.
        const Eigen::Vector2d dir = projectionJacobian(q) * (R_C1_C0_ * o.xy0.homogeneous());
        v.residual_cam1_along_px = dir.norm() > 0.0 ? std::abs(r1.dot(dir.normalized())) : v.residual_cam1_px;
      }
    }
  }
  result.median_residual_px = upperMedian(r0_all).value_or(-1.0);
  result.pose_trusted = has_pose_ && result.landmarks_used >= options_.min_landmarks &&
                        result.median_residual_px <= options_.max_median_residual_px;

  if (!result.pose_trusted) {
    // No test this frame; a fresh map at the predicted pose (the old one is
    // either too small or disagrees with the images).
    if (has_pose_) {
      R_O_C_ = R_pred;
      p_O_C_ = p_prev;
    }
    for (LandmarkVerdict& v : result.verdicts) v = LandmarkVerdict{};
    landmarks_.clear();
    v_O_.setZero();
  } else {
    v_O_ = p_O_C_ - p_prev;
    for (size_t i = 0; i < observations.size(); ++i) {
      LandmarkVerdict& v = result.verdicts[i];
      if (v.residual_cam0_px < 0.0) continue;  // no landmark
      v.checked = true;
      v.cam0_consistent = v.residual_cam0_px <= options_.gate_cam0_px;
      v.cam1_consistent = !observations[i].has_cam1 || v.residual_cam1_along_px <= options_.gate_cam1_px;
    }
  }
  has_pose_ = true;

  // Landmark upkeep: only tracks seen this frame survive; a track that broke
  // with its landmark in cam0 loses it (the caller ends it).
  std::unordered_map<uint64_t, Landmark> next;
  next.reserve(observations.size());
  for (size_t i = 0; i < observations.size(); ++i) {
    const LandmarkObservation& o = observations[i];
    const LandmarkVerdict& v = result.verdicts[i];
    const auto it = landmarks_.find(o.id);
    const bool has = it != landmarks_.end();
    if (has && !v.cam0_consistent) continue;
    const bool stereo_ok = finite(o) && o.has_cam1 && v.cam1_consistent && o.depth_m > kMinDepthM;
    if (has) {
      Landmark l = it->second;
      if (stereo_ok) fuse(l, o, false);
      next.emplace(o.id, l);
    } else if (stereo_ok) {
      Landmark l;
      fuse(l, o, true);
      next.emplace(o.id, l);
    }
  }
  landmarks_.swap(next);
  return result;
}

}  // namespace lmsckf::track
