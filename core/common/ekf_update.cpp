#include "common/ekf_update.h"

#include <Eigen/Cholesky>

namespace lmsckf {

Eigen::VectorXd ekfUpdate(Eigen::MatrixXd& P, const std::vector<StateColumns>& columns, const Eigen::MatrixXd& H,
                          const Eigen::VectorXd& r, const Eigen::MatrixXd& R) {
  const int n = static_cast<int>(P.rows());
  const int rows = static_cast<int>(H.rows());
  const int nu = static_cast<int>(H.cols());
  // P_u,: (the rows of the involved blocks), then W = H P_u,: and H P_uu (its columns of the involved blocks).
  Eigen::MatrixXd P_u(nu, n);
  int c = 0;
  for (const StateColumns& b : columns) {
    P_u.middleRows(c, b.size) = P.middleRows(b.first, b.size);
    c += b.size;
  }
  Eigen::MatrixXd W = H * P_u;
  Eigen::MatrixXd HP_uu(rows, nu);
  c = 0;
  for (const StateColumns& b : columns) {
    HP_uu.middleCols(c, b.size) = W.middleCols(b.first, b.size);
    c += b.size;
  }
  Eigen::MatrixXd S(rows, rows);
  S.noalias() = HP_uu * H.transpose();
  S += R;
  const Eigen::LLT<Eigen::MatrixXd> chol(S);
  chol.matrixL().solveInPlace(W);                     // W = L^-1 H P
  const Eigen::VectorXd v = chol.matrixL().solve(r);  // L^-1 r
  Eigen::VectorXd dx = W.transpose() * v;             // K r = P H^T L^-T L^-1 r
  // P <- P - W^T W  (= P - K S K^T), as a symmetric rank update of the lower half.
  P.selfadjointView<Eigen::Lower>().rankUpdate(W.transpose(), -1.0);
  P.triangularView<Eigen::StrictlyUpper>() = P.transpose().triangularView<Eigen::StrictlyUpper>();
  return dx;
}

}  // namespace lmsckf
