// Time averages of correlated series with honest standard errors.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace jamscale {

struct Estimate {
  double value = 0.0;
  double err = 0.0;   // one standard error of the mean
  bool converged = true;  // false: the blocking test found no decorrelated level
};

// Standard error of the mean by the blocking transformation (Flyvbjerg and
// Petersen 1989), with the level chosen automatically by Jonsson's test
// (Phys. Rev. E 98, 043304 (2018)): the first level k at which
//   M_k = sum_{j>=k} n_j (gamma_j / s2_j)^2  <  chi2_{0.99}(levels - k),
// gamma_j being the lag-one autocovariance of the blocked series at level j;
// then var(mean) = s2_k / (n_k - 1) (1 + 2 rho1_k), the last factor being the
// first-order correction for the residual correlation of the block means.
Estimate blocking_mean(std::span<const double> x);

// Statistical inefficiency g = n var(mean) / var(x) (1 for independent data).
double statistical_inefficiency(std::span<const double> x);

// Start of the steady state: the index t0 >= min_start that maximises the
// effective sample size (n - t0) / g(x[t0:]) over candidates up to half the
// series (Chodera, J. Chem. Theory Comput. 12, 1799 (2016)).
std::size_t detect_transient(std::span<const double> x, std::size_t min_start);

}  // namespace jamscale
