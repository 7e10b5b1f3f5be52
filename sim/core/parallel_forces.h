// The pair loop on several threads (OpenMP), the fast twin of
// compute_forces (pair_loop.h) and held to it by tests/parallel_forces_test.cc.
//
// The half list is cut into contiguous slices of i with equal numbers of
// listed interior pairs; the pairs across a boundary go with their i. Thread t
// runs the one generic loop on its slice into arrays of its own: thread 0
// into p.f, the others into private buffers that are non-zero only from their
// slice's first i on (every listed j exceeds i).
// The buffers are then added into p.f in thread order, each thread adding a
// share of the particles. No atomics, no races, and for a given thread count
// the result does not depend on scheduling (it differs from the serial loop
// only by the order of the additions: round-off).
#pragma once

#include <omp.h>

#include <algorithm>
#include <array>
#include <vector>

#include "pair_loop.h"

namespace jamscale {

template <int D>
class ParallelForces {
 public:
  explicit ParallelForces(int threads) : threads_(std::max(1, threads)) {}
  int threads() const { return threads_; }

  // Same contract as compute_forces.
  template <bool Measure, class Law>
  void compute(Particles<D>& p, const LeesEdwardsBox<D>& box, const NeighbourList& nl, const Law& law,
               ContactSums<D>* sums) {
    const int T = threads_;
    const std::size_t n = p.size();
    split(nl, n);
    buffers_.resize(T - 1);
    for (auto& b : buffers_)
      for (int d = 0; d < D; ++d) b[d].resize(n);
    partial_.assign(T, ContactSums<D>{});

#pragma omp parallel num_threads(T)
    {
      const int t = omp_get_thread_num();
      const std::size_t lo = bounds_[t];
      std::array<double*, D> f;
      for (int d = 0; d < D; ++d) {  // lo = 0 for thread 0: all of p.f
        f[d] = t == 0 ? p.f[d].data() : buffers_[t - 1][d].data();
        std::fill(f[d] + lo, f[d] + n, 0.0);
      }
      // Sums on this thread's stack, copied out once: the loop adds to them at
      // every contact, and neighbours in partial_ share cache lines, which
      // made a measuring step cost 4.4 plain ones on two threads.
      ContactSums<D> sums_here;
      accumulate_forces<Measure>(p, box, nl, law, lo, bounds_[t + 1], f, &sums_here);
      partial_[t] = sums_here;
#pragma omp barrier
      // Thread t adds particles [n t / T, n (t+1) / T) of every buffer.
      const std::size_t a = n * t / T, b = n * (t + 1) / T;
      for (int u = 1; u < T; ++u) {
        const std::size_t from = std::max(a, bounds_[u]);
        for (int d = 0; d < D; ++d) {
          double* out = p.f[d].data();
          const double* in = buffers_[u - 1][d].data();
          for (std::size_t i = from; i < b; ++i) out[i] += in[i];
        }
      }
    }
    if constexpr (Measure)
      for (int t = 0; t < T; ++t) merge(*sums, partial_[t]);
  }

 private:
  // bounds_[t] = first i of slice t: slices hold equal numbers of pairs.
  void split(const NeighbourList& nl, std::size_t n) {
    bounds_.assign(threads_ + 1, n);
    bounds_[0] = 0;
    const std::size_t pairs = nl.nbr.size();  // interior pairs: nearly all
    for (int t = 1; t < threads_; ++t) {
      const auto target = static_cast<std::uint32_t>(pairs * t / threads_);
      const auto it = std::lower_bound(nl.start.begin(), nl.start.begin() + n, target);
      bounds_[t] = std::max(bounds_[t - 1], static_cast<std::size_t>(it - nl.start.begin()));
    }
  }

  int threads_;
  std::vector<std::size_t> bounds_;
  std::vector<std::array<std::vector<double>, D>> buffers_;
  std::vector<ContactSums<D>> partial_;
};

}  // namespace jamscale
