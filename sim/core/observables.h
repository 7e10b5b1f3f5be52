// Instantaneous observables of one measurement step, in the paper's
// definitions. Units: m = sigma_0 = k = 1 (or epsilon = 1 for the LJ law).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "pair_loop.h"

namespace jamscale {

// Kinetic sums over peculiar momenta p_i = m (v_i - gdot y_i e_x) at an
// integer time step.
template <int D>
struct KineticSums {
  std::array<double, D * D> pp_over_m{};  // sum_i p_a p_b / m
  double lab_kinetic_energy = 0.0;        // sum_i m |v_i|^2 / 2 (energy checks)
};

// The kinetic sums of the grains [lo, hi) at the on-step velocity
// v(t) = v(t - dt/2) + h f / 2 (h = dt / m; simulation.h), with the largest
// peculiar speed, which the blow-up check reads. Slices are joined in order.
template <int D>
struct KineticSlice {
  KineticSums<D> sums;
  double peculiar2_max = 0.0;  // max |v_i - gdot y_i e_x|^2
  std::size_t fastest = 0;     // the grain that has it
  void join(const KineticSlice& o) {
    for (int k = 0; k < D * D; ++k) sums.pp_over_m[k] += o.sums.pp_over_m[k];
    sums.lab_kinetic_energy += o.sums.lab_kinetic_energy;
    if (o.peculiar2_max > peculiar2_max) {
      peculiar2_max = o.peculiar2_max;
      fastest = o.fastest;
    }
  }
};

template <int D>
KineticSlice<D> kinetic_sums(const Particles<D>& p, const LeesEdwardsBox<D>& box, double h, std::size_t lo,
                             std::size_t hi) {
  KineticSlice<D> k;
  const double m = p.mass;
  for (std::size_t i = lo; i < hi; ++i) {
    Vec<D> vt, pec;
    for (int d = 0; d < D; ++d) vt[d] = p.v[d][i] + 0.5 * h * p.f[d][i];
    pec = vt;
    pec[0] -= box.streaming_velocity(p.x[1][i]);
    double pec2 = 0.0;
    for (int a = 0; a < D; ++a) {
      k.sums.lab_kinetic_energy += 0.5 * m * vt[a] * vt[a];
      pec2 += pec[a] * pec[a];
      for (int b = 0; b < D; ++b) k.sums.pp_over_m[a * D + b] += m * pec[a] * pec[b];
    }
    if (pec2 > k.peculiar2_max) {
      k.peculiar2_max = pec2;
      k.fastest = i;
    }
  }
  return k;
}

struct Sample {
  double T = 0;          // Eq. (T:calc): (1/(N D)) sum |p|^2 / (2m)
  double S = 0;          // Eq. (S:calc): contact (elastic + viscous) + kinetic
  double P = 0;          // Eq. (P:ex): contact + kinetic
  double Z = 0;          // contacts per particle, 2 (contacts) / N
  double S_contact = 0, S_kinetic = 0;
  double P_contact = 0, P_kinetic = 0;
  double potential_energy = 0;
  double lab_kinetic_energy = 0;
  double stress_asymmetry = 0;  // max |sigma_ab - sigma_ba| of the contact virial / V
};

// Sign convention: S > 0 when the system resists the imposed shear (upper
// layers pushed to +x). Kinetic parts are the paper's, with p p / (2m) as
// printed in Eqs. (S:calc) and (P:ex): half of the textbook Irving-Kirkwood
// term p p / m, consistently with T of Eq. (T:calc); so P_kinetic = n T.
template <int D>
Sample make_sample(const ContactSums<D>& c, const KineticSums<D>& k, std::size_t n, double volume) {
  Sample s;
  const double N = static_cast<double>(n);
  double pp_trace = 0.0, vir_trace = 0.0;
  for (int d = 0; d < D; ++d) {
    pp_trace += k.pp_over_m[d * D + d];
    vir_trace += c.virial[d * D + d];
  }
  s.T = 0.5 * pp_trace / (N * D);
  s.S_contact = -c.virial[0 * D + 1] / volume;
  s.S_kinetic = -0.5 * k.pp_over_m[0 * D + 1] / volume;
  s.S = s.S_contact + s.S_kinetic;
  s.P_contact = vir_trace / (D * volume);
  s.P_kinetic = 0.5 * pp_trace / (D * volume);
  s.P = s.P_contact + s.P_kinetic;
  s.Z = 2.0 * static_cast<double>(c.contacts) / N;
  s.potential_energy = c.potential_energy;
  s.lab_kinetic_energy = k.lab_kinetic_energy;
  for (int a = 0; a < D; ++a)
    for (int b = a + 1; b < D; ++b)
      s.stress_asymmetry = std::max(s.stress_asymmetry,
                                    std::abs(c.virial[a * D + b] - c.virial[b * D + a]) / volume);
  return s;
}

}  // namespace jamscale
