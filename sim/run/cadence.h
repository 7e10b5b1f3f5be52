// How often a state point is measured (RunParams::sample_every = 0: auto).
//
// A measuring step costs about two plain ones (the contact sums, the kinetic
// sums, the blow-up checks), so measuring every 10 steps costs a tenth or more
// of a run. The statistics need samples much closer than the correlation
// time, no closer. bench/cadence_probe measured the statistical inefficiency
// g = n var(mean) / var(x) of T, S and P (2D poly, N = 2000, measuring every
// 10 steps; docs/speed-accuracy.md):
//   phi 0.843: g_T = 734, 2111 and 4e4 steps at gdot = 1e-4, 1e-5, 1e-6;
//   phi 0.856, gdot 1e-5: g_T = 465 (the shortest seen); phi 0.834: 2.4e4.
// T decorrelates fastest and its g grows about as gdot^-1/2 (at fixed phi).
// The rule below, 0.05 / sqrt(gdot dt) rounded down to a multiple of 10 steps
// (at least 10), keeps at least 15 samples in every g seen: 10 steps for gdot
// above 3.1e-5, 30 at 1e-5, 110 at 1e-6, 150 at 5e-7 (dt = 0.2). Multiples of 10
// make an auto run's measurements a subset of those of a run measuring every
// 10 steps, on the same trajectory (a measuring step moves the grains as a
// plain one does: tests/cadence_test.cc).
#pragma once

#include <algorithm>
#include <cmath>

namespace jamscale {

inline constexpr int kBaseSampleEvery = 10;

inline int auto_sample_every(double gdot, double dt) {
  const double steps = 0.05 / std::sqrt(std::abs(gdot) * dt);
  const double tens = std::floor(steps / kBaseSampleEvery);
  if (!(tens >= 1.0)) return kBaseSampleEvery;
  return kBaseSampleEvery * static_cast<int>(std::min(tens, 1e6));
}

// The cadence a run uses: sample_every as given, or the rule above for 0 --
// except where the point takes g(r), whose cadence counts measurements
// (RunParams::gr_every): there auto stays at 10 steps, as before the rule.
inline int resolved_sample_every(int sample_every, double gdot, double dt, bool takes_gr = false) {
  if (sample_every > 0) return sample_every;
  return takes_gr ? kBaseSampleEvery : auto_sample_every(gdot, dt);
}

}  // namespace jamscale
