// Clopper-Pearson intervals and the incomplete beta function against closed
// forms: I_x for integer parameters is a binomial tail, so the interval's
// ends are where the binomial CDF equals alpha / 2.

#include "dtmpc/campaign/statistics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace dtmpc {
namespace {

/// P(X <= k) for X ~ Binomial(n, p), summed directly.
double binomial_cdf(int k, int n, double p) {
  double sum = 0.0;
  for (int i = 0; i <= k; ++i) {
    sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) +
                    i * std::log(p) + (n - i) * std::log1p(-p));
  }
  return sum;
}

TEST(IncompleteBeta, ClosedForms) {
  for (double x : {0.0, 0.01, 0.3, 0.5, 0.77, 0.999, 1.0}) {
    EXPECT_NEAR(regularized_incomplete_beta(x, 1.0, 1.0), x, 1e-14);
    EXPECT_NEAR(regularized_incomplete_beta(x, 3.0, 1.0), x * x * x, 1e-14);
    EXPECT_NEAR(regularized_incomplete_beta(x, 1.0, 4.0), 1.0 - std::pow(1.0 - x, 4), 1e-14);
    EXPECT_NEAR(regularized_incomplete_beta(x, 2.0, 2.0), 3 * x * x - 2 * x * x * x, 1e-14);
  }
  // I_x(k, n - k + 1) = P(Binomial(n, x) >= k).
  EXPECT_NEAR(regularized_incomplete_beta(0.03, 5.0, 196.0), 1.0 - binomial_cdf(4, 200, 0.03),
              1e-12);
  const double x = inverse_regularized_incomplete_beta(0.7, 3.0, 5.0);
  EXPECT_NEAR(regularized_incomplete_beta(x, 3.0, 5.0), 0.7, 1e-12);
  EXPECT_THROW(regularized_incomplete_beta(0.5, 0.0, 1.0), std::invalid_argument);
}

TEST(ClopperPearson, ZeroAndAllSuccessesInClosedForm) {
  for (int n : {1, 10, 47, 2000}) {
    const auto none = clopper_pearson(0, n);
    EXPECT_EQ(none[0], 0.0);
    EXPECT_NEAR(none[1], 1.0 - std::pow(0.025, 1.0 / n), 1e-12) << n;
    const auto all = clopper_pearson(n, n);
    EXPECT_NEAR(all[0], std::pow(0.025, 1.0 / n), 1e-12) << n;
    EXPECT_EQ(all[1], 1.0);
    // One success: the lower end solves 1 - (1 - p)^n = alpha / 2.
    if (n > 1) {
      EXPECT_NEAR(clopper_pearson(1, n)[0], 1.0 - std::pow(0.975, 1.0 / n), 1e-12);
    }
  }
}

TEST(ClopperPearson, EndsAreWhereTheBinomialTailsAreAlphaHalf) {
  // The textbook value (R: binom.test(1, 10)): [0.002528579, 0.445016117].
  const auto one_of_ten = clopper_pearson(1, 10);
  EXPECT_NEAR(one_of_ten[0], 0.002528579, 1e-9);
  EXPECT_NEAR(one_of_ten[1], 0.445016117, 1e-9);
  for (auto [k, n] : {std::pair{3, 20}, {7, 100}, {12, 2000}, {50, 60}}) {
    const auto ci = clopper_pearson(k, n);
    EXPECT_LT(ci[0], static_cast<double>(k) / n);
    EXPECT_GT(ci[1], static_cast<double>(k) / n);
    EXPECT_NEAR(1.0 - binomial_cdf(k - 1, n, ci[0]), 0.025, 1e-10) << k << "/" << n;
    EXPECT_NEAR(binomial_cdf(k, n, ci[1]), 0.025, 1e-10) << k << "/" << n;
  }
  // Other coverages: 90 %.
  const auto ci90 = clopper_pearson(3, 20, 0.10);
  EXPECT_NEAR(binomial_cdf(3, 20, ci90[1]), 0.05, 1e-10);
  EXPECT_EQ(clopper_pearson(0, 0)[1], 1.0);
  EXPECT_THROW(clopper_pearson(3, 2), std::invalid_argument);
  EXPECT_THROW(clopper_pearson(1, 2, 0.0), std::invalid_argument);
}

TEST(Percentile, InterpolatesLinearly) {
  EXPECT_EQ(percentile({}, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(percentile({3.0, 1.0, 2.0, 4.0}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(percentile({3.0, 1.0, 2.0, 4.0}, 1.0), 4.0);
  std::vector<double> v;
  for (int i = 0; i <= 100; ++i) v.push_back(i);
  EXPECT_DOUBLE_EQ(percentile(v, 0.99), 99.0);
}

}  // namespace
}  // namespace dtmpc
