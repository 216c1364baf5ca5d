#include "eval/report.h"

#include <iomanip>
#include <sstream>

namespace lmsckf::eval {

namespace {

std::string fmt(double v, int decimals) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(decimals) << v;
  return os.str();
}

}  // namespace

void writeAteMarkdown(std::ostream& os, const std::vector<SequenceEvaluation>& results, AlignmentMode mode) {
  os << "ATE after " << toString(mode) << " alignment (translation in m, rotation in rad)\n\n";
  os << "| sequence | poses | coverage % | t RMSE | t mean | t median | t std | t max | r RMSE | r mean | "
        "r median | r std | drift from start |\n";
  os << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  double sums[11] = {};
  for (const SequenceEvaluation& r : results) {
    const ErrorStats& t = r.ate.translation_m;
    const ErrorStats& q = r.ate.rotation_rad;
    const double v[11] = {
        100.0 * r.coverage.fraction, t.rmse, t.mean, t.median, t.std, t.max, q.rmse, q.mean, q.median, q.std,
        r.est_max_displacement_m};
    os << "| " << r.name << " | " << r.pairs << " | " << fmt(v[0], 1);
    for (int k = 1; k < 11; ++k) os << " | " << fmt(v[k], k >= 6 && k <= 9 ? 4 : 3);
    os << " |\n";
    for (int k = 0; k < 11; ++k) sums[k] += v[k];
  }
  if (results.size() > 1) {
    const double n = static_cast<double>(results.size());
    os << "| **mean** | | " << fmt(sums[0] / n, 1);
    for (int k = 1; k < 11; ++k) os << " | " << fmt(sums[k] / n, k >= 6 && k <= 9 ? 4 : 3);
    os << " |\n";
  }
}

void writeRpeMarkdown(std::ostream& os, const std::vector<SequenceEvaluation>& results) {
  os << "RPE over fixed GT path lengths d (translation in m and % of d, rotation in rad)\n\n";
  os << "| sequence | d [m] | pairs | t mean | t RMSE | t mean % | r mean | r RMSE |\n";
  os << "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const SequenceEvaluation& r : results) {
    for (const RpeResult& e : r.rpe) {
      os << "| " << r.name << " | " << fmt(e.distance_m, 1) << " | " << e.translation_m.count << " | ";
      if (e.translation_m.count == 0) {
        os << "- | - | - | - | - |\n";
        continue;
      }
      os << fmt(e.translation_m.mean, 3) << " | " << fmt(e.translation_m.rmse, 3) << " | "
         << fmt(e.translation_percent.mean, 2) << " | " << fmt(e.rotation_rad.mean, 4) << " | "
         << fmt(e.rotation_rad.rmse, 4) << " |\n";
    }
  }
}

void writeCsv(std::ostream& os, const std::vector<SequenceEvaluation>& results, AlignmentMode mode) {
  os << "sequence,align,pairs,coverage,coverage_after_first,max_gap_s,ate_rmse_m,ate_mean_m,ate_median_m,ate_std_m,"
        "ate_max_m,rot_rmse_rad,rot_mean_rad,rot_median_rad,rot_std_rad,drift_from_start_m,scale";
  if (!results.empty()) {
    for (const RpeResult& e : results.front().rpe) os << ",rpe" << fmt(e.distance_m, 1) << "_mean_m";
  }
  os << "\n";
  for (const SequenceEvaluation& r : results) {
    const ErrorStats& t = r.ate.translation_m;
    const ErrorStats& q = r.ate.rotation_rad;
    os << r.name << "," << toString(mode) << "," << r.pairs << "," << fmt(r.coverage.fraction, 6) << ","
       << fmt(r.coverage.fraction_after_first, 6) << "," << fmt(r.coverage.max_gap_s, 3) << "," << fmt(t.rmse, 6) << ","
       << fmt(t.mean, 6) << "," << fmt(t.median, 6) << "," << fmt(t.std, 6) << "," << fmt(t.max, 6) << ","
       << fmt(q.rmse, 6) << "," << fmt(q.mean, 6) << "," << fmt(q.median, 6) << "," << fmt(q.std, 6) << ","
       << fmt(r.est_max_displacement_m, 6) << "," << fmt(r.ate.alignment.scale, 6);
    for (const RpeResult& e : r.rpe) os << "," << (e.translation_m.count ? fmt(e.translation_m.mean, 6) : "nan");
    os << "\n";
  }
}

}  // namespace lmsckf::eval
