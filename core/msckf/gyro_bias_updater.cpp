#include "msckf/gyro_bias_updater.h"

#include "common/ekf_update.h"

namespace lmsckf::msckf {

bool GyroBiasUpdater::update(FilterState& x, const std::optional<GyroBiasEstimate>& e) {
  if (config_.gyro_bias_fusion != GyroBiasFusion::kContinuous || !e || !e->valid || e->t_ns == used_t_ns_) return false;
  const Eigen::VectorXd dx = ekfUpdate(x.P, {{FilterState::imuId() + kBg, 3}}, Eigen::MatrixXd::Identity(3, 3),
                                       e->bias_radps - x.imu.b_g, config_.gyro_bias_cov_scale * e->covariance_radps2);
  x.applyCorrection(dx);
  used_t_ns_ = e->t_ns;
  return true;
}

}  // namespace lmsckf::msckf
