#include "statistics.h"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace jamscale {

namespace {

struct Level {
  std::size_t n;
  double s2;     // variance (1/n normalisation)
  double gamma;  // lag-one autocovariance
};

std::vector<Level> blocking_levels(std::span<const double> x, double mean) {
  std::vector<Level> levels;
  std::vector<double> y(x.begin(), x.end());
  while (y.size() >= 2) {
    const std::size_t n = y.size();
    double s2 = 0.0, gamma = 0.0;
    for (std::size_t t = 0; t < n; ++t) s2 += (y[t] - mean) * (y[t] - mean);
    for (std::size_t t = 0; t + 1 < n; ++t) gamma += (y[t] - mean) * (y[t + 1] - mean);
    levels.push_back({n, s2 / n, gamma / n});
    // Halve: drop the first element of an odd series (the oldest sample).
    const std::size_t first = n % 2;
    std::vector<double> z((n - first) / 2);
    for (std::size_t k = 0; k < z.size(); ++k) z[k] = 0.5 * (y[first + 2 * k] + y[first + 2 * k + 1]);
    y.swap(z);
  }
  return levels;
}

}  // namespace

Estimate blocking_mean(std::span<const double> x) {
  Estimate e;
  if (x.empty()) {
    e.value = NAN;
    e.err = NAN;
    e.converged = false;
    return e;
  }
  e.value = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  if (x.size() < 4) {
    e.err = NAN;
    e.converged = false;
    return e;
  }
  const auto levels = blocking_levels(x, e.value);
  const std::size_t d = levels.size();
  // A constant series has no error.
  if (levels[0].s2 <= 0.0) {
    e.err = 0.0;
    return e;
  }
  std::vector<double> terms(d);
  for (std::size_t j = 0; j < d; ++j)
    terms[j] = levels[j].s2 > 0.0
                   ? static_cast<double>(levels[j].n) * std::pow(levels[j].gamma / levels[j].s2, 2)
                   : 0.0;
  double M = std::accumulate(terms.begin(), terms.end(), 0.0);
  std::size_t k = 0;
  for (; k < d; ++k) {
    if (M < gsl_cdf_chisq_Pinv(0.99, static_cast<double>(d - k))) break;
    M -= terms[k];
  }
  // Levels with fewer than 4 blocks say nothing reliable.
  const std::size_t last_usable = d >= 2 ? d - 2 : 0;
  if (k > last_usable) {
    k = last_usable;
    e.converged = false;
  }
  // At the chosen level neighbouring block means are still weakly
  // correlated, which biases the plain blocking error low (by 10-20 % for
  // correlation times of a few per cent of the series). Correct to first
  // order with their lag-one correlation: var(mean) = s2 / (n - 1) (1 + 2 rho1).
  // On AR(1) series this brings the one-sigma coverage to 68-71 %
  // (tests/statistics_test.cc).
  const double nk = static_cast<double>(levels[k].n);
  const double rho1 = std::clamp(levels[k].gamma / levels[k].s2, -0.25, 0.5);
  e.err = std::sqrt(levels[k].s2 / (nk - 1.0) * (1.0 + 2.0 * rho1));
  return e;
}

double statistical_inefficiency(std::span<const double> x) {
  const Estimate e = blocking_mean(x);
  const double n = static_cast<double>(x.size());
  double var = 0.0;
  for (double v : x) var += (v - e.value) * (v - e.value);
  var /= n;
  if (var <= 0.0) return 1.0;
  return std::max(1.0, n * e.err * e.err / var);
}

std::size_t detect_transient(std::span<const double> x, std::size_t min_start) {
  const std::size_t n = x.size();
  if (n < 16 || min_start >= n / 2) return std::min(min_start, n);
  constexpr int kCandidates = 40;
  std::size_t best = min_start;
  double best_neff = -1.0;
  const std::size_t last = n / 2;
  for (int c = 0; c <= kCandidates; ++c) {
    const std::size_t t0 = min_start + (last - min_start) * c / kCandidates;
    const auto tail = x.subspan(t0);
    const double neff = static_cast<double>(tail.size()) / statistical_inefficiency(tail);
    if (neff > best_neff) {
      best_neff = neff;
      best = t0;
    }
  }
  return best;
}

}  // namespace jamscale
