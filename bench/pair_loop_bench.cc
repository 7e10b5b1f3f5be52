// The pair loop's variants, timed on one live state held fixed (2D poly,
// N = 2000, phi = 0.84, gdot = 1e-4, dt = 0.2, skin 0.3, after 20000 steps of
// shear), so that they alternate in one process and the host's level, which
// moves from minute to minute, cancels. Every variant takes the list's
// interior pairs only (97 % of them; the list gets copied without its pairs
// across a boundary). The scalar loop (sim/core/pair_loop.h) is the
// reference; the layouts tried against it (packed records, a flat owner
// loop, a float distance test) do its arithmetic in its order, so their
// forces equal its forces to the bit. The vector kernel
// (sim/core/simd_pair_loop.h), which production runs use, sums in another
// order and agrees to round-off. The counter `mismatches` counts forces that
// differ (to the bit for the layouts, beyond 1e-13 of the largest for the
// kernel): a variant that differs is not a candidate. docs/benchmarks.md
// holds the readings.
//
// Run: build/bench/pair_loop_bench --benchmark_repetitions=9
//      --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "contact.h"
#include "dispersion.h"
#include "simd_pair_loop.h"
#include "simulation.h"

namespace jamscale {
namespace {

using Linear = Contact<LinearSpring, LinearDashpot>;

struct LiveState {
  Particles<2> p;
  LeesEdwardsBox<2> box;
  Linear law{{1.0}, {1.0}};
  NeighbourList interior;           // the list without its pairs across a boundary
  std::vector<std::uint32_t> owner;  // owner[k]: the i of interior pair k
  std::vector<double> fx_ref, fy_ref;
};

LiveState make_state() {
  const int n = 2000;
  const auto sigma = make_diameters(Dispersion::poly, n);
  Vec<2> L;
  L.fill(box_side(2, sigma, 0.84));
  LeesEdwardsBox<2> box(L, 1e-4);
  Particles<2> p;
  p.resize(n);
  p.sigma = sigma;
  std::uint64_t s = 7;
  const auto u = [&] {  // a small LCG: the state need not be any particular one
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) * 0x1.0p-53;
  };
  for (int i = 0; i < n; ++i) p.set_position(i, {u() * L[0], u() * L[1]});
  Simulation<2, Linear> sim(std::move(p), box, Linear{{1.0}, {1.0}}, 0.2, 0.3, {.threads = 1, .spatial_sort = true});
  sim.relax(5000, 0.2, 0.2, 0.02);
  for (int k = 0; k < 20000; ++k) sim.step();
  LiveState st{sim.particles(), sim.box(), sim.law(), {}, {}, {}, {}};
  st.interior = sim.verlet().list();
  st.interior.across_i.clear();
  st.interior.across_j.clear();
  for (std::size_t i = 0; i < st.interior.rows(); ++i)
    for (std::uint32_t k = st.interior.start[i]; k < st.interior.start[i + 1]; ++k)
      st.owner.push_back(static_cast<std::uint32_t>(i));
  Particles<2> q = st.p;
  compute_forces<false>(q, st.box, st.interior, st.law, nullptr);
  st.fx_ref = q.f[0];
  st.fy_ref = q.f[1];
  return st;
}

const LiveState& state() {
  static const LiveState st = make_state();
  return st;
}

// f += s d, fused where the CPU fuses, as in the scalar loop (pair_loop.h).
__attribute__((always_inline)) inline double add_scaled(double s, double d, double f) {
#if defined(__FMA__) || defined(__ARM_FEATURE_FMA)
  return std::fma(s, d, f);
#else
  return f + s * d;
#endif
}

// The scalar pair body for an interior pair (i, j), written out for D = 2
// in the scalar loop's order of operations (pair_loop.h): adds the force
// on i to (fxi, fyi) and its opposite to (fx[j], fy[j]).
struct Pair2 {
  Linear law;
  __attribute__((always_inline)) void operator()(std::uint32_t j, double dx, double dy, double vdx, double vdy,
                                                  double sij, double& fxi, double& fyi, double* fx,
                                                  double* fy) const {
    double r2 = 0.0;
    r2 += dx * dx;
    r2 += dy * dy;
    if (r2 >= sij * sij) return;
    const double r = std::sqrt(r2);
    const double inv_r = r * (1.0 / r2);
    const double xi = sij - r;
    double v_n = (vdx - 0.0) * dx;
    v_n += vdy * dy;
    v_n *= inv_r;
    const double f_over_r = law(xi, sij, v_n).total() * inv_r;
    fxi = add_scaled(f_over_r, dx, fxi);
    fyi = add_scaled(f_over_r, dy, fyi);
    fx[j] = add_scaled(-f_over_r, dx, fx[j]);
    fy[j] = add_scaled(-f_over_r, dy, fy[j]);
  }
};

long mismatches(const std::vector<double>& fx, const std::vector<double>& fy) {
  const LiveState& st = state();
  long bad = 0;
  for (std::size_t i = 0; i < fx.size(); ++i) bad += (fx[i] != st.fx_ref[i]) + (fy[i] != st.fy_ref[i]);
  return bad;
}

void report(benchmark::State& bm, long bad) {
  const double n = static_cast<double>(state().p.size());
  bm.counters["ns_per_particle"] =
      benchmark::Counter(n * static_cast<double>(bm.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  bm.counters["mismatches"] = static_cast<double>(bad);
}

// The scalar loop (pair_loop.h), plain and measuring: the kernel's twin.
template <bool Measure>
void BM_scalar(benchmark::State& bm) {
  const LiveState& st = state();
  Particles<2> q = st.p;
  ContactSums<2> sums;
  for (auto _ : bm) {
    compute_forces<Measure>(q, st.box, st.interior, st.law, Measure ? &sums : nullptr);
    benchmark::DoNotOptimize(q.f[0].data());
  }
  report(bm, mismatches(q.f[0], q.f[1]));
}

// Array of structures for the pair loop only: x, y, v_x, v_y of each grain in
// one 32-byte record, packed from the arrays at every call (the packing is
// timed too), so that a neighbour's positions and velocities are one cache
// line, not four (its sigma stays in its own array).
void BM_packed_records(benchmark::State& bm) {
  const LiveState& st = state();
  struct alignas(32) Rec {
    double x, y, vx, vy;
  };
  const std::size_t n = st.p.size();
  std::vector<Rec> rec(n);
  std::vector<double> fx(n), fy(n);
  const Pair2 pair{st.law};
  for (auto _ : bm) {
    for (std::size_t i = 0; i < n; ++i) rec[i] = {st.p.x[0][i], st.p.x[1][i], st.p.v[0][i], st.p.v[1][i]};
    std::fill(fx.begin(), fx.end(), 0.0);
    std::fill(fy.begin(), fy.end(), 0.0);
    const std::uint32_t* start = st.interior.start.data();
    const std::uint32_t* nbr = st.interior.nbr.data();
    const double* sigma = st.p.sigma.data();
    for (std::size_t i = 0; i < n; ++i) {
      const Rec ri = rec[i];
      double fxi = 0.0, fyi = 0.0;
      for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) {
        const std::uint32_t j = nbr[k];
        const Rec& rj = rec[j];
        pair(j, ri.x - rj.x, ri.y - rj.y, ri.vx - rj.vx, ri.vy - rj.vy, 0.5 * (sigma[i] + sigma[j]), fxi, fyi,
             fx.data(), fy.data());
      }
      fx[i] += fxi;
      fy[i] += fyi;
    }
    benchmark::DoNotOptimize(fx.data());
  }
  report(bm, mismatches(fx, fy));
}

// One flat loop over the interior pairs, each pair's i from an owner array;
// i's sums are flushed when the owner changes (in the scalar loop's order, so
// the forces are the same to the bit). No inner loop exit to mispredict, but
// a change of owner as often.
void BM_flat_owner(benchmark::State& bm) {
  const LiveState& st = state();
  const std::size_t n = st.p.size(), m = st.owner.size();
  std::vector<double> fx(n), fy(n);
  const Pair2 pair{st.law};
  const double *x = st.p.x[0].data(), *y = st.p.x[1].data();
  const double *vx = st.p.v[0].data(), *vy = st.p.v[1].data(), *sigma = st.p.sigma.data();
  for (auto _ : bm) {
    std::fill(fx.begin(), fx.end(), 0.0);
    std::fill(fy.begin(), fy.end(), 0.0);
    const std::uint32_t* nbr = st.interior.nbr.data();
    const std::uint32_t* owner = st.owner.data();
    std::uint32_t i = m ? owner[0] : 0;
    double fxi = 0.0, fyi = 0.0;
    for (std::size_t k = 0; k < m; ++k) {
      if (owner[k] != i) {
        fx[i] += fxi;
        fy[i] += fyi;
        fxi = fyi = 0.0;
        i = owner[k];
      }
      const std::uint32_t j = nbr[k];
      pair(j, x[i] - x[j], y[i] - y[j], vx[i] - vx[j], vy[i] - vy[j], 0.5 * (sigma[i] + sigma[j]), fxi, fyi,
           fx.data(), fy.data());
    }
    if (m) {
      fx[i] += fxi;
      fy[i] += fyi;
    }
    benchmark::DoNotOptimize(fx.data());
  }
  report(bm, mismatches(fx, fy));
}

// Single precision for the distance test only: float copies of x and y (made
// at every call, timed), a test widened by a relative 1e-4 in r^2 (5e-5 in r,
// 3.5e-5 for the smallest pairs, against float errors of r below 6e-6 at
// these coordinates, |x| < 40), then the scalar pair body in double, so
// the contacts and forces are the same (`mismatches` checks it here).
void BM_float_test(benchmark::State& bm) {
  const LiveState& st = state();
  const std::size_t n = st.p.size();
  std::vector<float> xf(n), yf(n);
  std::vector<double> fx(n), fy(n);
  const Pair2 pair{st.law};
  const double *x = st.p.x[0].data(), *y = st.p.x[1].data();
  const double *vx = st.p.v[0].data(), *vy = st.p.v[1].data(), *sigma = st.p.sigma.data();
  for (auto _ : bm) {
    for (std::size_t i = 0; i < n; ++i) {
      xf[i] = static_cast<float>(x[i]);
      yf[i] = static_cast<float>(y[i]);
    }
    std::fill(fx.begin(), fx.end(), 0.0);
    std::fill(fy.begin(), fy.end(), 0.0);
    const std::uint32_t* start = st.interior.start.data();
    const std::uint32_t* nbr = st.interior.nbr.data();
    for (std::size_t i = 0; i < n; ++i) {
      const float xif = xf[i], yif = yf[i];
      double fxi = 0.0, fyi = 0.0;
      for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) {
        const std::uint32_t j = nbr[k];
        const float dxf = xif - xf[j], dyf = yif - yf[j];
        const float sf = 0.5f * static_cast<float>(sigma[i] + sigma[j]);
        if (dxf * dxf + dyf * dyf >= sf * sf * 1.0001f) continue;
        pair(j, x[i] - x[j], y[i] - y[j], vx[i] - vx[j], vy[i] - vy[j], 0.5 * (sigma[i] + sigma[j]), fxi, fyi,
             fx.data(), fy.data());
      }
      fx[i] += fxi;
      fy[i] += fyi;
    }
    benchmark::DoNotOptimize(fx.data());
  }
  report(bm, mismatches(fx, fy));
}

// The vector kernel (sim/core/simd_pair_loop.h) that production runs use, on
// the same pairs: its forces agree with the scalar loop's to round-off, not
// to the bit (other order of the sums), so `mismatches` counts forces that
// differ by more than 1e-13 of the largest. ContactsOnly: a bound, not a
// variant: the kernel on the interior pairs in contact only (the list
// filtered with no skin), the same forces (a pair out of contact adds zero);
// what a kernel that listed no pair out of contact would save
// (docs/benchmarks.md, fourteenth session).
template <bool Measure, bool ContactsOnly = false>
void BM_simd_kernel(benchmark::State& bm) {
  const LiveState& st = state();
  const NeighbourList pairs = ContactsOnly ? filter_list(st.interior, st.p, st.box, 0.0) : st.interior;
  Particles<2> q = st.p;
  ContactSums<2> sums;
  SimdPairLoop<2> simd;
  simd.prepare(pairs, q);
  for (auto _ : bm) {
    simd.template compute<Measure>(q, st.box, pairs, st.law, Measure ? &sums : nullptr);
    benchmark::DoNotOptimize(q.f[0].data());
  }
  double fmax = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i) fmax = std::max({fmax, std::abs(st.fx_ref[i]), std::abs(st.fy_ref[i])});
  long bad = 0;
  for (std::size_t i = 0; i < q.size(); ++i)
    bad += (std::abs(q.f[0][i] - st.fx_ref[i]) > 1e-13 * fmax) + (std::abs(q.f[1][i] - st.fy_ref[i]) > 1e-13 * fmax);
  report(bm, bad);
  bm.counters["pairs_per_particle"] = static_cast<double>(pairs.pairs()) / static_cast<double>(q.size());
}

// What the kernel's prepare() costs (once per list made anew: at this rate
// about every 30 steps, for the inner list's filterings), in the same units
// as a pass: ns per particle (the time per call divided by N), on the
// interior pairs as the other variants.
void BM_simd_prepare(benchmark::State& bm) {
  const LiveState& st = state();
  SimdPairLoop<2> simd;
  for (auto _ : bm) {
    simd.prepare(st.interior, st.p);
    benchmark::ClobberMemory();
  }
  report(bm, 0);
}

BENCHMARK(BM_scalar<false>)->Name("scalar_plain");
BENCHMARK(BM_scalar<true>)->Name("scalar_measuring");
BENCHMARK(BM_packed_records)->Name("packed_records");
BENCHMARK(BM_flat_owner)->Name("flat_owner");
BENCHMARK(BM_float_test)->Name("float_test");
BENCHMARK(BM_simd_kernel<false>)->Name("simd_kernel_plain");
BENCHMARK(BM_simd_kernel<true>)->Name("simd_kernel_measuring");
BENCHMARK(BM_simd_kernel<false, true>)->Name("simd_kernel_contacts_only");
BENCHMARK(BM_simd_prepare)->Name("simd_prepare");

}  // namespace
}  // namespace jamscale

BENCHMARK_MAIN();
