#include "synth/hold_still.h"

#include <cmath>
#include <cstdio>

#include "common/error.h"
#include "synth/spline_trajectory.h"

namespace lmsckf::synth {

namespace {
constexpr int64_t kStepNs = 5'000'000;  // 200 Hz, the generator's IMU grid
constexpr double kPi = 3.14159265358979323846;
}  // namespace

double HoldStill::pathTime(double u_s) const {
  const double w = u_s - hold_s;
  if (w <= 0.0) return 0.0;
  if (w >= ramp_s) return joinPathTime() + (w - ramp_s);
  return 0.5 * (w - ramp_s / kPi * std::sin(kPi * w / ramp_s));
}

std::vector<GroundTruthSample> holdStillSamples(const std::vector<GroundTruthSample>& samples, double start_s,
                                                double length_s, double pre_s, const HoldStill& hold, double knot_dt_s,
                                                const std::string& source) {
  if (samples.empty()) throw InputError(source, "empty trajectory");
  const int64_t t_start_ns = samples.front().t_ns + static_cast<int64_t>(std::llround(start_s * 200.0)) * kStepNs;
  const double path_end_s = hold.pathTime(length_s);
  // Fit around the path actually travelled (with a knot's worth of margin on each side).
  const int64_t keep_lo = t_start_ns - static_cast<int64_t>(1e9),
                keep_hi = t_start_ns + static_cast<int64_t>((path_end_s + 1.0) * 1e9);
  std::vector<GroundTruthSample> window;
  for (const auto& s : samples)
    if (s.t_ns >= keep_lo && s.t_ns <= keep_hi) window.push_back(s);
  const SplineTrajectory path = SplineTrajectory::fit(window, knot_dt_s, t_start_ns, source);
  if (path.startTime() > 1e-9 || path.endTime() < path_end_s) {
    char what[160];
    std::snprintf(what, sizeof(what),
                  "held-still motion needs the trajectory from %.3f to %.3f s; it covers %.3f to %.3f s", start_s,
                  start_s + path_end_s, start_s + path.startTime(), start_s + path.endTime());
    throw InputError(source, what);
  }
  std::vector<GroundTruthSample> out;
  const int64_t n_pre = static_cast<int64_t>(std::llround(pre_s * 200.0));
  const int64_t n_len = static_cast<int64_t>(std::llround(length_s * 200.0));
  for (int64_t k = -n_pre; k <= n_len; ++k) {
    const double u = static_cast<double>(k) * kStepNs * 1e-9;
    const TrajectoryState x = path.evaluate(hold.pathTime(u));
    GroundTruthSample s;
    s.t_ns = t_start_ns + k * kStepNs;
    s.p_W_B = x.p_W_B;
    s.q_W_B_hamilton = Eigen::Quaterniond(x.R_W_B).normalized();
    out.push_back(s);
  }
  return out;
}

}  // namespace lmsckf::synth
