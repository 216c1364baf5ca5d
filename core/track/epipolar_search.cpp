#include "track/epipolar_search.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "track/patch_ncc.h"
#include "track/track.h"

namespace lmsckf::track {

EpipolarSearch::EpipolarSearch(const CameraModel& cam1, const Eigen::Matrix3d& R_C1_C0, const Eigen::Vector3d& t_C1_C0,
                               const StereoSearchConfig& config)
    : cam1_(cam1), R_C1_C0_(R_C1_C0), t_C1_C0_(t_C1_C0), config_(config) {
  const size_t side = 2 * size_t(config_.patch_radius_px) + 1;
  patch_a_.resize(side * side);
}

EpipolarMatch EpipolarSearch::search(const cv::Mat& img0_level, const cv::Mat& img1_level, const cv::Point2f& uv0,
                                     const Eigen::Vector2d& xy0) {
  EpipolarMatch m;
  const int r = config_.patch_radius_px, n_px = (2 * r + 1) * (2 * r + 1);
  const float scale = 1.0f / float(1 << config_.level);
  if (!samplePatch(img0_level, uv0 * scale, r, patch_a_.data())) return m;
  // Points on the ray: R x0 + rho t with rho = 1 / depth (rho = 0: infinity).
  const Eigen::Vector3d ray = R_C1_C0_ * xy0.homogeneous();
  const double rho_max = 1.0 / config_.min_depth_m;
  const auto at = [&](double rho) { return cam1_.project(ray + rho * t_C1_C0_); };
  const std::optional<Eigen::Vector2d> far = at(0.0), near = at(rho_max);
  if (!far || !near) return m;
  // One sample per level pixel (the curve is nearly straight over this range).
  const int n = std::clamp(int(std::ceil((*near - *far).norm() * double(scale))) + 1, 2, 4096);
  zncc_.assign(size_t(n), -2.0);
  var_b_.assign(size_t(n), 0.0);
  uv_.assign(size_t(n), cv::Point2f());
  // Every patch first, then the correlations two at a time.
  patches_.resize(size_t(n) * size_t(n_px));
  valid_.clear();
  for (int k = 0; k < n; ++k) {
    const std::optional<Eigen::Vector2d> uv = at(rho_max * k / (n - 1));
    if (!uv || !uv->allFinite()) continue;
    uv_[size_t(k)] = toCv(*uv);
    if (samplePatch(img1_level, uv_[size_t(k)] * scale, r, patches_.data() + size_t(k) * size_t(n_px)))
      valid_.push_back(k);
  }
  template_.set(patch_a_.data(), n_px);
  for (size_t j = 0; j < valid_.size(); j += 2) {
    const size_t k0 = size_t(valid_[j]), k1 = size_t(valid_[std::min(j + 1, valid_.size() - 1)]);
    ZnccResult z0, z1;
    template_.match2(patches_.data() + k0 * size_t(n_px), patches_.data() + k1 * size_t(n_px), z0, z1);
    zncc_[k0] = z0.zncc;
    var_b_[k0] = z0.var_b;
    zncc_[k1] = z1.zncc;
    var_b_[k1] = z1.var_b;
    m.var_a = z0.var_a;
  }
  int best = -1;
  for (const int k : valid_)
    if (best < 0 || zncc_[size_t(k)] > zncc_[size_t(best)]) best = k;
  if (best < 0) return m;
  m.found = true;
  m.zncc = zncc_[size_t(best)];
  m.var_b = var_b_[size_t(best)];
  m.uv1 = uv_[size_t(best)];
  // Sub-sample: the parabola through the best sample and its neighbours.
  if (best > 0 && best + 1 < n && zncc_[size_t(best) - 1] > -2.0 && zncc_[size_t(best) + 1] > -2.0) {
    const double zl = zncc_[size_t(best) - 1], zc = m.zncc, zr = zncc_[size_t(best) + 1];
    const double den = zl - 2.0 * zc + zr;
    if (den < 0.0) {
      const double d = std::clamp(0.5 * (zl - zr) / den, -0.5, 0.5);
      const cv::Point2f& o = uv_[d < 0.0 ? size_t(best) - 1 : size_t(best) + 1];
      m.uv1 += (o - m.uv1) * float(std::abs(d));
    }
  }
  return m;
}

}  // namespace lmsckf::track
