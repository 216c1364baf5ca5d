#include "common/imu_buffer.h"

#include <algorithm>
#include <iterator>

namespace lmsckf {

ImuSample interpolateImu(const ImuSample& a, const ImuSample& b, int64_t t_ns) {
  ImuSample s;
  s.t_ns = t_ns;
  const double span = static_cast<double>(b.t_ns - a.t_ns);
  const double u = span > 0.0 ? static_cast<double>(t_ns - a.t_ns) / span : 1.0;
  s.gyro_radps = (1.0 - u) * a.gyro_radps + u * b.gyro_radps;
  s.acc_mps2 = (1.0 - u) * a.acc_mps2 + u * b.acc_mps2;
  return s;
}

bool ImuBuffer::add(const ImuSample& s) {
  if (!samples_.empty() && s.t_ns <= samples_.back().t_ns) {
    ++dropped_;
    return false;
  }
  samples_.push_back(s);
  if (capacity_ > 0)
    while (samples_.size() > capacity_) samples_.pop_front();
  return true;
}

std::size_t ImuBuffer::upperBound(int64_t t_ns) const {
  const auto it = std::upper_bound(samples_.begin(), samples_.end(), t_ns,
                                   [](int64_t t, const ImuSample& s) { return t < s.t_ns; });
  return static_cast<std::size_t>(it - samples_.begin());
}

int64_t ImuBuffer::longestSpacingNs(int64_t t0_ns, int64_t t1_ns) const {
  const std::size_t first = upperBound(t0_ns);
  std::size_t i = first == 0 ? 0 : first - 1;
  int64_t longest = 0;
  for (; i + 1 < samples_.size() && samples_[i].t_ns < t1_ns; ++i)
    longest = std::max(longest, samples_[i + 1].t_ns - samples_[i].t_ns);
  return longest;
}

ImuSample ImuBuffer::sampleAt(int64_t t_ns) const {
  ImuSample out;
  out.t_ns = t_ns;
  if (samples_.empty()) return out;
  const std::size_t i = upperBound(t_ns);
  if (i == 0) {
    out = samples_.front();
  } else if (i == samples_.size()) {
    out = samples_.back();
  } else {
    return interpolateImu(samples_[i - 1], samples_[i], t_ns);
  }
  out.t_ns = t_ns;
  return out;
}

void ImuBuffer::dropBefore(int64_t t_ns) {
  while (!samples_.empty() && samples_.front().t_ns < t_ns) samples_.pop_front();
}

void ImuBuffer::discardBefore(int64_t t_ns) {
  while (samples_.size() >= 2 && samples_[1].t_ns <= t_ns) samples_.pop_front();
}

}  // namespace lmsckf
