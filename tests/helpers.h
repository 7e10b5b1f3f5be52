// Random configurations for the tests.
#pragma once

#include <random>

#include "box.h"
#include "dispersion.h"
#include "particles.h"

namespace jamscale::testing {

// N grains at uniform random positions (overlaps allowed) in the box, with
// random velocities of size ~v_scale on top of the shear profile.
template <int D>
Particles<D> random_particles(int n, const LeesEdwardsBox<D>& box, unsigned seed,
                              double v_scale = 0.1, Dispersion disp = Dispersion::poly) {
  Particles<D> p;
  p.resize(n);
  p.sigma = make_diameters(disp, n);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    Vec<D> r, v;
    for (int d = 0; d < D; ++d) {
      r[d] = u(rng) * box.length(d);
      v[d] = v_scale * g(rng);
    }
    v[0] += box.streaming_velocity(r[1]);
    p.set_position(i, r);
    p.set_velocity(i, v);
  }
  return p;
}

template <int D>
LeesEdwardsBox<D> cubic_box(int n, double phi, double gdot, Dispersion disp = Dispersion::poly) {
  Vec<D> L;
  L.fill(box_side(D, make_diameters(disp, n), phi));
  return LeesEdwardsBox<D>(L, gdot);
}

}  // namespace jamscale::testing
