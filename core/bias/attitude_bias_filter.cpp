#include "bias/attitude_bias_filter.h"

#include "bias/error_state_bias_filter.h"
#include "bias/paper_bias_filter.h"

namespace lmsckf::bias {

std::unique_ptr<AttitudeBiasFilter> AttitudeBiasFilter::create(const GyroBiasConfig& cfg, double gyro_noise_density,
                                                               double bias_walk_density) {
  if (cfg.mode == FilterMode::kPaper)
    return std::make_unique<PaperBiasFilter>(cfg, gyro_noise_density, bias_walk_density);
  return std::make_unique<ErrorStateBiasFilter>(cfg, gyro_noise_density, bias_walk_density);
}

}  // namespace lmsckf::bias
