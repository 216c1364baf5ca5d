#include "eval/alignment.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>

#include "common/error.h"

namespace lmsckf::eval {

AlignmentMode parseAlignmentMode(const std::string& name) {
  if (name == "se3") return AlignmentMode::kSe3;
  if (name == "posyaw") return AlignmentMode::kPosYaw;
  if (name == "sim3") return AlignmentMode::kSim3;
  if (name == "none") return AlignmentMode::kNone;
  throw InputError("--align", "unknown alignment '" + name + "' (se3 | posyaw | sim3 | none)");
}

std::string toString(AlignmentMode mode) {
  switch (mode) {
    case AlignmentMode::kSe3:
      return "se3";
    case AlignmentMode::kPosYaw:
      return "posyaw";
    case AlignmentMode::kSim3:
      return "sim3";
    case AlignmentMode::kNone:
      return "none";
  }
  return "?";
}

namespace {

void checkSizes(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b, size_t min_n) {
  if (a.size() != b.size()) throw InputError("alignment", "estimate and ground truth differ in length");
  if (a.size() < min_n) {
    throw InputError("alignment",
                     "needs at least " + std::to_string(min_n) + " associated poses, got " + std::to_string(a.size()));
  }
}

Eigen::Vector3d mean(const std::vector<Eigen::Vector3d>& p) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (const auto& x : p) m += x;
  return m / static_cast<double>(p.size());
}

}  // namespace

Alignment umeyama(const std::vector<Eigen::Vector3d>& p_est, const std::vector<Eigen::Vector3d>& p_gt,
                  bool with_scale) {
  checkSizes(p_est, p_gt, 3);
  const double n = static_cast<double>(p_est.size());
  const Eigen::Vector3d mu_est = mean(p_est);
  const Eigen::Vector3d mu_gt = mean(p_gt);
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();  // eq. 38: (1/n) sum (y - mu_y)(x - mu_x)^T
  double var_est = 0.0;                             // eq. 36
  for (size_t i = 0; i < p_est.size(); ++i) {
    const Eigen::Vector3d de = p_est[i] - mu_est;
    sigma += (p_gt[i] - mu_gt) * de.transpose();
    var_est += de.squaredNorm();
  }
  sigma /= n;
  var_est /= n;
  if (!(var_est > 1e-18)) throw InputError("alignment", "estimated positions do not spread: alignment undefined");
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();  // eq. 39: reflection guard
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S(2, 2) = -1.0;
  Alignment a;
  a.R_gt_est = svd.matrixU() * S * svd.matrixV().transpose();                              // eq. 40
  a.scale = with_scale ? (svd.singularValues().asDiagonal() * S).trace() / var_est : 1.0;  // eq. 42
  a.t_gt_est = mu_gt - a.scale * a.R_gt_est * mu_est;                                      // eq. 41
  return a;
}

Alignment alignPositionYaw(const std::vector<Eigen::Vector3d>& p_est, const std::vector<Eigen::Vector3d>& p_gt) {
  checkSizes(p_est, p_gt, 1);
  const Eigen::Vector3d mu_est = mean(p_est);
  const Eigen::Vector3d mu_gt = mean(p_gt);
  // sum g^T Rz e = cos(theta) * sum(xg xe + yg ye) + sin(theta) * sum(yg xe - xg ye) + const.
  double c = 0.0, s = 0.0;
  for (size_t i = 0; i < p_est.size(); ++i) {
    const Eigen::Vector3d e = p_est[i] - mu_est;
    const Eigen::Vector3d g = p_gt[i] - mu_gt;
    c += g.x() * e.x() + g.y() * e.y();
    s += g.y() * e.x() - g.x() * e.y();
  }
  const double theta = (std::abs(c) + std::abs(s) > 0.0) ? std::atan2(s, c) : 0.0;
  Alignment a;
  a.R_gt_est = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  a.t_gt_est = mu_gt - a.R_gt_est * mu_est;
  return a;
}

Alignment align(const std::vector<Eigen::Vector3d>& p_est, const std::vector<Eigen::Vector3d>& p_gt,
                AlignmentMode mode) {
  switch (mode) {
    case AlignmentMode::kSe3:
      return umeyama(p_est, p_gt, false);
    case AlignmentMode::kSim3:
      return umeyama(p_est, p_gt, true);
    case AlignmentMode::kPosYaw:
      return alignPositionYaw(p_est, p_gt);
    case AlignmentMode::kNone:
      checkSizes(p_est, p_gt, 1);
      return Alignment{};
  }
  return Alignment{};
}

}  // namespace lmsckf::eval
