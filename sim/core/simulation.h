// One sheared system advanced by the leap-frog (integrator of Sec. III A).
//
// Leap-frog with the dashpot on the half-step velocity: velocities are kept at
// half steps, v(t - dt/2); the force F(t) is evaluated from x(t) and, for the
// viscous part, v(t - dt/2); then
//   v(t + dt/2) = v(t - dt/2) + F(t) dt / m,   x(t + dt) = x(t) + v(t + dt/2) dt.
// The dashpot thus lags by half a step, as in velocity-Verlet codes such as
// LAMMPS's gran/hooke. docs/model.md gives the realised restitution. Observables
// use the on-step velocity v(t) = v(t - dt/2) + F(t) dt / (2m).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "blow_up.h"
#include "box.h"
#include "contact.h"
#include "neighbour_list.h"
#include "observables.h"
#include "pair_loop.h"
#include "parallel_forces.h"
#include "particles.h"
#include "simd_pair_loop.h"
#include "state.h"
#include "update.h"

namespace jamscale {

// How a Simulation runs, not what it simulates: the physics is the same to
// round-off for every choice (tests/parallel_forces_test.cc).
struct SimOptions {
  int threads = 1;            // OpenMP threads for the pair loop and the update
  bool spatial_sort = false;  // reorder the particles in space at list builds
  bool time_parts = false;    // clock each part of the step (StepParts; jamscale bench)
  // The vector pair kernel (simd_pair_loop.h), on `threads` threads, where it
  // serves: a law it takes. Off: the scalar loop, its twin (the same physics
  // to round-off), threaded by ParallelForces.
  bool simd = true;
};

// Wall seconds spent in each part of the step, with SimOptions::time_parts
// (two clock reads a part: about 0.1 us a step).
struct StepParts {
  double lists = 0;            // cell builds and inner-list filterings
  double forces = 0;           // the pair loop of plain steps (with their kick and drift where the kernel fuses them: SimdPairLoop::kFusedUpdate)
  double measured_forces = 0;  // the pair loop of measuring steps (with the contact sums)
  double measure = 0;          // the kinetic sums and checks of measuring steps
  double update = 0;           // kick, drift and the rebuild test, where a pass of their own
  long steps = 0, measured_steps = 0;
  double total() const { return lists + forces + measured_forces + measure + update; }
};

// The inner skin of the two-level list (neighbour_list.h): a sixth of the
// skin, which in 2D at N = 2000 near phi_J cut the listed pairs from 2.9 to
// 2.3 per grain. The inner list is filtered afresh each time the grains have
// moved about inner_skin / 2; where the shear alone would use that up in
// fewer than 20 steps, the filtering would cost more than it saves, and the
// list stays one level.
inline double inner_skin_for(double skin, double gdot, double dt, double sigma_max) {
  const double inner = skin / 6.0;
  return std::abs(gdot) * dt * sigma_max * 20.0 > inner ? skin : inner;
}

template <int D, class Law>
class Simulation {
 public:
  Simulation(Particles<D> particles, LeesEdwardsBox<D> box, Law law, double dt, double skin,
             SimOptions options = {})
      : p_(std::move(particles)), box_(box), law_(law), dt_(dt),
        list_(skin, inner_skin(skin), options.threads), options_(options), parallel_(options.threads) {
    sigma_min_ = p_.size() ? *std::min_element(p_.sigma.begin(), p_.sigma.end()) : 1.0;
  }

  const Particles<D>& particles() const { return p_; }
  // The caller may move the grains or change their diameters: the vector
  // kernel takes them afresh at the next step (read through a const
  // Simulation where that is not meant: std::as_const).
  Particles<D>& particles() {
    simd_version_ = -1;
    simd_.records_stale();
    return p_;
  }
  const LeesEdwardsBox<D>& box() const { return box_; }
  const Law& law() const { return law_; }
  const VerletList<D>& verlet() const { return list_; }
  double dt() const { return dt_; }
  double time() const { return time_; }
  double strain() const { return box_.gdot() * time_; }
  long steps() const { return steps_; }
  const ContactSums<D>& last_contact_sums() const { return csum_; }
  const StepParts& parts() const { return parts_; }
  // Whether a plain step's kick and drift are done in the vector kernel's
  // pass 2 (SimdPairLoop::kFusedUpdate), so that parts().forces holds them.
  bool update_in_pair_loop() const { return uses_simd() && SimdPairLoop<D>::kFusedUpdate; }
  void reset_parts() { parts_ = {}; }

  // One step without measurement.
  void step() { advance<false>(nullptr); }
  // One step that measures at the current time t (before advancing).
  Sample step_measured() {
    Sample s;
    advance<true>(&s);
    return s;
  }

  // Soft start: steepest descent on the elastic energy (no dashpot, no
  // motion of the boundary) until no overlap exceeds max_ratio of the smaller
  // diameter, so that random positions at the requested phi cannot blow up
  // the first steps. The state measured later does not depend on this: the
  // transient is discarded.
  int relax(int max_iterations, double max_ratio, double step_per_stiffness, double max_move) {
    using Elastic = typename Law::elastic_type;
    const Contact<Elastic, NoDashpot> elastic_only{law_.elastic, {}};
    const std::size_t n = p_.size();
    int it = 0;
    for (; it < max_iterations; ++it) {
      if (list_.needs_rebuild(p_, box_, time_)) rebuild();
      ContactSums<D> sums;
      compute_forces<true>(p_, box_, list_.list(), elastic_only, &sums);
      if (sums.worst_overlap_ratio <= max_ratio) break;
      for (std::size_t i = 0; i < n; ++i) {
        double f2 = 0.0;
        for (int d = 0; d < D; ++d) f2 += p_.f[d][i] * p_.f[d][i];
        double scale = step_per_stiffness;
        const double move = scale * std::sqrt(f2);
        if (move > max_move) scale *= max_move / move;
        for (int d = 0; d < D; ++d) p_.x[d][i] += scale * p_.f[d][i];
      }
    }
    simd_.records_stale();
    due_known_ = false;
    // Velocities back on the shear profile at the relaxed positions.
    for (std::size_t i = 0; i < n; ++i) {
      for (int d = 0; d < D; ++d) p_.v[d][i] = 0.0;
      p_.v[0][i] = box_.streaming_velocity(p_.x[1][i]);
    }
    return it;
  }

  // Everything a checkpoint holds; restore() continues bit for bit.
  using State = SimulationState<D>;
  State state() const { return {p_, time_, steps_, list_.state()}; }
  void restore(const State& s) {
    p_ = s.particles;
    time_ = s.time;
    steps_ = s.steps;
    box_.set_time(time_);
    list_.restore(s.list, p_, box_);
    simd_.records_stale();
    due_known_ = false;
  }

 private:
  double inner_skin(double skin) const {
    if (p_.size() == 0) return skin;
    return inner_skin_for(skin, box_.gdot(), dt_, *std::max_element(p_.sigma.begin(), p_.sigma.end()));
  }

  // Whether the vector kernel gives the forces: it serves the law and is on.
  bool uses_simd() const { return SimdLaw<Law> && options_.simd; }

  // The vector kernel takes the list afresh after each build or filtering.
  void prepare_simd() {
    if (simd_version_ != list_.version()) {
      simd_.prepare(list_.list(), p_);
      simd_version_ = list_.version();
    }
  }

  // The forces by the vector kernel, where uses_simd().
  template <bool Measure>
  bool simd_forces() {
    if constexpr (SimdLaw<Law>) {
      if (!uses_simd()) return false;
      prepare_simd();
      simd_.template compute<Measure>(p_, box_, list_.list(), law_, &csum_, parallel_.threads());
      return true;
    } else {
      return false;
    }
  }

  // A plain step's forces, kick and drift in one by the vector kernel, where
  // uses_simd() and the kernel fuses them: *displaced gets the rebuild
  // test's count.
  bool simd_plain_step(const KickDrift<D>& kd, long* displaced) {
    if constexpr (SimdLaw<Law> && SimdPairLoop<D>::kFusedUpdate) {
      if (!update_in_pair_loop()) return false;
      prepare_simd();
      *displaced = simd_.advance(p_, box_, list_.list(), law_, kd, parallel_.threads());
      return true;
    } else {
      return false;
    }
  }

  void rebuild() {
    const std::size_t n = p_.size();
    for (int d = 0; d < D; ++d)
      for (std::size_t i = 0; i < n; ++i)
        if (!std::isfinite(p_.x[d][i]) || !std::isfinite(p_.v[d][i]))
          fail("a position or velocity is not finite", i, i);
    list_.renew(p_, box_, time_, options_.spatial_sort);
    simd_.records_stale();  // a build wraps and may reorder the grains
    rebuild_due_ = list_.rebuild_u2(box_, time_) < 0.0;
    due_known_ = true;
  }

  [[noreturn]] void fail(const std::string& what, std::size_t i, std::size_t j) const {
    std::ostringstream os;
    os << "simulation blew up at step " << steps_ << " (t = " << time_ << "): " << what
       << " (particles " << i << ", " << j << "); try a smaller --dt";
    throw BlowUp(os.str());
  }

  // The blow-up checks of a measuring step, in one place: an overlap beyond
  // the smaller diameter, T, S or P not finite, or a grain crossing a quarter
  // of the smallest diameter in one step relative to the flow, which means
  // the contacts are no longer resolved: the energy is exploding (stiff laws)
  // even if no overlap is large yet.
  void check_measured(const Sample& s, const KineticSlice<D>& k) const {
    if (csum_.worst_overlap_ratio >= 1.0) {
      std::ostringstream os;
      os << "overlap " << csum_.worst_overlap_ratio << " of the smaller diameter";
      fail(os.str(), csum_.worst_i, csum_.worst_j);
    }
    if (!std::isfinite(s.T) || !std::isfinite(s.P) || !std::isfinite(s.S)) fail("T, S or P is not finite", 0, 0);
    const double jump = std::sqrt(k.peculiar2_max) * dt_;
    if (jump > 0.25 * sigma_min_) {
      std::ostringstream os;
      os << "a grain moves " << jump << " sigma_0 per step relative to the flow";
      fail(os.str(), k.fastest, k.fastest);
    }
  }

  // Adds the time since the last lap to a part (only with time_parts).
  class Laps {
   public:
    explicit Laps(bool on) : on_(on) {
      if (on_) t_ = std::chrono::steady_clock::now();
    }
    void lap(double& part) {
      if (!on_) return;
      const auto now = std::chrono::steady_clock::now();
      part += std::chrono::duration<double>(now - t_).count();
      t_ = now;
    }

   private:
    bool on_;
    std::chrono::steady_clock::time_point t_;
  };

  template <bool Measure>
  void advance(Sample* out) {
    Laps laps(options_.time_parts);
    const bool due = due_known_ ? rebuild_due_ : list_.needs_rebuild(p_, box_, time_);
    if (due) rebuild();
    laps.lap(parts_.lists);
    const double t_new = time_ + dt_;
    const KickDrift<D> kd{dt_ / p_.mass, dt_, list_.dgamma(box_, t_new), list_.rebuild_u2(box_, t_new),
                          &list_.state().x0};
    long displaced = 0;
    if (!Measure && simd_plain_step(kd, &displaced))
      laps.lap(parts_.forces);  // the kick and drift are in the kernel's pass 2
    else
      displaced = forces_measure_update<Measure>(out, kd, laps);
    rebuild_due_ = displaced > 0;
    due_known_ = true;
    time_ = t_new;
    ++steps_;
    box_.set_time(time_);
    laps.lap(parts_.update);
    ++parts_.steps;
  }

  // A step's forces, its measurement at the current time (with Measure) and
  // its kick and drift, each a pass of its own; returns the rebuild test's
  // count.
  template <bool Measure>
  long forces_measure_update(Sample* out, const KickDrift<D>& kd, Laps& laps) {
    if constexpr (Measure) csum_ = ContactSums<D>{};
    if (!simd_forces<Measure>()) {
      if (parallel_.threads() > 1)
        parallel_.template compute<Measure>(p_, box_, list_.list(), law_, &csum_);
      else
        compute_forces<Measure>(p_, box_, list_.list(), law_, &csum_);
    }
    laps.lap(Measure ? parts_.measured_forces : parts_.forces);

    const std::size_t n = p_.size();
    const int T = parallel_.threads();
    if constexpr (Measure) {
      // The kinetic sums over slices of the particles (one per thread),
      // joined in slice order: the same for a given thread count.
      std::vector<KineticSlice<D>> slices(T);
#pragma omp parallel for num_threads(T) schedule(static, 1) if (T > 1)
      for (int t = 0; t < T; ++t) slices[t] = kinetic_sums(p_, box_, kd.h, n * t / T, n * (t + 1) / T);
      KineticSlice<D> all = slices[0];
      for (int t = 1; t < T; ++t) all.join(slices[t]);
      *out = make_sample(csum_, all.sums, n, box_.volume());
      check_measured(*out, all);
      laps.lap(parts_.measure);
      ++parts_.measured_steps;
    }
    // Kick and drift, then the rebuild test of the next step (update.h): one
    // fused pass that also writes the vector kernel's records where the
    // kernel runs, else plain loops over the arrays slice by slice (one slice
    // per thread), which GCC vectorises.
    long displaced = 0;
    u2_.resize(n);
    const bool fused = uses_simd();
    const auto slice = [&](std::size_t lo, std::size_t hi) {
      return fused ? kick_drift_fused(p_, lo, hi, kd, simd_) : kick_drift_reference(p_, lo, hi, kd, list_, u2_.data());
    };
    if (T > 1) {  // (one thread: no OpenMP region at every step)
#pragma omp parallel for num_threads(T) schedule(static, 1) reduction(+ : displaced)
      for (int t = 0; t < T; ++t) displaced += slice(n * t / T, n * (t + 1) / T);
    } else {
      displaced = slice(0, n);
    }
    if (fused) simd_.records_written();
    return displaced;
  }

  Particles<D> p_;
  LeesEdwardsBox<D> box_;
  Law law_;
  double dt_;
  VerletList<D> list_;
  SimOptions options_;
  ParallelForces<D> parallel_;
  SimdPairLoop<D> simd_;
  long simd_version_ = -1;  // the list version simd_ took
  bool rebuild_due_ = false;  // the rebuild test at the current positions, if known
  bool due_known_ = false;
  std::vector<double> u2_;    // scratch for the rebuild test
  ContactSums<D> csum_;
  StepParts parts_;
  double sigma_min_ = 1.0;
  double time_ = 0.0;
  long steps_ = 0;
};

}  // namespace jamscale
