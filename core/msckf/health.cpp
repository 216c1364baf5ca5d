#include "msckf/health.h"

#include <cmath>
#include <sstream>

namespace lmsckf::msckf {

std::string HealthMonitor::check(const FilterState& x, const UpdateStats& s) {
  std::ostringstream why;
  const ImuState& imu = x.imu;
  if (!imu.q_I_G.coeffs().allFinite() || !imu.v_G_I.allFinite() || !imu.p_G_I.allFinite() || !imu.b_g.allFinite() ||
      !imu.b_a.allFinite())
    return "non-finite state";
  if (!x.P.allFinite()) return "non-finite covariance";
  const Eigen::VectorXd d = x.P.diagonal();
  if ((d.array() < -1e-12).any()) return "negative covariance diagonal";
  auto max_sigma = [&](int i) { return std::sqrt(std::max({d(i), d(i + 1), d(i + 2)})); };
  if (max_sigma(kTheta) > config_.max_attitude_sigma_rad) why << "attitude sigma " << max_sigma(kTheta) << " rad; ";
  if (max_sigma(kVel) > config_.max_velocity_sigma_mps) why << "velocity sigma " << max_sigma(kVel) << " m/s; ";
  if (max_sigma(kPos) > config_.max_position_sigma_m) why << "position sigma " << max_sigma(kPos) << " m; ";
  if (imu.v_G_I.norm() > config_.max_velocity_mps) why << "speed " << imu.v_G_I.norm() << " m/s; ";

  // Innovation: most features failing the gate frame after frame means the
  // state no longer explains the images.
  if (s.candidates >= config_.nis_min_features &&
      s.chi2_rejected > config_.nis_max_reject_ratio * static_cast<double>(s.candidates))
    ++bad_nis_frames_;
  else if (s.candidates >= config_.nis_min_features)
    bad_nis_frames_ = 0;
  if (bad_nis_frames_ >= config_.nis_window_frames)
    why << "innovation: " << bad_nis_frames_ << " frames with > " << config_.nis_max_reject_ratio * 100.0
        << " % chi2 rejects; ";
  return why.str();
}

}  // namespace lmsckf::msckf
