// What a fast twin of the pair loop must reproduce of the reference loop's
// output (tests/parallel_forces_test.cc, tests/simd_pair_loop_test.cc): every
// force within 1e-13 of the largest, the same contacts, the energy and the
// virial to 1e-12, and the worst overlap ratio to a few ulps.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "observables.h"
#include "pair_loop.h"
#include "particles.h"

namespace jamscale::testing {

template <int D>
void expect_twin_output(const Particles<D>& ref, const Particles<D>& fast, const ContactSums<D>& s_ref,
                        const ContactSums<D>& s_fast) {
  const std::size_t n = ref.size();
  double fmax = 0.0;
  for (int d = 0; d < D; ++d)
    for (std::size_t i = 0; i < n; ++i) fmax = std::max(fmax, std::abs(ref.f[d][i]));
  ASSERT_GT(fmax, 0.01);  // the configuration is dense: real forces
  for (int d = 0; d < D; ++d)
    for (std::size_t i = 0; i < n; ++i) ASSERT_NEAR(fast.f[d][i], ref.f[d][i], 1e-13 * fmax) << "particle " << i;
  EXPECT_EQ(s_fast.contacts, s_ref.contacts);
  EXPECT_GT(s_ref.contacts, static_cast<long>(n));
  EXPECT_NEAR(s_fast.potential_energy, s_ref.potential_energy, 1e-12 * s_ref.potential_energy);
  for (int k = 0; k < D * D; ++k) {
    EXPECT_NEAR(s_fast.virial[k], s_ref.virial[k], 1e-12 * std::abs(s_ref.virial[0]));
    EXPECT_NEAR(s_fast.virial_elastic[k], s_ref.virial_elastic[k], 1e-12 * std::abs(s_ref.virial[0]));
  }
  EXPECT_DOUBLE_EQ(s_fast.worst_overlap_ratio, s_ref.worst_overlap_ratio);
}

// Two runs from one state, a reference and a fast twin, measured at each of
// `steps` steps: T, S, P and the contact count of every step agree to
// round-off (the runs part only as round-off grows in a chaotic system, far
// beyond these steps).
template <class Reference, class Fast>
void expect_runs_follow(Reference& reference, Fast& fast, int steps) {
  for (int s = 0; s < steps; ++s) {
    const Sample a = reference.step_measured();
    const Sample b = fast.step_measured();
    ASSERT_NEAR(b.S, a.S, 1e-9 * std::abs(a.P)) << "step " << s;
    ASSERT_NEAR(b.P, a.P, 1e-9 * std::abs(a.P)) << "step " << s;
    ASSERT_NEAR(b.T, a.T, 1e-9 * a.T) << "step " << s;
    ASSERT_EQ(b.Z, a.Z) << "step " << s;
  }
}

}  // namespace jamscale::testing
