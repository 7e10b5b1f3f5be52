// The leap-frog's kick and drift (simulation.h) with the rebuild test of the
// next step (the formulas: kick_drift.h), for the grains [lo, hi), as a pass
// of its own. Two twins:
//   kick_drift_reference: plain loops over each array, then the list's own test
//     (u2: scratch of p.size());
//   kick_drift_fused: one pass, four grains at a time in registers (simd.h),
//     which also writes the vector pair kernel's records (simd_pair_loop.h) for
//     the next step's forces, so that the kernel need not pack them again.
// Both round alike (the same fused multiply-adds, written out, as is the
// list's test: not left to the compiler's contraction, which differs between
// builds), so they agree to the bit (tests/simd_pair_loop_test.cc). When it
// was made, the fused pass took 10.7 % of a 2D bench case step, where the
// kernel's packing (6.6 %), the rebuild test (5.1 %) and the kick and drift
// had taken more: the step went from 12.9 to 12.6 ns per grain
// (docs/benchmarks.md). Since then, in 2D a plain step's kick and drift are
// done in the kernel's pass 2 (SimdPairLoop::advance), with the same
// arithmetic (kick_drift.h); this pass serves the measuring steps and 3D.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "kick_drift.h"
#include "neighbour_list.h"
#include "particles.h"
#include "simd.h"
#include "simd_pair_loop.h"

namespace jamscale {
JAMSCALE_SIMD_NAMESPACE_BEGIN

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
                      SimdPairLoop<D>& records) {
  const KickDriftPass<D> pass(p, k);
  std::array<const double*, D> f_of;  // (p.f[d].data() in the loop would be read again after each store)
  for (int d = 0; d < D; ++d) f_of[d] = p.f[d].data();
  long count = 0;
  std::size_t i = lo;
  for (; i + 4 <= hi; i += 4) {
    Simd4 f[D], xv[2 * D];
    for (int d = 0; d < D; ++d) f[d] = Simd4::load(f_of[d] + i);
    count += pass.block(i, f, xv);
    records.write_records(i, xv);
  }
  for (; i < hi; ++i) {
    double f[D], xv[2 * D];
    for (int d = 0; d < D; ++d) f[d] = f_of[d][i];
    count += pass.one(i, f, xv);
    records.write_record(i, xv);
  }
  return count;
}

JAMSCALE_SIMD_NAMESPACE_END
}  // namespace jamscale
