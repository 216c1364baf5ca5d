#include "eval/coverage.h"

#include <algorithm>
#include <vector>

#include "common/statistics.h"
#include "common/types.h"

namespace lmsckf::eval {

Coverage computeCoverage(const Trajectory& est, const Trajectory& gt, int64_t max_gap_ns) {
  Coverage c;
  if (gt.size() < 2) return c;
  const int64_t g0 = gt.front().t_ns, g1 = gt.back().t_ns;
  c.gt_span_s = toSeconds(g1 - g0);
  if (est.empty()) return c;

  std::vector<double> periods_ns;  // exact in a double below 2^53 ns (104 days)
  for (size_t k = 1; k < est.size(); ++k) periods_ns.push_back(static_cast<double>(est[k].t_ns - est[k - 1].t_ns));
  int64_t half_period = 0;
  if (const auto typical = upperMedian(std::move(periods_ns)))
    half_period = std::min(static_cast<int64_t>(*typical), max_gap_ns) / 2;

  // Covered intervals, merged on the fly (estimates are time-ordered).
  int64_t covered = 0, cur_lo = 0, cur_hi = 0, max_gap = 0;
  bool open = false;
  auto flush = [&]() {
    const int64_t lo = std::max(cur_lo, g0), hi = std::min(cur_hi, g1);
    if (hi > lo) covered += hi - lo;
  };
  for (size_t k = 0; k < est.size(); ++k) {
    const int64_t lo = est[k].t_ns - half_period, hi = est[k].t_ns + half_period;
    if (k > 0 && est[k].t_ns > g0 && est[k - 1].t_ns < g1) {
      max_gap = std::max(max_gap, std::min(est[k].t_ns, g1) - std::max(est[k - 1].t_ns, g0));
    }
    if (open && est[k].t_ns - est[k - 1].t_ns <= max_gap_ns) {
      cur_hi = std::max(cur_hi, hi);
      continue;
    }
    if (open) flush();
    cur_lo = lo;
    cur_hi = hi;
    open = true;
  }
  if (open) flush();
  c.covered_s = toSeconds(covered);
  c.fraction = c.gt_span_s > 0.0 ? c.covered_s / c.gt_span_s : 0.0;
  const int64_t start = std::max(g0, est.front().t_ns - half_period);
  c.first_estimate_delay_s = toSeconds(std::max<int64_t>(0, est.front().t_ns - g0));
  c.fraction_after_first = g1 > start ? std::min(1.0, c.covered_s / toSeconds(g1 - start)) : 0.0;
  c.max_gap_s = toSeconds(max_gap);
  return c;
}

}  // namespace lmsckf::eval
