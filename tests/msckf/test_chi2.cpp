// Chi-squared quantiles computed without boost::math.
#include <gtest/gtest.h>

#include <cmath>

#include "msckf/chi2.h"

namespace lmsckf::msckf {
namespace {

TEST(MsckfChi2, MatchesReferenceQuantiles) {
  // scipy.stats.chi2.ppf(0.95, dof)
  EXPECT_NEAR(chi2Quantile(0.95, 1), 3.841458820694124, 1e-9);
  EXPECT_NEAR(chi2Quantile(0.95, 2), 5.991464547107979, 1e-9);
  EXPECT_NEAR(chi2Quantile(0.95, 4), 9.487729036781154, 1e-9);
  EXPECT_NEAR(chi2Quantile(0.95, 10), 18.307038053275146, 1e-8);
  EXPECT_NEAR(chi2Quantile(0.95, 100), 124.34211340400407, 1e-7);
  EXPECT_NEAR(chi2Quantile(0.99, 3), 11.344866730144373, 1e-8);
  // S-MSCKF's table holds the 5 % quantile instead; ours is the upper gate.
  EXPECT_NEAR(chi2Quantile(0.05, 1), 0.003932140000019522, 1e-9);
  EXPECT_GT(chi2Quantile(0.95, 1), 1.0);
}

TEST(MsckfChi2, TableIsTheInverseCdfForAllDof) {
  const Chi2Table table(0.95, 500);
  for (int dof = 1; dof <= 500; ++dof) {
    const double x = table(dof);
    ASSERT_NEAR(chi2Cdf(x, dof), 0.95, 1e-10) << "dof " << dof;
  }
  EXPECT_NEAR(table(600), chi2Quantile(0.95, 600), 1e-9);  // beyond the table: computed
  EXPECT_NEAR(regularizedGammaP(1.0, 2.0), 1.0 - std::exp(-2.0), 1e-14);
}

}  // namespace
}  // namespace lmsckf::msckf
