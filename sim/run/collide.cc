#include "collide.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "simulation.h"

namespace jamscale {

double restitution_linear(double k, double eta, double mass) {
  const double m_eff = 0.5 * mass;
  const double gamma = eta / (2.0 * m_eff);
  const double w2 = k / m_eff - gamma * gamma;
  if (w2 <= 0.0) return 0.0;
  return std::exp(-M_PI * gamma / std::sqrt(w2));
}

namespace {

// One collision with the first contact a fraction `phase` of a step after
// the start. Returns e and the steps spent in contact.
template <class Law>
std::pair<double, long> one_collision(const Law& law, double dt, double v0, double phase) {
  constexpr int D = 2;
  Particles<D> p;
  p.resize(2);
  const double L = 20.0;
  const double gap = v0 * dt * (1.0 + phase);  // closes in 1 + phase steps
  p.set_position(0, {0.5 * L - 0.5 - 0.5 * gap, 0.5 * L});
  p.set_position(1, {0.5 * L + 0.5 + 0.5 * gap, 0.5 * L});
  p.set_velocity(0, {0.5 * v0, 0.0});
  p.set_velocity(1, {-0.5 * v0, 0.0});
  Simulation<D, Law> sim(std::move(p), LeesEdwardsBox<D>({L, L}, 0.0), law, dt, 0.5);
  long in_contact = 0;
  bool touched = false;
  // Give up after many contact times (a stuck, overdamped pair).
  const long max_steps = static_cast<long>(1000.0 / dt) + 1000;
  for (long s = 0; s < max_steps; ++s) {
    sim.step_measured();
    const bool contact = sim.last_contact_sums().contacts > 0;
    if (contact) {
      touched = true;
      ++in_contact;
    }
    if (touched && !contact) {
      const auto& q = sim.particles();
      const double v_rel = q.v[0][1] - q.v[0][0];  // separating > 0
      return {std::max(0.0, v_rel / v0), in_contact};
    }
  }
  return {0.0, in_contact};
}

}  // namespace

CollisionResult collide(const CollisionParams& p) {
  CollisionResult r;
  r.e_min = std::numeric_limits<double>::infinity();
  r.e_max = -r.e_min;
  with_contact_law(p.law, [&](auto law) {
    double sum = 0.0, steps = 0.0;
    for (int k = 0; k < p.phases; ++k) {
      const auto [e, n] = one_collision(law, p.dt, p.v0, (k + 0.5) / p.phases);
      sum += e;
      steps += n;
      r.e_min = std::min(r.e_min, e);
      r.e_max = std::max(r.e_max, e);
    }
    r.e_measured = sum / p.phases;
    r.contact_steps = steps / p.phases;
    return 0;
  });
  r.analytic_known = p.law.law == ElasticLaw::power && p.law.delta == 1.0 && p.law.damping == Damping::linear;
  r.e_analytic = r.analytic_known ? restitution_linear(p.law.k, p.law.eta) : NAN;
  return r;
}

}  // namespace jamscale
