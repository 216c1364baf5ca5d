#pragma once
// The one EKF measurement update of the code base: the MSCKF's updaters (visual, gyro-bias pseudo-measurement)
// and both forms of the gyro-bias corrector call it. Like OpenVINS' StateHelper::EKFUpdate it takes H only on the
// state columns the measurement involves (listed block by block), so that a measurement of a few blocks of a large
// state costs O(n * columns * rows), not O(n^2 * rows) or O(n^3).
#include <Eigen/Core>
#include <vector>

namespace lmsckf {

/// Contiguous state columns [first, first + size) of a covariance.
struct StateColumns {
  int first = 0;
  int size = 0;
};

/// Measurement r = H dx_u + n, n ~ N(0, R), where dx_u stacks the error-state blocks `columns` in that order (H has
/// as many columns as the blocks' total size, r and R as many rows as H). Applies the Kalman update to P (n x n):
///   S = H P_uu H^T + R = L L^T,  W = L^-1 H P_u,:  (so K = P H^T S^-1 = W^T L^-1),
///   dx = K r = W^T L^-1 r,  P <- P - K S K^T = P - W^T W,
/// the covariance computed as a symmetric rank update of its lower half and mirrored, so it stays exactly
/// symmetric. Returns dx (size n); the caller applies it to its nominal state (additively or on a manifold).
/// S must be positive definite (R positive definite suffices).
Eigen::VectorXd ekfUpdate(Eigen::MatrixXd& P, const std::vector<StateColumns>& columns, const Eigen::MatrixXd& H,
                          const Eigen::VectorXd& r, const Eigen::MatrixXd& R);

}  // namespace lmsckf
