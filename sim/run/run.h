// One state point (phi, gdot): set up, soft start, shear, measure, analyse.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "contact.h"
#include "dispersion.h"
#include "pair_correlation.h"
#include "series_blocks.h"
#include "state.h"
#include "statistics.h"

namespace jamscale {

struct RunParams {
  int dim = 2;
  Dispersion dispersion = Dispersion::poly;
  LawParams law;
  double phi = 0.84;
  double gdot = 1e-3;
  int n = 500;
  double dt = 0.2;
  double strain = 10.0;          // total strain; the cap when target_error > 0
  double discard_strain = 1.0;   // at least this much strain is discarded
  double target_error = 0.0;     // relative standard error to stop at (0: off)
  std::string target_observable = "S";
  std::uint64_t seed = 1;
  int sample_every = 0;          // steps between measurements; 0: auto from gdot (cadence.h)
  double skin = 0.3;             // Verlet skin, units of sigma_0
  // How, not what: not part of a scene, same physics to round-off.
  int threads = 1;               // OpenMP threads per state point
  // The vector pair kernel where it serves (sim/core/simd_pair_loop.h); off:
  // its slow twin, the scalar loop (jamscale bench --scalar-pairs). Not in a
  // scene or a point file: the same physics to round-off.
  bool simd = true;
  // Rows of the stored series at most; beyond, rows are means of 2, 4, ...
  // measurements (series_blocks.h). Not in a scene: storage, not physics.
  std::size_t series_rows = kDefaultSeriesRows;
  // g(r), Eq. (barg:def), in steady state (after discard_strain): off when
  // gr_r_max = 0. It costs (a neighbour search out to r_max), so it is taken
  // only every gr_every measurements. Checkpointed with the run.
  double gr_r_max = 0.0;
  // The range where g(r) is asked for (a scene's [structure], simulate
  // --structure) without one: the first three shells.
  static constexpr double gr_r_max_when_on = 2.5;
  double gr_dr = 0.01;
  double gr_r_min = 0.0;  // bins from here on (sim/run/pair_correlation.h)
  int gr_every = 10;
};

struct RunResult {
  Estimate T, S, P, omega, Z;
  Estimate S_contact, S_kinetic, P_contact, P_kinetic;
  double strain = 0;            // total strain run
  long steps = 0;
  double discarded_strain = 0;  // transient actually discarded
  long samples_used = 0;
  double wall_seconds = 0;
  double production_wall_seconds = 0;
  double particle_steps_per_second = 0;  // over the steps after the transient
  long list_builds = 0;
  int relax_iterations = 0;
  double box_side = 0;
  double number_density = 0;
  bool target_reached = false;
  std::vector<SeriesRow> series;
  long series_block = 1;        // measurements per row of series
  int sample_every = 0;         // steps between measurements, as run (cadence.h resolves 0)
  // The shortest statistical inefficiency of T, S and P in steps (twice the
  // integrated correlation time): a run should measure many times within it.
  double correlation_steps = 0;
  std::optional<PairCorrelationResult> pair_correlation;  // with RunParams::gr_r_max > 0
};

// Progress: strain done, strain planned (the cap for target-error runs).
using Progress = std::function<void(double strain_done, double strain_planned)>;

RunResult run_state_point(const RunParams& params, const Progress& progress = {});

// Everything needed to continue a run bit for bit (positions, velocities,
// the neighbour list's reference state, time, the series so far). The random
// generator is used only to place the grains at the start, so no generator
// state is needed after it.
struct PointCheckpoint {
  // The sheared system, of the point's dimension.
  std::variant<SimulationState<2>, SimulationState<3>, SimulationState<4>> simulation;
  // g(r) so far, where the point takes it (RunParams::gr_r_max > 0).
  std::optional<PairCorrelationState> pair_correlation;
  int relax_iterations = 0;
  double wall_seconds = 0;  // spent before the checkpoint
  SeriesBlocks::State series;
  bool target_reached = false;
  bool finished = false;
  int dim() const { return static_cast<int>(simulation.index()) + 2; }
};

// One state point that can be advanced in slices, checkpointed and resumed.
class PointRun {
 public:
  virtual ~PointRun() = default;
  // Random start at the requested phi and soft start.
  static std::unique_ptr<PointRun> start(const RunParams& params);
  // From a checkpoint (nullptr: a fresh start).
  static std::unique_ptr<PointRun> resume(const RunParams& params, const PointCheckpoint* from);
  // Advances at most max_steps; true once the run is finished (strain or
  // target error reached). The result does not depend on how it is sliced.
  virtual bool advance(long max_steps, const Progress& progress = {}) = 0;
  virtual bool finished() const = 0;
  virtual double strain() const = 0;
  virtual long steps() const = 0;
  virtual long steps_planned() const = 0;
  virtual PointCheckpoint checkpoint() const = 0;
  virtual RunResult result() const = 0;
};

// omega = gdot S / (n T), Eq. (omega), with the error of the ratio from the
// blocked series of its linearisation omega (S_i / S - T_i / T + 1).
Estimate omega_estimate(double gdot, double number_density, const std::vector<double>& S,
                        const std::vector<double>& T, const Estimate& S_mean, const Estimate& T_mean);

}  // namespace jamscale

namespace jamscale {

// Speed of the production loop in steady state: soft start, warm_strain of
// shear, then timed_steps steps (measuring every sample_every and taking g(r)
// every gr_every measurements, as a run does).
struct Throughput {
  double ns_per_particle_step = 0;  // median over chunks of the timed steps
  double ns_best = 0;               // fastest chunk
  double ns_mean = 0;               // total time / (steps N)
  long steps = 0;
  double seconds = 0;
  double mean_pairs_per_particle = 0;  // listed pairs / N
  long list_builds = 0;                // during the timed steps
};
Throughput measure_throughput(const RunParams& params, double warm_strain, long timed_steps);

// What a user pays for a state point: CPU seconds per unit strain of the
// production loop (one thread, the point's own cadence and list settings),
// and the share of each part of the step. Soft start, warm_steps steps of
// shear, then timed_steps steps with each part clocked (StepParts).
struct StrainCost {
  double cpu_seconds_per_strain = 0;
  double ns_per_particle_step = 0;
  int sample_every = 0;
  long steps = 0, list_builds = 0;
  // Fractions of the clocked parts' time.
  double lists = 0, forces = 0, measured_forces = 0, measure = 0, update = 0;
  double clocked = 0;  // the parts' total over the timed steps' wall time (just below 1)
  bool update_in_pair_loop = false;  // forces holds the plain steps' kick and drift (Simulation::update_in_pair_loop)
};
StrainCost measure_strain_cost(const RunParams& params, long warm_steps, long timed_steps);

}  // namespace jamscale
