#include "msckf/triangulation.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "common/math.h"

namespace lmsckf::msckf {

const char* toString(TriangulationResult r) {
  switch (r) {
    case TriangulationResult::kOk:
      return "ok";
    case TriangulationResult::kTooFewViews:
      return "too few views";
    case TriangulationResult::kLowParallax:
      return "low parallax";
    case TriangulationResult::kBadDepth:
      return "bad depth";
    case TriangulationResult::kLargeResidual:
      return "large residual";
  }
  return "?";
}

std::vector<View> collectViews(const Feature& f, const std::map<int64_t, CamState>& clones,
                               const Eigen::Isometry3d& T_C1_C0) {
  std::vector<View> views;
  views.reserve(2 * f.observations.size());
  const Eigen::Matrix3d R_C1_C0 = T_C1_C0.linear();
  const Eigen::Vector3d p_C0_C1 = -R_C1_C0.transpose() * T_C1_C0.translation();  // cam1 origin in cam0
  for (const auto& [t_ns, obs] : f.observations) {
    const auto it = clones.find(t_ns);
    if (it == clones.end()) continue;
    const Eigen::Matrix3d R_C0_G = it->second.R_C0_G();
    views.push_back({R_C0_G, it->second.p_G_C0, obs.xy0});
    if (obs.has_cam1) views.push_back({R_C1_C0 * R_C0_G, it->second.p_G_C0 + R_C0_G.transpose() * p_C0_C1, obs.xy1});
  }
  return views;
}

TriangulationResult triangulate(const std::vector<View>& views, const TriangulationParams& params,
                                Eigen::Vector3d& p_G) {
  if (views.size() < 2) return TriangulationResult::kTooFewViews;
  // Relative poses to the anchor (first cam0 view): p_Cj = R_j p_A + t_j.
  const View& anchor = views.front();
  const size_t n = views.size();
  std::vector<Eigen::Matrix3d> R(n);
  std::vector<Eigen::Vector3d> t(n);
  for (size_t j = 0; j < n; ++j) {
    R[j] = views[j].R_C_G * anchor.R_C_G.transpose();
    t[j] = views[j].R_C_G * (anchor.p_G_C - views[j].p_G_C);
  }

  // Linear start: [b_j]x (R_j p + t_j) = 0 in least squares.
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  for (size_t j = 0; j < n; ++j) {
    const Eigen::Matrix3d B = skew(Eigen::Vector3d(views[j].xy.x(), views[j].xy.y(), 1.0));
    const Eigen::Matrix3d A = B * R[j];
    AtA += A.transpose() * A;
    Atb -= A.transpose() * (B * t[j]);
  }
  Eigen::Vector3d p_A = AtA.ldlt().solve(Atb);
  if (!p_A.allFinite() || p_A.z() < params.min_depth_m) {
    // Parallel rays: start far along the anchor ray, LM decides.
    p_A = Eigen::Vector3d(anchor.xy.x(), anchor.xy.y(), 1.0) * std::min(10.0, params.max_depth_m);
  }

  Eigen::Vector3d x(p_A.x() / p_A.z(), p_A.y() / p_A.z(), 1.0 / p_A.z());  // (alpha, beta, rho)
  auto cost = [&](const Eigen::Vector3d& s, Eigen::Matrix3d* JtJ, Eigen::Vector3d* Jtr) {
    double c = 0.0;
    if (JtJ) JtJ->setZero();
    if (Jtr) Jtr->setZero();
    for (size_t j = 0; j < n; ++j) {
      const Eigen::Vector3d h = R[j] * Eigen::Vector3d(s.x(), s.y(), 1.0) + s.z() * t[j];
      const Eigen::Vector2d e = Eigen::Vector2d(h.x() / h.z(), h.y() / h.z()) - views[j].xy;
      c += e.squaredNorm();
      if (JtJ) {
        Eigen::Matrix<double, 2, 3> dproj;
        dproj << 1.0 / h.z(), 0.0, -h.x() / (h.z() * h.z()), 0.0, 1.0 / h.z(), -h.y() / (h.z() * h.z());
        Eigen::Matrix3d dh;
        dh << R[j].col(0), R[j].col(1), t[j];
        const Eigen::Matrix<double, 2, 3> J = dproj * dh;
        *JtJ += J.transpose() * J;
        *Jtr += J.transpose() * e;
      }
    }
    return c;
  };

  double lambda = 1e-3;
  Eigen::Matrix3d JtJ;
  Eigen::Vector3d Jtr;
  double c = cost(x, &JtJ, &Jtr);
  for (int it = 0; it < params.max_iterations; ++it) {
    Eigen::Matrix3d A = JtJ;
    A.diagonal() *= (1.0 + lambda);
    const Eigen::Vector3d dx = A.ldlt().solve(-Jtr);
    if (!dx.allFinite()) break;
    const Eigen::Vector3d xn = x + dx;
    const double cn = cost(xn, nullptr, nullptr);
    if (cn < c) {
      x = xn;
      c = cost(x, &JtJ, &Jtr);
      lambda = std::max(lambda / 10.0, 1e-10);
      if (dx.norm() < 1e-8) break;
    } else {
      lambda *= 10.0;
      if (lambda > 1e8) break;
    }
  }

  if (!(x.z() > 0.0) || !x.allFinite()) return TriangulationResult::kBadDepth;
  p_A = Eigen::Vector3d(x.x(), x.y(), 1.0) / x.z();
  if (p_A.z() < params.min_depth_m || p_A.z() > params.max_depth_m) return TriangulationResult::kBadDepth;
  double max_baseline = 0.0, max_err2 = 0.0;
  for (size_t j = 0; j < n; ++j) {
    const Eigen::Vector3d p_Cj = R[j] * p_A + t[j];
    if (p_Cj.z() < params.min_depth_m) return TriangulationResult::kBadDepth;
    max_err2 = std::max(max_err2, (p_Cj.head<2>() / p_Cj.z() - views[j].xy).squaredNorm());
    max_baseline = std::max(max_baseline, (views[j].p_G_C - anchor.p_G_C).norm());
  }
  if (max_baseline / p_A.norm() < params.min_parallax) return TriangulationResult::kLowParallax;
  if (max_err2 > params.max_reproj_norm * params.max_reproj_norm) return TriangulationResult::kLargeResidual;
  p_G = anchor.R_C_G.transpose() * p_A + anchor.p_G_C;
  return TriangulationResult::kOk;
}

}  // namespace lmsckf::msckf
