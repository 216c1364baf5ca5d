#pragma once
// The gyro-bias pseudo-measurement (MsckfConfig::gyro_bias_fusion = continuous): the corrector's estimate
// (core/bias) enters as z = b_g + n, n ~ N(0, gyro_bias_cov_scale * C), once per new estimate.
#include <cstdint>
#include <optional>

#include "common/gyro_bias_estimate.h"
#include "msckf/msckf_config.h"
#include "msckf/state.h"

namespace lmsckf::msckf {

/// The gyro-bias updater of the Estimator (copies its config); applies each new corrector estimate once
/// through the one EKF update. Not thread-safe.
class GyroBiasUpdater {
 public:
  explicit GyroBiasUpdater(const MsckfConfig& config) : config_(config) {}

  /// Applies `estimate` (the latest valid one, if any) unless the fusion mode is not continuous or this
  /// estimate was used already. Returns whether an update was made.
  bool update(FilterState& x, const std::optional<GyroBiasEstimate>& estimate);
  /// Marks the estimate of stamp t_ns as used (it initialized the filter's b_g).
  void markUsed(int64_t t_ns) { used_t_ns_ = t_ns; }

 private:
  MsckfConfig config_;
  int64_t used_t_ns_ = -1;
};

}  // namespace lmsckf::msckf
