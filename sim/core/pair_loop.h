// The one generic pair loop: applies any contact law (contact.h) to the pairs
// of a neighbour list under the box's sheared minimum image. Newton's third
// law, the image velocity and the virial live here once for every law.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "box.h"
#include "neighbour_list.h"
#include "particles.h"

namespace jamscale {

// Sums over contacts, gathered only on measurement steps.
template <int D>
struct ContactSums {
  // sum over pairs of r_ij,a F_ij,b with F_ij the force on i from j (elastic
  // plus viscous): the contact part of Eqs. (S:calc) and (P:ex).
  std::array<double, D * D> virial{};
  std::array<double, D * D> virial_elastic{};
  double potential_energy = 0.0;
  long contacts = 0;
  double worst_overlap_ratio = 0.0;  // max over contacts of xi / min(sigma_i, sigma_j)
  std::uint32_t worst_i = 0, worst_j = 0;
};

// Adds the forces of the pairs (i, j) with i in [i_begin, i_end) to the
// arrays f (not cleared): F(t) from positions x(t) and the velocities the
// caller keeps in p.v (the integrator passes the half-step velocities, see
// simulation.h). With Measure, also adds to *sums. The threaded loop
// (parallel_forces.h) runs this on slices of i, each into its own arrays.
template <bool Measure, int D, class Law>
void accumulate_forces(const Particles<D>& p, const LeesEdwardsBox<D>& box, const NeighbourList& nl,
                       const Law& law, std::size_t i_begin, std::size_t i_end,
                       std::type_identity_t<std::array<double*, D>> f,
                       std::type_identity_t<ContactSums<D>>* sums) {
  const std::uint32_t* start = nl.start.data();
  const std::uint32_t* nbr = nl.nbr.data();
  const double* sigma = p.sigma.data();
  std::array<const double*, D> x, v;
  for (int d = 0; d < D; ++d) {
    x[d] = p.x[d].data();
    v[d] = p.v[d].data();
  }
  // A local copy: the stores to f cannot then force reloads of its constants.
  const Law local_law = law;

  // The pair (i, j) with dr = r_i - (nearest image of r_j), that image moving
  // faster in x by v_image (image_y gdot L_y): adds the force on i to fi and
  // its opposite to f[.][j].
  const auto pair = [&](std::size_t i, std::uint32_t j, const Vec<D>& dr, const Vec<D>& vi, double si,
                        double v_image, Vec<D>& fi) __attribute__((always_inline)) {
    double r2 = 0.0;
    for (int d = 0; d < D; ++d) r2 += dr[d] * dr[d];
    const double sij = 0.5 * (si + sigma[j]);
    if (r2 >= sij * sij) return;

    // 1 / r as r / r^2: the divide then runs beside the sqrt, not after it,
    // which shortens each contact's chain of dependent operations (the loop
    // is bound by how many contacts are in flight).
    const double r = std::sqrt(r2);
    const double inv_r = r * (1.0 / r2);
    const double xi = sij - r;
    // Normal relative velocity v_ij,n = (v_i - v_j) . r_ij / r_ij.
    double v_n = (vi[0] - v[0][j] - v_image) * dr[0];
    for (int d = 1; d < D; ++d) v_n += (vi[d] - v[d][j]) * dr[d];
    v_n *= inv_r;

    const ContactForce fc = local_law(xi, sij, v_n);
    const double f_over_r = fc.total() * inv_r;
    // Fused where the CPU fuses, and written out so: left to the compiler,
    // the contraction of f_over_r dr_d into the sums differed between the
    // plain and the measuring step (which reuses the product in the virial),
    // and a measurement moved the grains by a rounding (tests/cadence_test.cc).
    for (int d = 0; d < D; ++d) {
#if defined(__FMA__) || defined(__ARM_FEATURE_FMA)
      fi[d] = std::fma(f_over_r, dr[d], fi[d]);
      f[d][j] = std::fma(-f_over_r, dr[d], f[d][j]);
#else
      const double fd = f_over_r * dr[d];
      fi[d] += fd;
      f[d][j] -= fd;
#endif
    }
    if constexpr (Measure) {
      const double fel_over_r = fc.elastic * inv_r;
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) {
          sums->virial[a * D + b] += dr[a] * (f_over_r * dr[b]);
          sums->virial_elastic[a * D + b] += dr[a] * (fel_over_r * dr[b]);
        }
      sums->potential_energy += local_law.energy(xi, sij);
      ++sums->contacts;
      const double ratio = xi / std::min(si, sigma[j]);
      if (ratio > sums->worst_overlap_ratio) {
        sums->worst_overlap_ratio = ratio;
        sums->worst_i = static_cast<std::uint32_t>(i);
        sums->worst_j = j;
      }
    }
  };

  // Interior pairs: r_i - r_j as it stands (see neighbour_list.h), and the
  // velocity exactly v_i - v_j (x - 0.0 is x).
  for (std::size_t i = i_begin; i < i_end; ++i) {
    Vec<D> ri, vi, fi{};
    for (int d = 0; d < D; ++d) {
      ri[d] = x[d][i];
      vi[d] = v[d][i];
    }
    const double si = sigma[i];
    for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) {
      const std::uint32_t j = nbr[k];
      Vec<D> dr;
      for (int d = 0; d < D; ++d) dr[d] = ri[d] - x[d][j];
      pair(i, j, dr, vi, si, 0.0, fi);
    }
    for (int d = 0; d < D; ++d) f[d][i] += fi[d];
  }
  // Pairs across a boundary, in a loop of their own (a second inner loop per
  // i cost a fifth of the time): the sheared minimum image, recomputed at
  // every step because the offset moves.
  const auto [q_begin, q_end] = nl.across_of(i_begin, i_end);
  for (std::size_t q = q_begin; q < q_end; ++q) {
    const std::uint32_t i = nl.across_i[q], j = nl.across_j[q];
    Vec<D> ri, rj, vi, fi{};
    for (int d = 0; d < D; ++d) {
      ri[d] = x[d][i];
      rj[d] = x[d][j];
      vi[d] = v[d][i];
    }
    const auto sep = box.separation(ri, rj);
    pair(i, j, sep.dr, vi, sigma[i], box.image_velocity(sep.image_y), fi);
    for (int d = 0; d < D; ++d) f[d][i] += fi[d];
  }
}

// Adds b to a (the sums of two slices of pairs); b's worst contact wins only
// if strictly worse, so the merge in slice order keeps the serial loop's
// choice.
template <int D>
void merge(ContactSums<D>& a, const ContactSums<D>& b) {
  for (int k = 0; k < D * D; ++k) {
    a.virial[k] += b.virial[k];
    a.virial_elastic[k] += b.virial_elastic[k];
  }
  a.potential_energy += b.potential_energy;
  a.contacts += b.contacts;
  if (b.worst_overlap_ratio > a.worst_overlap_ratio) {
    a.worst_overlap_ratio = b.worst_overlap_ratio;
    a.worst_i = b.worst_i;
    a.worst_j = b.worst_j;
  }
}

// The serial loop, and the reference for the threaded one: F(t) on every
// particle into p.f.
template <bool Measure, int D, class Law>
void compute_forces(Particles<D>& p, const LeesEdwardsBox<D>& box, const NeighbourList& nl, const Law& law,
                    std::type_identity_t<ContactSums<D>>* sums) {
  std::array<double*, D> f;
  for (int d = 0; d < D; ++d) {
    std::fill(p.f[d].begin(), p.f[d].end(), 0.0);
    f[d] = p.f[d].data();
  }
  accumulate_forces<Measure>(p, box, nl, law, 0, p.size(), f, sums);
}

}  // namespace jamscale
