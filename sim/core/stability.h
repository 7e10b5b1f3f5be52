// Time-step limits of the leap-frog for a contact law, from the motion of one
// colliding pair (reduced mass m/2) linearised at the law's
// reference_stiffness() and reference_damping() (contact.h).
#pragma once

#include <cmath>
#include <type_traits>

#include "contact.h"

namespace jamscale {

// Largest stable dt for x'' = -w0^2 x - 2 g x' when the leap-frog evaluates
// the damping with the half-step velocity (simulation.h): the recursion
// x+ = (2 - w0^2 h^2 - 2 g h) x - (1 - 2 g h) x- is stable iff
// w0^2 h^2 + 4 g h < 4, i.e. h < 2 (sqrt(g^2 + w0^2) - g) / w0^2.
inline double leapfrog_dt_bound(double omega0_sq, double gamma) {
  return 2.0 * (std::sqrt(gamma * gamma + omega0_sq) - gamma) / omega0_sq;
}

template <class Law>
double pair_dt_bound(const Law& law, double mass) {
  const double m_eff = 0.5 * mass;
  const double omega0_sq = law.elastic.reference_stiffness() / m_eff;
  const double gamma = law.dashpot.reference_damping() / (2.0 * m_eff);
  return leapfrog_dt_bound(omega0_sq, gamma);
}

// Whether the single-pair bound is exact for the law (linear spring and
// linear dashpot), or an estimate at a reference overlap.
template <class Law>
constexpr bool pair_dt_bound_is_exact() {
  return std::is_same_v<typename Law::elastic_type, LinearSpring> &&
         std::is_same_v<decltype(Law::dashpot), LinearDashpot>;
}

}  // namespace jamscale
