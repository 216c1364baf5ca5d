#include "msckf/chi2.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lmsckf::msckf {

namespace {

// Series P(a,x) = e^-x x^a / Gamma(a+1) * sum x^n / ((a+1)...(a+n)), for x < a + 1.
double gammaSeries(double a, double x) {
  double sum = 1.0 / a, term = sum, ap = a;
  for (int n = 0; n < 10000; ++n) {
    ap += 1.0;
    term *= x / ap;
    sum += term;
    if (std::fabs(term) < std::fabs(sum) * 1e-15) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Continued fraction for Q(a,x) = 1 - P(a,x) (modified Lentz), for x >= a + 1.
double gammaContinuedFraction(double a, double x) {
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 10000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < 1e-15) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

}  // namespace

double regularizedGammaP(double a, double x) {
  if (!(a > 0.0) || !(x >= 0.0)) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return 0.0;
  if (x < a + 1.0) return gammaSeries(a, x);
  return 1.0 - gammaContinuedFraction(a, x);
}

double chi2Cdf(double x, int dof) {
  if (x <= 0.0) return 0.0;
  return regularizedGammaP(0.5 * dof, 0.5 * x);
}

double chi2Quantile(double p, int dof) {
  if (dof < 1 || !(p > 0.0 && p < 1.0)) return std::numeric_limits<double>::quiet_NaN();
  const double k = static_cast<double>(dof);
  // Start: Wilson-Hilferty, (X/k)^(1/3) ~ N(1 - 2/(9k), 2/(9k)), with the
  // normal quantile z_p from Newton on erfc.
  double z = 0.0;
  for (int i = 0; i < 50; ++i) {
    const double cdf = 0.5 * std::erfc(-z / std::sqrt(2.0));
    const double pdf = std::exp(-0.5 * z * z) / std::sqrt(2.0 * M_PI);
    const double step = (cdf - p) / std::max(pdf, 1e-300);
    z -= step;
    if (std::fabs(step) < 1e-14) break;
  }
  const double h = 2.0 / (9.0 * k);
  double x = k * std::pow(std::max(1.0 - h + z * std::sqrt(h), 1e-3), 3.0);

  // Bracket [lo, hi] and Newton with the chi2 pdf, falling back to bisection.
  double lo = 0.0, hi = std::max(2.0 * x, k + 40.0 * std::sqrt(2.0 * k) + 40.0);
  while (chi2Cdf(hi, dof) < p) hi *= 2.0;
  for (int i = 0; i < 200; ++i) {
    const double f = chi2Cdf(x, dof) - p;
    if (f < 0.0)
      lo = x;
    else
      hi = x;
    const double log_pdf = (0.5 * k - 1.0) * std::log(x) - 0.5 * x - 0.5 * k * std::log(2.0) - std::lgamma(0.5 * k);
    const double pdf = std::exp(log_pdf);
    double next = x - f / std::max(pdf, 1e-300);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::fabs(next - x) < 1e-12 * std::max(1.0, x)) {
      x = next;
      break;
    }
    x = next;
  }
  return x;
}

Chi2Table::Chi2Table(double confidence, int max_dof) : p_(confidence), table_(static_cast<size_t>(max_dof) + 1, 0.0) {
  for (int d = 1; d <= max_dof; ++d) table_[static_cast<size_t>(d)] = chi2Quantile(p_, d);
}

double Chi2Table::operator()(int dof) const {
  if (dof < 1) return 0.0;
  if (static_cast<size_t>(dof) < table_.size()) return table_[static_cast<size_t>(dof)];
  return chi2Quantile(p_, dof);
}

}  // namespace lmsckf::msckf
