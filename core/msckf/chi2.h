#pragma once
// Chi-squared quantiles for the innovation gate, computed here (no
// boost::math): the regularized lower incomplete gamma function P(a, x)
// (series for x < a+1, Lentz continued fraction otherwise), and its inverse by
// Newton's method from the Wilson-Hilferty approximation, bracketed by
// bisection. S-MSCKF's table holds the 5 % quantile (chi2.ppf(0.05)) by
// mistake; this one holds the upper 95 % gate: P(chi2_dof <= gate) = 0.95.
#include <vector>

namespace lmsckf::msckf {

/// Regularized lower incomplete gamma P(a, x), a > 0, x >= 0.
double regularizedGammaP(double a, double x);
/// CDF of the chi-squared distribution with `dof` degrees of freedom.
double chi2Cdf(double x, int dof);
/// The quantile x with chi2Cdf(x, dof) = p, 0 < p < 1.
double chi2Quantile(double p, int dof);

/// Quantiles for dof 1..max_dof precomputed at construction (fast lookup in
/// the update); larger dof are computed on demand.
/// Gate values chi2Quantile(confidence, dof); immutable after construction.
class Chi2Table {
 public:
  explicit Chi2Table(double confidence = 0.95, int max_dof = 500);
  double operator()(int dof) const;
  double confidence() const { return p_; }

 private:
  double p_;
  std::vector<double> table_;  // table_[dof]
};

}  // namespace lmsckf::msckf
