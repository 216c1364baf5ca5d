#include "track/two_point_ransac.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace lmsckf::track {

namespace {

/// Distance (normalized units) of x_cur to the epipolar line l = t x x1r, x1r
/// the rotation-compensated previous bearing: |x_cur . l| / |l_xy|, where
/// x_cur . (t x x1r) = t . (x1r x x_cur) = t . a.
double lineDistance(const Eigen::Vector3d& t, const Eigen::Vector3d& x1r, const Eigen::Vector3d& a) {
  const Eigen::Vector3d l = t.cross(x1r);
  const double n = std::hypot(l.x(), l.y());
  if (n < 1e-12) return 0.0;  // x1r at the epipole: no constraint
  return std::abs(t.dot(a)) / n;
}

int countInliers(const Eigen::Vector3d& t, const std::vector<Eigen::Vector3d>& x1r,
                 const std::vector<Eigen::Vector3d>& a, const std::vector<uint8_t>& valid, double thr,
                 std::vector<uint8_t>* mask) {
  int n = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const bool in = valid[i] && lineDistance(t, x1r[i], a[i]) <= thr;
    if (mask) (*mask)[i] = in;
    n += in;
  }
  return n;
}

}  // namespace

TwoPointRansacResult twoPointRansac(const std::vector<Eigen::Vector2d>& x_prev,
                                    const std::vector<Eigen::Vector2d>& x_cur, const Eigen::Matrix3d& R_cur_prev,
                                    const TwoPointRansacOptions& opt, std::mt19937& rng) {
  const size_t n = std::min(x_prev.size(), x_cur.size());
  TwoPointRansacResult res;
  res.inlier.assign(n, 0);
  std::vector<Eigen::Vector3d> x1r(n), a(n);
  std::vector<uint8_t> valid(n, 0);
  std::vector<double> disp;
  disp.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d b = R_cur_prev * x_prev[i].homogeneous();
    if (b.z() < 1e-3) continue;  // rotated behind the camera: cannot be the same point
    x1r[i] = b / b.z();
    const Eigen::Vector3d x2 = x_cur[i].homogeneous();
    a[i] = x1r[i].cross(x2);
    valid[i] = 1;
    disp.push_back((x2 - x1r[i]).head<2>().norm());
  }
  if (disp.empty()) return res;
  std::vector<double> sorted = disp;
  std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
  const double median_disp = sorted[sorted.size() / 2];

  // No translation to speak of (or too few points for a model): a point that
  // still moved after rotation compensation is inconsistent with a rigid scene.
  if (median_disp < opt.static_motion_norm || disp.size() < 3) {
    res.static_motion = true;
    for (size_t i = 0; i < n; ++i) {
      if (!valid[i]) continue;
      res.inlier[i] = (x_cur[i].homogeneous() - x1r[i]).head<2>().norm() <= opt.threshold_norm;
      res.inliers += res.inlier[i];
    }
    return res;
  }

  std::vector<size_t> idx;
  for (size_t i = 0; i < n; ++i)
    if (valid[i]) idx.push_back(i);
  std::uniform_int_distribution<size_t> pick(0, idx.size() - 1);
  int best = -1;
  Eigen::Vector3d best_t = Eigen::Vector3d::UnitZ();
  int needed = opt.max_iterations;
  for (int it = 0; it < needed && it < opt.max_iterations; ++it) {
    const size_t i = idx[pick(rng)], j = idx[pick(rng)];
    if (i == j) continue;
    Eigen::Vector3d t = a[i].cross(a[j]);
    const double tn = t.norm();
    if (tn < 1e-12) continue;
    t /= tn;
    const int k = countInliers(t, x1r, a, valid, opt.threshold_norm, nullptr);
    if (k > best) {
      best = k;
      best_t = t;
      // Standard adaptive stop: N = log(1-p) / log(1-w^2) for a 2-point model.
      const double w = double(k) / double(idx.size());
      const double denom = std::log(std::max(1e-12, 1.0 - w * w));
      if (denom < 0.0) needed = std::min(opt.max_iterations, int(std::ceil(std::log(1.0 - opt.confidence) / denom)));
    }
  }
  // Refine on the inliers: t = argmin |A t|, |t| = 1 (smallest eigenvector of A^T A).
  std::vector<uint8_t> mask(n, 0);
  countInliers(best_t, x1r, a, valid, opt.threshold_norm, &mask);
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  int m = 0;
  for (size_t i = 0; i < n; ++i)
    if (mask[i]) {
      // Weight by 1/|l_xy|^2 so the refinement minimizes line distances, not
      // algebraic residuals dominated by large-parallax points.
      const Eigen::Vector3d l = best_t.cross(x1r[i]);
      const double w = 1.0 / std::max(1e-12, l.head<2>().squaredNorm());
      AtA += w * a[i] * a[i].transpose();
      ++m;
    }
  if (m >= 3) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(AtA);
    const Eigen::Vector3d t = es.eigenvectors().col(0).normalized();
    if (countInliers(t, x1r, a, valid, opt.threshold_norm, nullptr) >= best) best_t = t;
  }
  res.inliers = countInliers(best_t, x1r, a, valid, opt.threshold_norm, &res.inlier);
  res.t_dir = best_t;
  return res;
}

}  // namespace lmsckf::track
