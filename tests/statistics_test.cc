// Error bars that mean what they say: blocking on processes with a known
// variance of the mean.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "statistics.h"

namespace jamscale {
namespace {

// AR(1): x_t = rho x_{t-1} + e_t, unit innovations; stationary start.
std::vector<double> ar1(std::size_t n, double rho, std::mt19937_64& rng, double mean = 0.0) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(n);
  double y = g(rng) / std::sqrt(1 - rho * rho);
  for (auto& v : x) {
    y = rho * y + g(rng);
    v = mean + y;
  }
  return x;
}

// Exact variance of the mean of n AR(1) samples.
double ar1_var_of_mean(std::size_t n, double rho) {
  const double var = 1.0 / (1 - rho * rho);
  double s = 0;
  for (std::size_t k = 1; k < n; ++k) s += 2.0 * (n - k) * std::pow(rho, k);
  return var * (n + s) / (double(n) * n);
}

TEST(Blocking, IndependentDataGiveTheNaiveError) {
  std::mt19937_64 rng(1);
  const auto x = ar1(1 << 14, 0.0, rng);
  const Estimate e = blocking_mean(x);
  EXPECT_TRUE(e.converged);
  EXPECT_NEAR(e.err, 1.0 / std::sqrt(double(1 << 14)), 0.15 / std::sqrt(double(1 << 14)));
}

TEST(Blocking, CorrelatedDataGiveTheExactErrorOnAverage) {
  std::mt19937_64 rng(2);
  const std::size_t n = 1 << 15;
  const double rho = 0.95;  // correlation time ~ 20 samples
  const double exact = std::sqrt(ar1_var_of_mean(n, rho));
  double mean_err = 0;
  const int reps = 40;
  for (int r = 0; r < reps; ++r) mean_err += blocking_mean(ar1(n, rho, rng)).err / reps;
  EXPECT_NEAR(mean_err, exact, 0.1 * exact);
}

TEST(Blocking, OneSigmaIntervalsCoverTheTruthAbout68PercentOfTheTime) {
  std::mt19937_64 rng(3);
  const int reps = 400;
  int covered = 0;
  for (int r = 0; r < reps; ++r) {
    const Estimate e = blocking_mean(ar1(4096, 0.9, rng, 5.0));
    if (std::abs(e.value - 5.0) <= e.err) ++covered;
  }
  const double frac = double(covered) / reps;
  EXPECT_GT(frac, 0.60);
  EXPECT_LT(frac, 0.76);
}

TEST(Blocking, ConstantSeriesHasNoError) {
  const std::vector<double> x(100, 2.5);
  const Estimate e = blocking_mean(x);
  EXPECT_EQ(e.value, 2.5);
  EXPECT_EQ(e.err, 0.0);
}

TEST(Transient, DetectedStartLiesPastTheRelaxation) {
  std::mt19937_64 rng(4);
  const std::size_t n = 20000;
  const double tau = 800;  // samples
  auto x = ar1(n, 0.5, rng);
  for (std::size_t t = 0; t < n; ++t) x[t] += 30.0 * std::exp(-double(t) / tau);
  const std::size_t t0 = detect_transient(x, 0);
  // The bias 30 exp(-t/tau) falls below the noise of the mean after ~ 8 tau.
  EXPECT_GT(t0, 3 * tau);
  EXPECT_LE(t0, n / 2);
  // A stationary series keeps (nearly) everything.
  const auto y = ar1(n, 0.5, rng);
  EXPECT_LT(detect_transient(y, 0), n / 10);
  // And the minimum start is respected.
  EXPECT_GE(detect_transient(y, 1234), 1234u);
}

}  // namespace
}  // namespace jamscale
