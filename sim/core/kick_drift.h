// The leap-frog's kick and drift (simulation.h) with the rebuild test of the
// next step, grain by grain, on forces already in registers:
//   v += F dt / m,  x += v dt,
//   u_i = r_i - r_i(t0) - dgamma y_i(t0) e_x,  counted where |u_i|^2 >= u2_rebuild
// (VerletList::displaced, neighbour_list.h). Two callers share it, so that
// they round alike: the fused update (update.h), which loads the forces, and
// the vector kernel's pass 2 (simd_pair_loop.h), which has just summed them.
// The multiply-adds are written out, not left to the compiler's contraction
// (which differs between builds), so that both agree with the plain loops of
// kick_drift_reference to the bit.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <vector>

#include "particles.h"
#include "simd.h"

namespace jamscale {
JAMSCALE_SIMD_NAMESPACE_BEGIN

// What the update of one step needs besides the particles.
template <int D>
struct KickDrift {
  double h = 0;           // dt / m
  double dt = 0;
  double dgamma = 0;      // the shear strain since the inner list's filtering, at the new time
  double u2_rebuild = 0;  // VerletList::rebuild_u2 at the new time
  const std::array<std::vector<double>, D>* x0 = nullptr;  // the positions at that filtering
};

// One step's kick and drift over the particles' arrays, four grains or one at
// a time; xv gets the grains' new x_0 .. x_{D-1}, v_0 .. v_{D-1} (the vector
// kernel's records).
template <int D>
class KickDriftPass {
 public:
  KickDriftPass(Particles<D>& p, const KickDrift<D>& k) : k_(k) {
    for (int d = 0; d < D; ++d) {
      x_[d] = p.x[d].data();
      v_[d] = p.v[d].data();
      r0_[d] = (*k.x0)[d].data();
    }
  }

  // Grains i .. i+3, their forces f[d] (component d, lane by lane); returns
  // how many are past the rebuild bound.
  // (The broadcasts of k_ are hoisted out of the callers' loops, into which
  // this is inlined.)
  [[gnu::always_inline]] int block(std::size_t i, const Simd4 (&f)[D], Simd4 (&xv)[2 * D]) const {
    Simd4 u2;
    for (int d = 0; d < D; ++d) {
      const Simd4 vd = mul_add(Simd4(k_.h), f[d], Simd4::load(v_[d] + i));
      const Simd4 xd = mul_add(Simd4(k_.dt), vd, Simd4::load(x_[d] + i));
      vd.store(v_[d] + i);
      xd.store(x_[d] + i);
      xv[d] = xd;
      xv[D + d] = vd;
      Simd4 u = xd - Simd4::load(r0_[d] + i);
      if (d == 0) u = mul_add(Simd4(-k_.dgamma), Simd4::load(r0_[1] + i), u);
      u2 = d == 0 ? u * u : mul_add(u, u, u2);
    }
    return std::popcount(static_cast<unsigned>((u2 >= Simd4(k_.u2_rebuild)).bits()));
  }

  // Grain i alone (a slice's tail), its force f.
  int one(std::size_t i, const double (&f)[D], double (&xv)[2 * D]) const {
    double u2 = 0.0;
    for (int d = 0; d < D; ++d) {
      v_[d][i] = mul_add_scalar(k_.h, f[d], v_[d][i]);
      x_[d][i] = mul_add_scalar(k_.dt, v_[d][i], x_[d][i]);
      xv[d] = x_[d][i];
      xv[D + d] = v_[d][i];
      double u = x_[d][i] - r0_[d][i];
      if (d == 0) u = mul_add_scalar(-k_.dgamma, r0_[1][i], u);
      u2 = d == 0 ? u * u : mul_add_scalar(u, u, u2);
    }
    return u2 >= k_.u2_rebuild;
  }

 private:
  std::array<double*, D> x_, v_;
  std::array<const double*, D> r0_;
  KickDrift<D> k_;
};

JAMSCALE_SIMD_NAMESPACE_END
}  // namespace jamscale
