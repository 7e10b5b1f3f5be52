// The leap-frog's kick and drift (simulation.h) with the rebuild test of the
// next step, for the grains [lo, hi):
//   v += F dt / m,  x += v dt,
//   u_i = r_i - r_i(t0) - dgamma y_i(t0) e_x,  counted where |u_i|^2 >= u2_rebuild
// (VerletList::displaced, neighbour_list.h). Two twins:
//   kick_drift_reference: plain loops over each array, then the list's own test
//     (u2: scratch of p.size());
//   kick_drift_fused: one pass, four grains at a time in registers (simd.h),
//     which also writes the vector pair kernel's records (simd_pair_loop.h) for
//     the next step's forces, so that the kernel need not pack them again.
// Both round alike (the same fused multiply-adds, written out, as is the
// list's test: not left to the compiler's contraction, which differs between
// builds), so they agree to the bit (tests/simd_pair_loop_test.cc). In the 2D bench case the fused pass takes
// 10.7 % of a step, where the kernel's packing (6.6 %), the rebuild test
// (5.1 %) and the kick and drift took more: the step went from 12.9 to 12.6 ns
// per grain (docs/benchmarks.md).
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <vector>

#include "neighbour_list.h"
#include "particles.h"
#include "simd.h"
#include "simd_pair_loop.h"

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

template <int D>
long kick_drift_reference(Particles<D>& p, std::size_t lo, std::size_t hi, const KickDrift<D>& k,
                          const VerletList<D>& list, double* __restrict u2) {
  for (int d = 0; d < D; ++d) {
    double* __restrict x = p.x[d].data();
    double* __restrict v = p.v[d].data();
    const double* __restrict f = p.f[d].data();
    for (std::size_t i = lo; i < hi; ++i) {
      v[i] = mul_add_scalar(k.h, f[i], v[i]);
      x[i] = mul_add_scalar(k.dt, v[i], x[i]);
    }
  }
  return list.displaced(p, lo, hi, k.dgamma, k.u2_rebuild, u2);
}

template <int D>
long kick_drift_fused(Particles<D>& p, std::size_t lo, std::size_t hi, const KickDrift<D>& k,
                      SimdPairLoop<D>* records) {
  const auto& x0 = *k.x0;
  std::array<double*, D> x, v;
  std::array<const double*, D> f, r0;
  for (int d = 0; d < D; ++d) {
    x[d] = p.x[d].data();
    v[d] = p.v[d].data();
    f[d] = p.f[d].data();
    r0[d] = x0[d].data();
  }
  long count = 0;
  std::size_t i = lo;
  const Simd4 h(k.h), dt(k.dt), minus_dgamma(-k.dgamma), bound(k.u2_rebuild);
  for (; i + 4 <= hi; i += 4) {
    Simd4 xv[2 * D], u2;
    for (int d = 0; d < D; ++d) {
      const Simd4 vd = mul_add(h, Simd4::load(f[d] + i), Simd4::load(v[d] + i));
      const Simd4 xd = mul_add(dt, vd, Simd4::load(x[d] + i));
      vd.store(v[d] + i);
      xd.store(x[d] + i);
      xv[d] = xd;
      xv[D + d] = vd;
      Simd4 u = xd - Simd4::load(r0[d] + i);
      if (d == 0) u = mul_add(minus_dgamma, Simd4::load(r0[1] + i), u);
      u2 = d == 0 ? u * u : mul_add(u, u, u2);
    }
    count += std::popcount(static_cast<unsigned>((u2 >= bound).bits()));
    if (records) records->write_records(i, xv);
  }
  for (; i < hi; ++i) {
    double xv[2 * D], u2 = 0.0;
    for (int d = 0; d < D; ++d) {
      v[d][i] = mul_add_scalar(k.h, f[d][i], v[d][i]);
      x[d][i] = mul_add_scalar(k.dt, v[d][i], x[d][i]);
      xv[d] = x[d][i];
      xv[D + d] = v[d][i];
      double u = x[d][i] - r0[d][i];
      if (d == 0) u = mul_add_scalar(-k.dgamma, r0[1][i], u);
      u2 = d == 0 ? u * u : mul_add_scalar(u, u, u2);
    }
    count += u2 >= k.u2_rebuild;
    if (records) records->write_record(i, xv);
  }
  return count;
}

JAMSCALE_SIMD_NAMESPACE_END
}  // namespace jamscale
