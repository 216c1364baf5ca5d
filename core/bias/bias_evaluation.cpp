#include "bias/bias_evaluation.h"

#include <algorithm>
#include <cmath>

#include "common/types.h"

namespace lmsckf::bias {

bool groundTruthBiasAt(const GroundTruth& gt, int64_t t_ns, Eigen::Vector3d* bias) {
  const auto& s = gt.samples;
  if (s.empty() || t_ns < s.front().t_ns || t_ns > s.back().t_ns) return false;
  auto it =
      std::lower_bound(s.begin(), s.end(), t_ns, [](const GroundTruthSample& a, int64_t t) { return a.t_ns < t; });
  if (it == s.begin()) {
    *bias = it->gyro_bias_radps;
    return true;
  }
  const auto& b1 = *it;
  const auto& b0 = *(it - 1);
  const double a = double(t_ns - b0.t_ns) / double(std::max<int64_t>(1, b1.t_ns - b0.t_ns));
  *bias = (1.0 - a) * b0.gyro_bias_radps + a * b1.gyro_bias_radps;
  return true;
}

BiasEvaluation evaluateBiasTrack(const std::vector<BiasTrackPoint>& track, const GroundTruth& gt, double after_s,
                                 double tol) {
  BiasEvaluation ev;
  if (track.empty()) return ev;
  const int64_t t0 = track.front().t_ns;
  ev.track_start_s = toSeconds(t0);
  std::vector<double> t;
  std::vector<Eigen::Vector3d> err;
  for (const auto& p : track) {
    Eigen::Vector3d g;
    if (!groundTruthBiasAt(gt, p.t_ns, &g)) continue;
    t.push_back(toSeconds(p.t_ns - t0));
    err.push_back(p.bias_radps - g);
  }
  ev.compared = t.size();
  if (t.empty()) return ev;
  ev.final_error = err.back();
  for (int a = 0; a < 3; ++a) {
    // Convergence: the last time the error was outside tol, then the next sample.
    std::ptrdiff_t last_out = -1;
    for (std::size_t i = 0; i < err.size(); ++i)
      if (std::abs(err[i](a)) > tol) last_out = static_cast<std::ptrdiff_t>(i);
    if (last_out + 1 < static_cast<std::ptrdiff_t>(err.size())) {
      const std::size_t i0 = static_cast<std::size_t>(last_out + 1);
      ev.converge_time_s(a) = t[i0];
      double s2 = 0;
      for (std::size_t i = i0; i < err.size(); ++i) s2 += err[i](a) * err[i](a);
      ev.rmse_after_converge(a) = std::sqrt(s2 / double(err.size() - i0));
    }
    double s2 = 0, mx = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < err.size(); ++i) {
      if (t[i] < after_s) continue;
      s2 += err[i](a) * err[i](a);
      mx = std::max(mx, std::abs(err[i](a)));
      ++n;
    }
    if (n) {
      ev.rmse_after_t(a) = std::sqrt(s2 / double(n));
      ev.max_abs_after_t(a) = mx;
    }
  }
  return ev;
}

}  // namespace lmsckf::bias
