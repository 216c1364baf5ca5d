#pragma once
// Measurement model and EKF update (Mourikis & Roumeliotis 2007 Sec. III-E,
// stereo as Sun et al. 2018 Appendix B): per observation 4 rows (cam0 and
// cam1 normalized coordinates; 2 when cam1 did not match), left null-space
// projection of H_f, chi-squared gate, QR compression, then the one EKF
// update (common/ekf_update.h).
#include <Eigen/Geometry>
#include <map>
#include <vector>

#include "msckf/chi2.h"
#include "msckf/feature.h"
#include "msckf/state.h"

namespace lmsckf::msckf {

/// Jacobians of one stereo observation of the world point p_G in clone c:
/// residual r = z - h(x), H_x wrt the clone error (rows x 6), H_f wrt p_G
/// (rows x 3). With `oc`, H_x is projected as in S-MSCKF so that
/// H_x N_clone + H_f N_f = 0 for the yaw direction at the clone's first
/// estimates (Hesch et al. 2014). Returns false if p_G is behind a camera.
bool observationJacobian(const CamState& c, const Eigen::Isometry3d& T_C1_C0, const Eigen::Vector3d& p_G,
                         const StereoObservation& z, bool oc, const Eigen::Vector3d& g_G, Eigen::MatrixXd& H_x,
                         Eigen::MatrixXd& H_f, Eigen::VectorXd& r);

/// A feature's measurement after the null-space projection, on the columns
/// of the clones it involves (compact: 6 columns per clone in clone_ids order).
struct FeatureJacobian {
  uint64_t feature_id = 0;
  std::vector<int64_t> clone_ids;
  Eigen::MatrixXd H;  ///< (M - 3) x 6k
  Eigen::VectorXd r;  ///< M - 3
};

/// Stacks the observations of f in clone_ids and projects on the left null
/// space of H_f (Householder QR of H_f, Mourikis eq. 23-24). False when fewer
/// than 4 rows remain or a view is behind the camera.
bool featureJacobian(const Feature& f, const FilterState& x, const std::vector<int64_t>& clone_ids,
                     const Eigen::Isometry3d& T_C1_C0, bool oc, const Eigen::Vector3d& g_G, FeatureJacobian& out);

/// Mahalanobis distance r^T (H P H^T + sigma2 I)^-1 r of one feature.
double mahalanobis(const FeatureJacobian& fj, const FilterState& x, double sigma2);

/// Gating many features against one state: caches the Cholesky factor L of
/// the clone-block covariance P_kk = L L^T per clone set (tracks that end
/// together share their clones), so that each feature costs B = H L and
/// S = B B^T + sigma2 I instead of a dense H P_kk H^T. The state must not
/// change while the gate is in use (updateWindow gates, then updates).
class FeatureGate {
 public:
  FeatureGate(const FilterState& x, double sigma2) : x_(x), sigma2_(sigma2) {}
  /// Same value as mahalanobis(fj, x, sigma2).
  double mahalanobis(const FeatureJacobian& fj);

 private:
  const FilterState& x_;
  double sigma2_;
  std::map<std::vector<int64_t>, Eigen::MatrixXd> factors_;  ///< clone set -> L (empty if P_kk not PD)
};

/// Stacks the features' measurements, compresses them by QR when there are
/// more rows than clone columns (Mourikis eq. 26-28), and applies the EKF
/// update (common/ekf_update.h) on the columns of the clones involved, then
/// the correction to every block of the state. Returns the correction (already
/// applied) for diagnostics.
Eigen::VectorXd visualUpdate(FilterState& x, const std::vector<FeatureJacobian>& features, double sigma2);

}  // namespace lmsckf::msckf
