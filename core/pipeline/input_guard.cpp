#include "pipeline/input_guard.h"

#include <utility>

#include "common/input_check.h"

namespace lmsckf::pipeline {

InputGuard::InputGuard(bool strict, Log log) : strict_(strict), log_(std::move(log)) {}

bool InputGuard::acceptImu(const ImuSample& sample, const std::string& source) {
  try {
    const std::string name = source + " t_ns=" + std::to_string(sample.t_ns);
    checkImuFinite(sample, name);
    if (have_imu_) checkIncreasing(sample.t_ns, last_imu_t_ns_, name);
  } catch (const InputError& e) {
    reject(e);
    return false;
  }
  have_imu_ = true;
  last_imu_t_ns_ = sample.t_ns;
  return true;
}

bool InputGuard::acceptStereo(const StereoImages& images, int width, int height, const std::string& source) {
  try {
    const std::string stamp = " t_ns=" + std::to_string(images.t_ns);
    checkMonoImage(images.cam0, width, height, source + " cam0" + stamp);
    if (images.hasCam1()) checkMonoImage(images.cam1, width, height, source + " cam1" + stamp);
  } catch (const InputError& e) {
    reject(e);
    return false;
  }
  return true;
}

void InputGuard::reject(const InputError& error) {
  ++counts_[static_cast<size_t>(error.fault())];
  ++total_;
  if (first_.empty()) first_ = error.what();
  if (log_) log_(std::string(strict_ ? "stopped at " : "dropped ") + toString(error.fault()) + ": " + error.what());
  if (strict_) throw StrictStop(error);
}

std::string InputGuard::summary() const {
  if (total_ == 0) return "none";
  std::string s = std::to_string(total_) + " (";
  bool first = true;
  for (size_t f = 0; f < kFaults; ++f) {
    if (counts_[f] == 0) continue;
    s += (first ? "" : ", ") + std::string(toString(static_cast<InputFault>(f))) + " " + std::to_string(counts_[f]);
    first = false;
  }
  return s + ")";
}

}  // namespace lmsckf::pipeline
