#include "pair_correlation.h"

#include <gsl/gsl_sf_bessel.h>

#include <algorithm>
#include <cmath>

namespace jamscale {

FirstPeak first_peak(const PairCorrelationResult& g) {
  FirstPeak p;
  if (misses_pairs_below_r_min(g)) {  // the peak may reach below r_min: unknown
    p.r0 = p.g0 = p.h0 = p.g0_err = p.h0_err = NAN;
    return p;
  }
  std::size_t m = 0;
  for (std::size_t b = 0; b < g.g.size(); ++b)
    if (g.g[b].value > g.g[m].value) m = b;
  p.r0 = g.r[m];
  p.g0 = g.g[m].value;
  const double half = 0.5 * p.g0;
  p.g0_err = g.g[m].err;
  double var_h = 0.0;
  auto crossing = [&](std::size_t inside, std::size_t outside) {
    const double a = g.g[inside].value, b = g.g[outside].value;
    const double t = (a - half) / (a - b);  // the crossing at r_in + t (r_out - r_in)
    const double slope = (a - b) / std::abs(g.r[outside] - g.r[inside]);
    // g near the crossing: (1 - t) a + t b, against g0 / 2.
    const double sg2 = std::pow((1 - t) * g.g[inside].err, 2) + std::pow(t * g.g[outside].err, 2) + std::pow(0.5 * p.g0_err, 2);
    var_h += sg2 / (slope * slope);
    return g.r[inside] + (g.r[outside] - g.r[inside]) * t;
  };
  std::size_t lo = m, hi = m;
  while (lo > 0 && g.g[lo - 1].value > half) --lo;
  while (hi + 1 < g.g.size() && g.g[hi + 1].value > half) ++hi;
  const double r_lo = lo > 0 ? crossing(lo, lo - 1) : g.r[lo] - 0.5 * g.dr;
  const double r_hi = hi + 1 < g.g.size() ? crossing(hi, hi + 1) : g.r[hi] + 0.5 * g.dr;
  p.h0 = r_hi - r_lo;
  p.h0_err = std::sqrt(var_h);
  return p;
}

double contact_number_from_g(const PairCorrelationResult& g, double sigma0) {
  const int D = g.dim;
  const double SD = unit_sphere_surface(D);
  double z = 0.0;
  for (std::size_t b = 0; b < g.g.size(); ++b) {
    const double lo = g.r[b] - 0.5 * g.dr, hi = std::min(sigma0, g.r[b] + 0.5 * g.dr);
    if (hi <= lo) break;
    // The bin's shell volume (or the part below sigma0) times g: the pairs in it.
    z += g.g[b].value * SD * (std::pow(hi, D) - std::pow(lo, D)) / D;
  }
  return g.number_density * z;
}

double pressure_from_g(const PairCorrelationResult& g, double sigma0, double k, double delta) {
  const int D = g.dim;
  const double SD = unit_sphere_surface(D), n = g.number_density;
  double integral = 0.0;
  for (std::size_t b = 0; b < g.g.size() && g.r[b] < sigma0; ++b) {
    const double r = g.r[b], w = std::min(g.dr, sigma0 - (r - 0.5 * g.dr));
    integral += std::pow(r, D) * k * std::pow(sigma0 - r, delta) * g.g[b].value * w;
  }
  return SD * n * n / (2.0 * D) * integral;
}

std::vector<Estimate> structure_factor(const PairCorrelationResult& g, const std::vector<double>& ks) {
  if (g.r_min > 0.0) throw std::invalid_argument("S(k) needs g(r) from r = 0 (structure.r_min = 0)");
  const int D = g.dim;
  const double nu = 0.5 * D - 1.0;
  const double pref = std::pow(2.0 * M_PI, 0.5 * D) * g.number_density;
  // J_nu(x) / x^nu, with its limit 1 / (2^nu Gamma(nu + 1)) at x = 0.
  auto kernel = [nu](double x) {
    if (x < 1e-8) return 1.0 / (std::pow(2.0, nu) * std::tgamma(nu + 1.0));
    return gsl_sf_bessel_Jnu(nu, x) / std::pow(x, nu);
  };
  std::vector<Estimate> out;
  for (const double k : ks) {
    double s = 0.0, var = 0.0;
    for (std::size_t b = 0; b < g.g.size(); ++b) {
      const double r = g.r[b];
      const double w = pref * std::pow(r, D - 1) * kernel(k * r) * g.dr;
      s += w * (g.g[b].value - 1.0);
      var += w * w * g.g[b].err * g.g[b].err;
    }
    out.push_back({1.0 + s, std::sqrt(var), true});
  }
  return out;
}

}  // namespace jamscale
