#include "quality_collapse.h"

#include <gsl/gsl_multimin.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <vector>

namespace jamscale {

namespace {

struct ScaledPoint {
  double x, y, dy;
};

// The table's gdot values are the curves; each sorted by x.
std::vector<std::vector<ScaledPoint>> scaled_curves(const CollapseData& d, double phi_J, double a, double b) {
  std::map<double, std::vector<ScaledPoint>> by_gdot;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (!(d.value[i] > 0.0) || !(d.err[i] > 0.0)) continue;
    const double lg = std::log(d.gdot[i]);
    by_gdot[d.gdot[i]].push_back(
        {(d.phi[i] - phi_J) * std::exp(-b / a * lg), std::log(d.value[i]) - b * lg, d.err[i] / d.value[i]});
  }
  std::vector<std::vector<ScaledPoint>> curves;
  for (auto& [g, c] : by_gdot) {
    std::sort(c.begin(), c.end(), [](const ScaledPoint& p, const ScaledPoint& q) { return p.x < q.x; });
    curves.push_back(std::move(c));
  }
  return curves;
}

}  // namespace

double quality_function(const CollapseData& d, double phi_J, double a, double b, std::size_t* used) {
  if (!(a != 0.0) || !std::isfinite(a) || !std::isfinite(b) || !std::isfinite(phi_J))
    return std::numeric_limits<double>::infinity();
  const auto curves = scaled_curves(d, phi_J, a, b);
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    for (const ScaledPoint& p : curves[i]) {
      // Weighted sums over the bracketing points of every other curve.
      double K = 0, Kx = 0, Ky = 0, Kxx = 0, Kxy = 0;
      int brackets = 0;
      for (std::size_t j = 0; j < curves.size(); ++j) {
        if (j == i) continue;
        const auto& c = curves[j];
        const auto it = std::upper_bound(c.begin(), c.end(), p.x,
                                         [](double x, const ScaledPoint& q) { return x < q.x; });
        if (it == c.begin() || it == c.end()) continue;  // p lies outside curve j's x range
        for (const ScaledPoint* q : {&*(it - 1), &*it}) {
          const double w = 1.0 / (q->dy * q->dy);
          K += w;
          Kx += w * q->x;
          Ky += w * q->y;
          Kxx += w * q->x * q->x;
          Kxy += w * q->x * q->y;
        }
        ++brackets;
      }
      if (brackets == 0) continue;
      const double det = K * Kxx - Kx * Kx;
      if (!(det > 0.0)) continue;
      const double Y = (Kxx * Ky - Kx * Kxy + p.x * (K * Kxy - Kx * Ky)) / det;
      const double dY2 = (Kxx - 2.0 * p.x * Kx + p.x * p.x * K) / det;
      const double r = p.y - Y;
      sum += r * r / (p.dy * p.dy + std::max(0.0, dY2));
      ++n;
    }
  }
  if (used) *used = n;
  if (n < 3) return std::numeric_limits<double>::infinity();
  return sum / static_cast<double>(n);
}

namespace {

struct Objective {
  const CollapseData* data;
};

double gsl_objective(const gsl_vector* v, void* params) {
  const auto* o = static_cast<const Objective*>(params);
  const double S = quality_function(*o->data, gsl_vector_get(v, 0), gsl_vector_get(v, 1), gsl_vector_get(v, 2));
  // Nelder-Mead copes with a large value, not with +inf in its centroids.
  return std::isfinite(S) ? S : 1e300;
}

// Half-width of {p : S(p) <= S_min + 1} along parameter k, others fixed:
// bisection for the crossing on each side, averaged.
double profile_half_width(const CollapseData& d, std::array<double, 3> best, int k, double S_min, double step) {
  auto S_at = [&](double pk) {
    auto q = best;
    q[k] = pk;
    return quality_function(d, q[0], q[1], q[2]);
  };
  double width = 0.0;
  for (const double side : {-1.0, 1.0}) {
    double lo = 0.0, hi = step;
    int grow = 0;
    while (S_at(best[k] + side * hi) < S_min + 1.0 && grow < 40) {
      lo = hi;
      hi *= 2.0;
      ++grow;
    }
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (lo + hi);
      (S_at(best[k] + side * mid) < S_min + 1.0 ? lo : hi) = mid;
    }
    width += 0.5 * (lo + hi);
  }
  return 0.5 * width;
}

}  // namespace

QualityFit fit_quality(const CollapseData& d, const QualitySpec& spec) {
  Objective obj{&d};
  gsl_multimin_function f{&gsl_objective, 3, &obj};
  std::unique_ptr<gsl_vector, void (*)(gsl_vector*)> x(gsl_vector_alloc(3), gsl_vector_free);
  std::unique_ptr<gsl_vector, void (*)(gsl_vector*)> step(gsl_vector_alloc(3), gsl_vector_free);
  gsl_vector_set(x.get(), 0, spec.phi_J0);
  gsl_vector_set(x.get(), 1, spec.a0);
  gsl_vector_set(x.get(), 2, spec.b0);
  gsl_vector_set(step.get(), 0, spec.step_phi_J);
  gsl_vector_set(step.get(), 1, spec.step_a);
  gsl_vector_set(step.get(), 2, spec.step_b);
  std::unique_ptr<gsl_multimin_fminimizer, void (*)(gsl_multimin_fminimizer*)> m(
      gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, 3), gsl_multimin_fminimizer_free);
  gsl_multimin_fminimizer_set(m.get(), &f, x.get(), step.get());

  QualityFit r;
  int status = GSL_CONTINUE;
  for (r.iterations = 0; r.iterations < spec.max_iterations && status == GSL_CONTINUE; ++r.iterations) {
    if (gsl_multimin_fminimizer_iterate(m.get())) break;
    status = gsl_multimin_test_size(gsl_multimin_fminimizer_size(m.get()), spec.size_tolerance);
  }
  const gsl_vector* best = gsl_multimin_fminimizer_x(m.get());
  r.phi_J = gsl_vector_get(best, 0);
  r.a = gsl_vector_get(best, 1);
  r.b = gsl_vector_get(best, 2);
  r.S_min = quality_function(d, r.phi_J, r.a, r.b, &r.used);
  r.converged = status == GSL_SUCCESS && std::isfinite(r.S_min);
  if (r.converged) {
    const std::array<double, 3> p{r.phi_J, r.a, r.b};
    r.err_phi_J = profile_half_width(d, p, 0, r.S_min, 1e-4);
    r.err_a = profile_half_width(d, p, 1, r.S_min, 1e-3);
    r.err_b = profile_half_width(d, p, 2, r.S_min, 1e-3);
  }
  return r;
}

}  // namespace jamscale
