#include "track/gyro_integrator.h"

#include <algorithm>
#include <vector>

#include "common/error.h"
#include "common/math.h"

namespace lmsckf::track {

GyroIntegrator::GyroIntegrator(int capacity, double max_gap_s)
    : samples_(static_cast<size_t>(std::max(capacity, 2))), max_gap_ns_(toNanoseconds(max_gap_s)) {}

void GyroIntegrator::add(const ImuSample& s) {
  if (!s.gyro_radps.allFinite())
    throw InputError("imu", "gyro reading at t_ns=" + std::to_string(s.t_ns) + " is not finite");
  samples_.add(s);  // a non-increasing stamp is dropped and counted there
}

void GyroIntegrator::discardBefore(int64_t t_ns) {
  samples_.discardBefore(t_ns);
}

Eigen::Vector3d GyroIntegrator::rateAt(size_t i, int64_t t_ns) const {
  // i: index of the last sample with stamp <= t_ns (or 0 if t_ns is before all).
  const ImuSample& a = samples_[i];
  if (i + 1 >= samples_.size() || t_ns <= a.t_ns) return a.gyro_radps - bias_radps_;
  const ImuSample& b = samples_[i + 1];
  const double f = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  return (1.0 - f) * a.gyro_radps + f * b.gyro_radps - bias_radps_;
}

std::optional<Eigen::Matrix3d> GyroIntegrator::integrate(int64_t t0_ns, int64_t t1_ns) const {
  if (t1_ns < t0_ns || samples_.empty()) return std::nullopt;
  if (t1_ns == t0_ns) return Eigen::Matrix3d::Identity();
  // Knots: t0, every sample stamp inside (t0, t1), t1. Each knot interval must
  // be bounded by samples no farther apart than max_gap (an IMU gap otherwise).
  const auto first_after_t0 = samples_.begin() + static_cast<std::ptrdiff_t>(samples_.upperBound(t0_ns));
  // Coverage at the ends: the nearest samples around t0 and t1.
  const int64_t before_t0 =
      (first_after_t0 == samples_.begin()) ? INT64_MIN : std::prev(first_after_t0)->t_ns;  // <= t0
  const int64_t after_t0 = (first_after_t0 == samples_.end()) ? INT64_MAX : first_after_t0->t_ns;
  // Hole around t0: between the sample at/before t0 and the next one; tolerate
  // a missing side up to max_gap (frames stamped just before the first sample).
  auto hole_ok = [&](int64_t lo, int64_t hi, int64_t t) {
    if (lo == INT64_MIN) return hi != INT64_MAX && hi - t <= max_gap_ns_;
    if (hi == INT64_MAX) return t - lo <= max_gap_ns_;
    return hi - lo <= max_gap_ns_;
  };
  if (!hole_ok(before_t0, after_t0, t0_ns)) return std::nullopt;

  std::vector<int64_t> knots;
  knots.push_back(t0_ns);
  for (auto it = first_after_t0; it != samples_.end() && it->t_ns < t1_ns; ++it) knots.push_back(it->t_ns);
  knots.push_back(t1_ns);
  // The last sample must reach t1 within max_gap.
  {
    const auto first_after_t1 = samples_.begin() + static_cast<std::ptrdiff_t>(samples_.upperBound(t1_ns));
    const int64_t lo = (first_after_t1 == samples_.begin()) ? INT64_MIN : std::prev(first_after_t1)->t_ns;
    const int64_t hi = (first_after_t1 == samples_.end()) ? INT64_MAX : first_after_t1->t_ns;
    if (!hole_ok(lo, hi, t1_ns)) return std::nullopt;
  }
  for (size_t k = 1; k + 1 < knots.size(); ++k)
    if (knots[k + 1] - knots[k] > max_gap_ns_ && k + 1 < knots.size() - 1) return std::nullopt;

  Eigen::Matrix3d R_I0_I = Eigen::Matrix3d::Identity();
  size_t idx =
      (first_after_t0 == samples_.begin()) ? 0 : static_cast<size_t>(std::prev(first_after_t0) - samples_.begin());
  for (size_t k = 0; k + 1 < knots.size(); ++k) {
    const int64_t a = knots[k], b = knots[k + 1];
    const int64_t mid = a + (b - a) / 2;
    while (idx + 1 < samples_.size() && samples_[idx + 1].t_ns <= mid) ++idx;
    const Eigen::Vector3d w = rateAt(idx, mid);
    R_I0_I = R_I0_I * expSO3(w * toSeconds(b - a));
  }
  return R_I0_I;
}

}  // namespace lmsckf::track
