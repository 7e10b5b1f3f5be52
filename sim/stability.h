// Time-step limits of the leap-frog for a contact law, from the linearised
// motion of one colliding pair (reduced mass m/2).
#pragma once

#include <cmath>
#include <type_traits>

#include "contact.h"

namespace jamscale {

// Overlap at which nonlinear laws are linearised, in units of sigma_0: a
// typical upper end of overlaps in the dense sheared states of the paper.
inline constexpr double kReferenceOverlap = 0.1;

inline double reference_stiffness(const LinearSpring& e) { return e.k; }
// For Delta < 1 the stiffness diverges at contact; take a smaller overlap.
inline double reference_overlap(double delta) { return delta >= 1.0 ? kReferenceOverlap : 0.1 * kReferenceOverlap; }
inline double reference_stiffness(const PowerLaw& e) { return e.stiffness(reference_overlap(e.delta)); }
inline double reference_stiffness(const HertzSpring& e) { return e.stiffness(kReferenceOverlap); }
inline double reference_stiffness(const HalfIntegerPowerLaw& e) { return e.stiffness(reference_overlap(e.delta())); }
inline double reference_stiffness(const RepulsiveLJ& e) { return e.stiffness_at_contact(1.0); }

// Soft-start target: the largest overlap (fraction of the smaller diameter)
// left by the energy minimisation, so that the first steps stay resolved.
inline double soft_start_overlap(const LinearSpring&) { return 0.25; }
inline double soft_start_overlap(const PowerLaw&) { return 0.25; }
inline double soft_start_overlap(const HertzSpring&) { return 0.25; }
inline double soft_start_overlap(const HalfIntegerPowerLaw&) { return 0.25; }
inline double soft_start_overlap(const RepulsiveLJ&) { return 0.02; }

inline double reference_damping(const LinearDashpot& d) { return d.eta; }
inline double reference_damping(const HertzDashpot& d) { return d.eta * std::sqrt(kReferenceOverlap); }
inline double reference_damping(const NoDashpot&) { return 0.0; }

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
  const double omega0_sq = reference_stiffness(law.elastic) / m_eff;
  const double gamma = reference_damping(law.dashpot) / (2.0 * m_eff);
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
