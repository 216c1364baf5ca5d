#include "msckf/update.h"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <map>

#include "common/ekf_update.h"
#include "common/math.h"

namespace lmsckf::msckf {

bool observationJacobian(const CamState& c, const Eigen::Isometry3d& T_C1_C0, const Eigen::Vector3d& p_G,
                         const StereoObservation& z, bool oc, const Eigen::Vector3d& g_G, Eigen::MatrixXd& H_x,
                         Eigen::MatrixXd& H_f, Eigen::VectorXd& r) {
  const int m = z.rows();
  const Eigen::Matrix3d R_C0_G = c.R_C0_G();
  const Eigen::Matrix3d R_C1_C0 = T_C1_C0.linear();
  const Eigen::Vector3d p_C0 = R_C0_G * (p_G - c.p_G_C0);
  const Eigen::Vector3d p_C1 = R_C1_C0 * p_C0 + T_C1_C0.translation();
  if (p_C0.z() <= 1e-6 || (z.has_cam1 && p_C1.z() <= 1e-6)) return false;

  // R_C0_G = (I - [dth]x) R_hat: d p_C0 = [p_C0]x dth - R_C0_G dp_C0 + R_C0_G dp_G; p_C1 = R_C1_C0 p_C0 + t.
  Eigen::Matrix<double, 3, 6> dpc0_dx;
  dpc0_dx << skew(p_C0), -R_C0_G;
  H_x.resize(m, 6);
  H_f.resize(m, 3);
  r.resize(m);
  const Eigen::Matrix<double, 2, 3> J0 = projectionJacobian(p_C0);
  H_x.topRows<2>() = J0 * dpc0_dx;
  H_f.topRows<2>() = J0 * R_C0_G;
  r.head<2>() = z.xy0 - p_C0.head<2>() / p_C0.z();
  if (z.has_cam1) {
    const Eigen::Matrix<double, 2, 3> J1 = projectionJacobian(p_C1) * R_C1_C0;
    H_x.bottomRows<2>() = J1 * dpc0_dx;
    H_f.bottomRows<2>() = J1 * R_C0_G;
    r.tail<2>() = z.xy1 - p_C1.head<2>() / p_C1.z();
  }
  if (oc) {
    // S-MSCKF / Hesch 2014: remove from H_x its component along the clone's
    // yaw direction u = [R_C0_G g; [p_f - p_C0]x g] (at first estimates), and
    // make H_f = -H_x,p so that the translation direction stays in the null space.
    Eigen::Matrix<double, 6, 1> u;
    u.head<3>() = c.q_C0_G_null.toRotationMatrix() * g_G;
    u.tail<3>() = skew(p_G - c.p_G_C0_null) * g_G;
    const Eigen::MatrixXd A = H_x;
    H_x = A - (A * u) * (u.transpose() / u.squaredNorm());
    H_f = -H_x.rightCols<3>();
  }
  return true;
}

bool featureJacobian(const Feature& f, const FilterState& x, const std::vector<int64_t>& clone_ids,
                     const Eigen::Isometry3d& T_C1_C0, bool oc, const Eigen::Vector3d& g_G, FeatureJacobian& out) {
  int rows = 0;
  for (const int64_t id : clone_ids) rows += f.observations.at(id).rows();
  if (rows <= 3) return false;
  const int cols = kCloneDim * static_cast<int>(clone_ids.size());
  Eigen::MatrixXd H_x = Eigen::MatrixXd::Zero(rows, cols), H_f(rows, 3);
  Eigen::VectorXd r(rows);
  Eigen::MatrixXd hx, hf;
  Eigen::VectorXd ri;
  int row = 0;
  for (size_t k = 0; k < clone_ids.size(); ++k) {
    const StereoObservation& z = f.observations.at(clone_ids[k]);
    if (!observationJacobian(x.clones.at(clone_ids[k]), T_C1_C0, f.p_G, z, oc, g_G, hx, hf, ri)) return false;
    H_x.block(row, kCloneDim * static_cast<int>(k), hx.rows(), kCloneDim) = hx;
    H_f.middleRows(row, hf.rows()) = hf;
    r.segment(row, ri.size()) = ri;
    row += static_cast<int>(ri.size());
  }
  // Left null space of H_f: the last rows - 3 rows of Q^T (Mourikis eq. 23).
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(H_f);
  H_x.applyOnTheLeft(qr.householderQ().adjoint());
  r.applyOnTheLeft(qr.householderQ().adjoint());
  out.feature_id = f.id;
  out.clone_ids = clone_ids;
  out.H = H_x.bottomRows(rows - 3);
  out.r = r.tail(rows - 3);
  return true;
}

namespace {

Eigen::MatrixXd cloneBlock(const FilterState& x, const std::vector<int64_t>& clone_ids) {
  const int k = static_cast<int>(clone_ids.size());
  std::vector<int> idx(static_cast<size_t>(k));
  for (int i = 0; i < k; ++i) idx[static_cast<size_t>(i)] = x.cloneIndex(clone_ids[static_cast<size_t>(i)]);
  Eigen::MatrixXd P_sub(kCloneDim * k, kCloneDim * k);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j)
      P_sub.block<kCloneDim, kCloneDim>(kCloneDim * i, kCloneDim * j) =
          x.P.block<kCloneDim, kCloneDim>(idx[static_cast<size_t>(i)], idx[static_cast<size_t>(j)]);
  return P_sub;
}

}  // namespace

double mahalanobis(const FeatureJacobian& fj, const FilterState& x, double sigma2) {
  Eigen::MatrixXd S = fj.H * cloneBlock(x, fj.clone_ids) * fj.H.transpose();
  S.diagonal().array() += sigma2;
  return fj.r.dot(S.ldlt().solve(fj.r));
}

double FeatureGate::mahalanobis(const FeatureJacobian& fj) {
  auto it = factors_.find(fj.clone_ids);
  if (it == factors_.end()) {
    const Eigen::LLT<Eigen::MatrixXd> llt(cloneBlock(x_, fj.clone_ids));
    it = factors_
             .emplace(fj.clone_ids, llt.info() == Eigen::Success ? Eigen::MatrixXd(llt.matrixL()) : Eigen::MatrixXd())
             .first;
  }
  // A clone block that is not numerically positive definite: the dense form.
  if (it->second.size() == 0) return lmsckf::msckf::mahalanobis(fj, x_, sigma2_);
  const Eigen::MatrixXd B = fj.H * it->second.triangularView<Eigen::Lower>();
  const int m = static_cast<int>(fj.r.size());
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(m, m);
  S.diagonal().setConstant(sigma2_);
  S.selfadjointView<Eigen::Lower>().rankUpdate(B);  // lower half of B B^T + sigma2 I
  const Eigen::LLT<Eigen::MatrixXd, Eigen::Lower> chol(S);
  if (chol.info() != Eigen::Success) return lmsckf::msckf::mahalanobis(fj, x_, sigma2_);
  return chol.matrixL().solve(fj.r).squaredNorm();
}

Eigen::VectorXd visualUpdate(FilterState& x, const std::vector<FeatureJacobian>& features, double sigma2) {
  const int n = x.dim();
  int rows = 0;
  for (const auto& f : features) rows += static_cast<int>(f.r.size());
  if (rows == 0 || x.clones.empty()) return Eigen::VectorXd::Zero(n);

  // The stereo model involves only the clones the features were seen in:
  // work on those columns (u), in state order.
  std::map<int64_t, int> pos;  // clone stamp -> compact block
  for (const auto& f : features)
    for (const int64_t id : f.clone_ids) pos.emplace(id, 0);
  std::vector<int> state_idx;
  for (auto& kv : pos) {
    kv.second = static_cast<int>(state_idx.size());
    state_idx.push_back(x.cloneIndex(kv.first));
  }
  const int nu = kCloneDim * static_cast<int>(state_idx.size());
  std::vector<int> blk;  // per feature scratch: compact block of each of its clones

  Eigen::MatrixXd H;
  Eigen::VectorXd r;
  if (rows <= nu) {
    H.setZero(rows, nu);
    r.resize(rows);
    int row = 0;
    for (const auto& f : features) {
      const int m = static_cast<int>(f.r.size());
      for (size_t k = 0; k < f.clone_ids.size(); ++k)
        H.block(row, kCloneDim * pos.at(f.clone_ids[k]), m, kCloneDim) =
            f.H.middleCols(kCloneDim * static_cast<int>(k), kCloneDim);
      r.segment(row, m) = f.r;
      row += m;
    }
  } else {
    // Compression (Mourikis eq. 26-28): with H = [Q1 Q2][T_H; 0], only
    // T_H dx = Q1^T r carries information. T_H is the Cholesky factor of
    // H^T H, accumulated block-sparsely per feature (each touches only its
    // clones), which costs far less than a dense QR of the stacked H.
    Eigen::MatrixXd Lambda = Eigen::MatrixXd::Zero(nu, nu);
    Eigen::VectorXd eta = Eigen::VectorXd::Zero(nu);
    for (const auto& f : features) {
      const Eigen::MatrixXd HtH = f.H.transpose() * f.H;
      const Eigen::VectorXd Htr = f.H.transpose() * f.r;
      const int k = static_cast<int>(f.clone_ids.size());
      blk.resize(static_cast<size_t>(k));
      for (int a = 0; a < k; ++a) blk[static_cast<size_t>(a)] = kCloneDim * pos.at(f.clone_ids[static_cast<size_t>(a)]);
      for (int a = 0; a < k; ++a) {
        eta.segment<kCloneDim>(blk[static_cast<size_t>(a)]) += Htr.segment<kCloneDim>(kCloneDim * a);
        for (int b = 0; b < k; ++b)
          Lambda.block<kCloneDim, kCloneDim>(blk[static_cast<size_t>(a)], blk[static_cast<size_t>(b)]) +=
              HtH.block<kCloneDim, kCloneDim>(kCloneDim * a, kCloneDim * b);
      }
    }
    // A tiny ridge keeps the factor defined when a direction is unseen
    // (it then carries no information: its row has ~zero Jacobian and residual).
    Lambda.diagonal().array() += 1e-12 * Lambda.diagonal().maxCoeff() + 1e-300;
    const Eigen::LLT<Eigen::MatrixXd> llt(Lambda);
    H = llt.matrixU();             // T_H (nu x nu, upper)
    r = llt.matrixL().solve(eta);  // Q1^T r, since T_H^T (Q1^T r) = H^T r
    rows = nu;
  }

  std::vector<StateColumns> columns;
  columns.reserve(state_idx.size());
  for (const int i : state_idx) columns.push_back({i, kCloneDim});
  const Eigen::VectorXd dx =
      ekfUpdate(x.P, columns, H, r, Eigen::MatrixXd(sigma2 * Eigen::MatrixXd::Identity(rows, rows)));
  x.applyCorrection(dx);
  return dx;
}

}  // namespace lmsckf::msckf
