// Particle state in structure-of-arrays form: the pair loop
// streams x[d][i] and v[d][i] and touches nothing else.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "box.h"

namespace jamscale {

template <int D>
struct Particles {
  std::array<std::vector<double>, D> x;  // positions (not always wrapped)
  std::array<std::vector<double>, D> v;  // lab-frame velocities
  std::array<std::vector<double>, D> f;  // forces of the last evaluation
  std::vector<double> sigma;             // diameters
  double mass = 1.0;                     // m, identical for all grains

  std::size_t size() const { return sigma.size(); }
  void resize(std::size_t n) {
    for (int d = 0; d < D; ++d) {
      x[d].assign(n, 0.0);
      v[d].assign(n, 0.0);
      f[d].assign(n, 0.0);
    }
    sigma.assign(n, 1.0);
  }
  Vec<D> position(std::size_t i) const {
    Vec<D> r;
    for (int d = 0; d < D; ++d) r[d] = x[d][i];
    return r;
  }
  Vec<D> velocity(std::size_t i) const {
    Vec<D> u;
    for (int d = 0; d < D; ++d) u[d] = v[d][i];
    return u;
  }
  void set_position(std::size_t i, const Vec<D>& r) {
    for (int d = 0; d < D; ++d) x[d][i] = r[d];
  }
  // Reorders: new particle k is old particle order[k] (a permutation), the
  // 3 D + 1 arrays shared out among `threads` threads.
  void permute(const std::vector<std::uint32_t>& order, int threads = 1) {
    std::array<std::vector<double>*, 3 * D + 1> arrays;
    for (int d = 0; d < D; ++d) {
      arrays[3 * d] = &x[d];
      arrays[3 * d + 1] = &v[d];
      arrays[3 * d + 2] = &f[d];
    }
    arrays[3 * D] = &sigma;
#pragma omp parallel for num_threads(threads) schedule(static, 1) if (threads > 1)
    for (int a = 0; a < 3 * D + 1; ++a) {
      std::vector<double> tmp(order.size());
      for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = (*arrays[a])[order[k]];
      arrays[a]->swap(tmp);
    }
  }
  void set_velocity(std::size_t i, const Vec<D>& u) {
    for (int d = 0; d < D; ++d) v[d][i] = u[d];
  }
};

}  // namespace jamscale
