#include "run.h"

#include <utility>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "cadence.h"
#include "simulation.h"
#include "stability.h"

namespace jamscale {

Estimate omega_estimate(double gdot, double number_density, const std::vector<double>& S,
                        const std::vector<double>& T, const Estimate& S_mean, const Estimate& T_mean) {
  const double omega = gdot * S_mean.value / (number_density * T_mean.value);
  std::vector<double> lin(S.size());
  for (std::size_t i = 0; i < S.size(); ++i)
    lin[i] = omega * (S[i] / S_mean.value - T[i] / T_mean.value + 1.0);
  Estimate e = blocking_mean(lin);
  e.value = omega;
  return e;
}

namespace {

// Production runs reorder the particles in space (cache locality).
SimOptions production_options(const RunParams& p) {
  SimOptions o;
  o.threads = p.threads;
  o.spatial_sort = true;
  o.simd = p.simd;
  return o;
}

// The point's system before the soft start: N grains of the point's sizes at
// uniform random positions (seeded by p.seed) in the cubic box of packing
// fraction phi, at rest.
template <int D, class Law>
Simulation<D, Law> random_start(const RunParams& p, const Law& law, SimOptions opt) {
  Particles<D> parts;
  parts.resize(p.n);
  parts.sigma = make_diameters(p.dispersion, p.n);
  Vec<D> L;
  L.fill(box_side(D, parts.sigma, p.phi));
  const LeesEdwardsBox<D> box(L, p.gdot);
  std::mt19937_64 rng(p.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < p.n; ++i) {
    Vec<D> r;
    for (int d = 0; d < D; ++d) r[d] = u(rng) * box.length(d);
    parts.set_position(i, r);
  }
  return Simulation<D, Law>(std::move(parts), box, law, p.dt, p.skin, opt);
}

// The soft start of every run (Simulation::relax): steepest descent until no
// overlap exceeds the law's soft_start_overlap() (contact.h), at most 20000
// iterations, each moving a grain by 0.2 / (reference stiffness) times its
// force but never more than 0.02 of the smallest diameter. Returns the
// iterations taken.
template <int D, class Law>
int soft_start(Simulation<D, Law>& sim) {
  const auto& sigma = sim.particles().sigma;
  const double sigma_min = *std::min_element(sigma.begin(), sigma.end());
  const auto& elastic = sim.law().elastic;
  return sim.relax(20000, elastic.soft_start_overlap(), 0.2 / elastic.reference_stiffness(), 0.02 * sigma_min);
}

std::size_t steady_start(const std::vector<SeriesRow>& rows, double discard_strain) {
  std::size_t min_start = 0;
  while (min_start < rows.size() && rows[min_start].strain < discard_strain) ++min_start;
  std::vector<double> s;
  std::size_t start = min_start;
  for (auto field : {&SeriesRow::S, &SeriesRow::P, &SeriesRow::T}) {
    s.resize(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) s[i] = rows[i].*field;
    start = std::max(start, detect_transient(s, min_start));
  }
  return start;
}

std::vector<double> column(const std::vector<SeriesRow>& rows, std::size_t first, double SeriesRow::*field) {
  std::vector<double> c;
  c.reserve(rows.size() - first);
  for (std::size_t i = first; i < rows.size(); ++i) c.push_back(rows[i].*field);
  return c;
}

double SeriesRow::*field_of(const std::string& name) {
  if (name == "T") return &SeriesRow::T;
  if (name == "P") return &SeriesRow::P;
  if (name == "Z") return &SeriesRow::Z;
  return &SeriesRow::S;
}

template <int D, class Law>
class PointRunImpl final : public PointRun {
 public:
  using clock = std::chrono::steady_clock;

  PointRunImpl(const RunParams& p, const Law& law, const PointCheckpoint* from)
      : p_(p), sim_(random_start<D>(p, law, production_options(p))), t_start_(clock::now()),
        series_(p.series_rows) {
    p_.sample_every = resolved_sample_every(p.sample_every, p.gdot, p.dt, p.gr_r_max > 0.0);
    const double strain_per_step = p.gdot * p.dt;
    steps_cap_ = static_cast<long>(std::ceil(p.strain / strain_per_step));
    check_steps_ = std::max<long>(
        p_.sample_every, static_cast<long>(std::ceil(std::min(1.0, p.strain / 20.0) / strain_per_step)));
    progress_steps_ = std::max<long>(1, steps_cap_ / 200);
    if (p.gr_r_max > 0.0) gr_.emplace(p.gr_r_max, p.gr_dr, 10, 64, p.gr_r_min);
    if (from)
      restore(*from);
    else
      relax_iterations_ = soft_start(sim_);
  }

  bool advance(long max_steps, const Progress& progress) override {
    for (long k = 0; k < max_steps && !finished_; ++k) {
      if (sim_.steps() >= steps_cap_) {
        finished_ = true;
        break;
      }
      if (sim_.steps() % p_.sample_every == 0) {
        const double strain_now = sim_.strain();
        const Sample m = sim_.step_measured();
        series_.push({strain_now, m.T, m.S, m.P, m.Z, m.S_kinetic, m.P_kinetic}, wall());
        if (gr_ && strain_now >= p_.discard_strain && series_.measurements() % p_.gr_every == 0)
          gr_->add(std::as_const(sim_).particles(), sim_.box());
      } else {
        sim_.step();
      }
      const long s = sim_.steps();
      if (progress && s % progress_steps_ == 0) progress(sim_.strain(), p_.strain);
      if (p_.target_error > 0.0 && s % check_steps_ == 0 && sim_.strain() >= 2.0 * p_.discard_strain &&
          target_met()) {
        target_reached_ = true;
        finished_ = true;
      }
    }
    if (sim_.steps() >= steps_cap_) finished_ = true;
    return finished_;
  }

  bool finished() const override { return finished_; }
  double strain() const override { return sim_.strain(); }
  long steps() const override { return sim_.steps(); }
  long steps_planned() const override { return steps_cap_; }

  PointCheckpoint checkpoint() const override {
    PointCheckpoint c;
    c.simulation = sim_.state();
    if (gr_) c.pair_correlation = gr_->state();
    c.relax_iterations = relax_iterations_;
    c.wall_seconds = wall();
    c.series = series_.state();
    c.target_reached = target_reached_;
    c.finished = finished_;
    return c;
  }

  RunResult result() const override {
    RunResult res;
    res.box_side = sim_.box().length(0);
    res.number_density = static_cast<double>(p_.n) / sim_.box().volume();
    res.relax_iterations = relax_iterations_;
    res.target_reached = target_reached_;
    const std::vector<SeriesRow>& rows = series_.rows();
    const long block = series_.block();
    res.series = rows;
    res.series_block = block;
    if (gr_ && gr_->complete_chunks() > 0) res.pair_correlation = gr_->result();
    std::size_t first = steady_start(rows, p_.discard_strain);
    if (first >= rows.size()) first = rows.empty() ? 0 : rows.size() - 1;
    res.strain = sim_.strain();
    res.steps = sim_.steps();
    res.discarded_strain = rows.empty() ? 0.0 : rows[first].strain;
    res.samples_used = static_cast<long>(rows.size() - first) * block;
    res.list_builds = sim_.verlet().builds();

    const auto T = column(rows, first, &SeriesRow::T);
    const auto S = column(rows, first, &SeriesRow::S);
    res.T = blocking_mean(T);
    res.S = blocking_mean(S);
    res.P = blocking_mean(column(rows, first, &SeriesRow::P));
    res.Z = blocking_mean(column(rows, first, &SeriesRow::Z));
    res.S_kinetic = blocking_mean(column(rows, first, &SeriesRow::S_kinetic));
    res.P_kinetic = blocking_mean(column(rows, first, &SeriesRow::P_kinetic));
    auto Sc = S;
    const auto Sk = column(rows, first, &SeriesRow::S_kinetic);
    for (std::size_t i = 0; i < Sc.size(); ++i) Sc[i] -= Sk[i];
    res.S_contact = blocking_mean(Sc);
    auto Pc = column(rows, first, &SeriesRow::P);
    const auto Pk = column(rows, first, &SeriesRow::P_kinetic);
    for (std::size_t i = 0; i < Pc.size(); ++i) Pc[i] -= Pk[i];
    res.P_contact = blocking_mean(Pc);
    res.omega = omega_estimate(p_.gdot, res.number_density, S, T, res.S, res.T);
    res.sample_every = p_.sample_every;
    const double row_steps = static_cast<double>(block) * p_.sample_every;
    res.correlation_steps = row_steps * std::min({statistical_inefficiency(T), statistical_inefficiency(S),
                                                  statistical_inefficiency(column(rows, first, &SeriesRow::P))});

    res.wall_seconds = wall();
    const double wall_first = series_.walls().empty() ? 0.0 : series_.walls()[first];
    res.production_wall_seconds = res.wall_seconds - wall_first;
    const long steps_first = static_cast<long>(first) * block * p_.sample_every;
    const double prod_steps = static_cast<double>(res.steps - steps_first);
    res.particle_steps_per_second =
        res.production_wall_seconds > 0 ? prod_steps * p_.n / res.production_wall_seconds : 0.0;
    return res;
  }

 private:
  void restore(const PointCheckpoint& c) {
    const auto* st = std::get_if<SimulationState<D>>(&c.simulation);
    if (!st || !st->holds(std::as_const(sim_).particles().size()))
      throw std::invalid_argument("checkpoint does not match the state point");
    if (gr_ && !c.pair_correlation)
      throw std::invalid_argument("checkpoint has no g(r) but the state point asks for it");
    if (!gr_ && c.pair_correlation)
      throw std::invalid_argument("checkpoint has g(r) but the state point does not ask for it");
    sim_.restore(*st);
    relax_iterations_ = c.relax_iterations;
    wall_offset_ = c.wall_seconds;
    series_.restore(c.series);
    target_reached_ = c.target_reached;
    finished_ = c.finished;
    if (gr_) gr_->restore(*c.pair_correlation);
  }

  bool target_met() const {
    const std::size_t first = steady_start(series_.rows(), p_.discard_strain);
    const auto c = column(series_.rows(), first, field_of(p_.target_observable));
    const Estimate e = blocking_mean(c);
    return e.converged && c.size() >= 64 && std::abs(e.err) <= p_.target_error * std::abs(e.value);
  }

  double wall() const {
    return wall_offset_ + std::chrono::duration<double>(clock::now() - t_start_).count();
  }

  RunParams p_;
  Simulation<D, Law> sim_;
  clock::time_point t_start_;
  double wall_offset_ = 0.0;
  long steps_cap_ = 0, check_steps_ = 1, progress_steps_ = 1;
  int relax_iterations_ = 0;
  SeriesBlocks series_;
  std::optional<PairCorrelation<D>> gr_;
  bool target_reached_ = false;
  bool finished_ = false;
};

template <int D>
std::unique_ptr<PointRun> make_point_run(const RunParams& p, const PointCheckpoint* from) {
  return with_contact_law(p.law, [&](auto law) -> std::unique_ptr<PointRun> {
    return std::make_unique<PointRunImpl<D, decltype(law)>>(p, law, from);
  });
}

// The benchmarks' set-up: the point's random start and soft start, with its
// cadence resolved into p.
template <int D, class Law>
Simulation<D, Law> soft_started(RunParams& p, const Law& law, SimOptions opt) {
  p.sample_every = resolved_sample_every(p.sample_every, p.gdot, p.dt, p.gr_r_max > 0.0);
  Simulation<D, Law> sim = random_start<D>(p, law, opt);
  soft_start(sim);
  return sim;
}

template <int D, class Law>
Throughput throughput_with(const RunParams& given, const Law& law, double warm_strain, long timed_steps) {
  RunParams p = given;
  Simulation<D, Law> sim = soft_started<D>(p, law, production_options(given));
  const long warm_steps = static_cast<long>(std::ceil(warm_strain / (p.gdot * p.dt)));
  for (long s = 0; s < warm_steps; ++s) sim.step();
  const long builds0 = sim.verlet().builds();
  // Timed in chunks; the median chunk is the figure, so that a few chunks
  // slowed by the machine's other load do not move it.
  const long chunks = std::clamp<long>(timed_steps / (20L * p.sample_every), 1, 20);
  // g(r), where the point takes it, at its cadence: it can cost more than the
  // steps (a search out to r_max, fine bins).
  std::optional<PairCorrelation<D>> gr;
  if (p.gr_r_max > 0.0) gr.emplace(p.gr_r_max, p.gr_dr, 10, 64, p.gr_r_min);
  long measured = 0;
  std::vector<double> chunk_ns;
  double sec = 0.0;
  long done = 0;
  for (long c = 0; c < chunks; ++c) {
    const long steps = timed_steps * (c + 1) / chunks - done;
    const auto t0 = std::chrono::steady_clock::now();
    for (long s = done; s < done + steps; ++s) {
      if (s % p.sample_every == 0) {
        sim.step_measured();
        if (gr && ++measured % p.gr_every == 0) gr->add(std::as_const(sim).particles(), sim.box());
      } else {
        sim.step();
      }
    }
    const double dt_sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sec += dt_sec;
    done += steps;
    chunk_ns.push_back(1e9 * dt_sec / (static_cast<double>(steps) * p.n));
  }
  std::sort(chunk_ns.begin(), chunk_ns.end());
  Throughput t;
  t.steps = timed_steps;
  t.seconds = sec;
  t.ns_per_particle_step = chunk_ns[chunk_ns.size() / 2];
  t.ns_best = chunk_ns.front();
  t.ns_mean = 1e9 * sec / (static_cast<double>(timed_steps) * p.n);
  t.mean_pairs_per_particle = static_cast<double>(sim.verlet().list().pairs()) / p.n;
  t.list_builds = sim.verlet().builds() - builds0;
  return t;
}

template <int D, class Law>
StrainCost strain_cost_with(const RunParams& given, const Law& law, long warm_steps, long timed_steps) {
  RunParams p = given;
  SimOptions opt = production_options(given);
  opt.time_parts = true;
  Simulation<D, Law> sim = soft_started<D>(p, law, opt);
  const auto run = [&](long steps) {
    for (long s = 0; s < steps; ++s)
      if (sim.steps() % p.sample_every == 0)
        sim.step_measured();
      else
        sim.step();
  };
  run(warm_steps);
  sim.reset_parts();
  const long builds0 = sim.verlet().builds();
  const auto t0 = std::chrono::steady_clock::now();
  run(timed_steps);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const StepParts& q = sim.parts();
  StrainCost c;
  c.sample_every = p.sample_every;
  c.steps = timed_steps;
  c.list_builds = sim.verlet().builds() - builds0;
  c.ns_per_particle_step = 1e9 * sec / (static_cast<double>(timed_steps) * p.n);
  c.cpu_seconds_per_strain = sec / (static_cast<double>(timed_steps) * p.gdot * p.dt);
  const double all = q.total() > 0 ? q.total() : 1.0;
  c.clocked = sec > 0 ? q.total() / sec : 0.0;
  c.lists = q.lists / all;
  c.forces = q.forces / all;
  c.measured_forces = q.measured_forces / all;
  c.measure = q.measure / all;
  c.update = q.update / all;
  c.update_in_pair_loop = sim.update_in_pair_loop();
  return c;
}

template <class Fn>
auto with_dimension(int dim, Fn&& fn) {
  switch (dim) {
    case 2: return fn(std::integral_constant<int, 2>{});
    case 3: return fn(std::integral_constant<int, 3>{});
    case 4: return fn(std::integral_constant<int, 4>{});
  }
  throw std::invalid_argument("dimension must be 2, 3 or 4");
}

}  // namespace

std::unique_ptr<PointRun> PointRun::start(const RunParams& p) { return resume(p, nullptr); }

std::unique_ptr<PointRun> PointRun::resume(const RunParams& p, const PointCheckpoint* from) {
  switch (p.dim) {
    case 2: return make_point_run<2>(p, from);
    case 3: return make_point_run<3>(p, from);
    case 4: return make_point_run<4>(p, from);
  }
  throw std::invalid_argument("dimension must be 2, 3 or 4");
}

RunResult run_state_point(const RunParams& params, const Progress& progress) {
  auto run = PointRun::start(params);
  while (!run->advance(1L << 40, progress)) {
  }
  return run->result();
}

Throughput measure_throughput(const RunParams& p, double warm_strain, long timed_steps) {
  return with_dimension(p.dim, [&](auto dim_tag) {
    constexpr int D = decltype(dim_tag)::value;
    return with_contact_law(p.law, [&](auto law) { return throughput_with<D>(p, law, warm_strain, timed_steps); });
  });
}

StrainCost measure_strain_cost(const RunParams& p, long warm_steps, long timed_steps) {
  return with_dimension(p.dim, [&](auto dim_tag) {
    constexpr int D = decltype(dim_tag)::value;
    return with_contact_law(p.law, [&](auto law) { return strain_cost_with<D>(p, law, warm_steps, timed_steps); });
  });
}

}  // namespace jamscale
