// Particle state in structure-of-arrays form (STYLE.md, 6): the pair loop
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
  // Reorders: new particle k is old particle order[k] (a permutation).
  void permute(const std::vector<std::uint32_t>& order) {
    std::vector<double> tmp(order.size());
    auto apply = [&](std::vector<double>& a) {
      for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = a[order[k]];
      a.swap(tmp);
    };
    for (int d = 0; d < D; ++d) {
      apply(x[d]);
      apply(v[d]);
      apply(f[d]);
    }
    apply(sigma);
  }
  void set_velocity(std::size_t i, const Vec<D>& u) {
    for (int d = 0; d < D; ++d) v[d][i] = u[d];
  }
};

}  // namespace jamscale
