// What a checkpoint keeps of a sheared system (Simulation<D, Law>::state()):
// enough to continue bit for bit. Plain data, so that the run layer can hold
// it and the file layer write it without knowing the law.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "particles.h"

namespace jamscale {

// The two-level Verlet list's reference state (neighbour_list.h): the
// positions and time of the last filtering of the inner list and of the last
// cell build; the lists themselves are rebuilt from them.
template <int D>
struct VerletListState {
  std::array<std::vector<double>, D> x0;        // at the last inner filtering
  double time0 = 0.0;
  // At the last cell build (wrapped). Empty in checkpoints from before the
  // two-level list, which had one list, built at x0 and time0.
  std::array<std::vector<double>, D> outer_x0;
  double outer_time0 = 0.0;
  long builds = 0;                               // cell builds
};

template <int D>
struct SimulationState {
  Particles<D> particles;
  double time = 0.0;
  long steps = 0;
  VerletListState<D> list;

  // Whether every array holds n grains (outer_x0 may be empty).
  bool holds(std::size_t n) const {
    if (particles.sigma.size() != n) return false;
    const bool outer = !list.outer_x0[0].empty();
    for (int d = 0; d < D; ++d)
      if (particles.x[d].size() != n || particles.v[d].size() != n || particles.f[d].size() != n ||
          list.x0[d].size() != n ||
          (outer ? list.outer_x0[d].size() != n : !list.outer_x0[d].empty()))
        return false;
    return true;
  }
};

}  // namespace jamscale
