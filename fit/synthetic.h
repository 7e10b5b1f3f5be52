// Synthetic tables from a known master curve: the truth the fit tests and
// the calibration benchmarks (bench/) compare against.
#pragma once

#include <cmath>
#include <random>

#include "collapse.h"

namespace jamscale::synthetic {

struct Truth {
  Observable obs = Observable::S;
  double phi_J = 0.84285, a = 1.0, b = 0.4, A = 0.05, r = 0.03;
  double bagnold = 0.7;  // ln of the unjammed amplitude's departure, a smooth bump
  // A correction to scaling: X -> X exp(corr (r gdot)^w) (0: exact scaling).
  double corr = 0.0, w = 0.5;
};

// ln H(u) of the truth: the asymptotic basis plus a smooth correction that
// vanishes at u = 0 and u -> +inf and tends to `bagnold` as u -> -inf.
inline double true_log_H(const Truth& t, double u) {
  const Asymptotes as = asymptotes(t.obs);
  const double p = 0.5 * std::log(1 + u * u), q = std::asinh(0.5 * u);
  const double jp = t.a * (1 - as.c_jammed / t.b), jm = t.a * (1 - as.c_unjammed / t.b);
  const double bump = t.bagnold * 0.5 * (1 - std::tanh(q)) * (q * q / (1 + q * q));
  return jp * 0.5 * (p + q) + jm * 0.5 * (p - q) + bump;
}

inline double true_value(const Truth& t, double phi, double gdot) {
  const double rg = t.r * gdot;
  const double u = (phi - t.phi_J) / std::pow(rg, t.b / t.a);
  return t.A * std::pow(rg, t.b) * std::exp(true_log_H(t, u) + t.corr * std::pow(rg, t.w));
}

// Covariance errors only (no bootstrap, no nested windows), and joint fits
// without the cross-check of the observables' phi_J.
inline FitSpec covariance_only() {
  FitSpec s;
  s.bootstrap = 0;
  s.windows = false;
  s.consistency = false;
  return s;
}

// phi from 0.80 to 0.88 (step 0.01 unless given), gdot 1e-6 to 1e-3 (two per decade);
// relative noise rel (0: exact values, error bars still rel_err).
inline CollapseData make_table(const Truth& t, double rel_noise, double rel_err, unsigned seed,
                              double phi_lo = 0.80, double phi_hi = 0.88, double phi_step = 0.01) {
  CollapseData d;
  d.observable = t.obs;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; phi_lo + phi_step * i <= phi_hi + 1e-9; ++i)
    for (int k = 0; k <= 6; ++k) {
      const double phi = phi_lo + phi_step * i, gdot = 1e-6 * std::pow(10.0, 0.5 * k);
      const double x = true_value(t, phi, gdot);
      d.phi.push_back(phi);
      d.gdot.push_back(gdot);
      d.value.push_back(x * std::exp(rel_noise * g(rng)));
      d.err.push_back(rel_err * x);
    }
  return d;
}

}  // namespace jamscale::synthetic
