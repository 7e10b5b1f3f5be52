#include "run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>
#include <type_traits>

#include "simulation.h"
#include "stability.h"

namespace jamscale {

std::string to_string(ElasticLaw law) { return law == ElasticLaw::lj ? "lj" : "power"; }
std::string to_string(Damping damping) { return damping == Damping::hertz ? "hertz" : "linear"; }

std::string check_box(const RunParams& p) {
  const auto sigma = make_diameters(p.dispersion, p.n);
  const double side = box_side(p.dim, sigma, p.phi);
  const double sigma_max = *std::max_element(sigma.begin(), sigma.end());
  const double need = 2.0 * (sigma_max + p.skin);
  if (side > need) return {};
  // Smallest N (a multiple of the species count) whose box is large enough.
  const int species = static_cast<int>(species_diameters(p.dispersion).size());
  int n_min = p.n;
  while (true) {
    n_min += species;
    if (box_side(p.dim, make_diameters(p.dispersion, n_min), p.phi) > need) break;
  }
  return "--n " + std::to_string(p.n) + ": the box side " + std::to_string(side) +
         " must exceed 2 (sigma_max + skin) = " + std::to_string(need) + "; use --n >= " +
         std::to_string(n_min);
}

double dt_bound(const LawParams& law, bool* exact) {
  return with_contact_law(law, [&](auto contact) {
    using Law = decltype(contact);
    if (exact) *exact = pair_dt_bound_is_exact<Law>();
    return pair_dt_bound(contact, 1.0);
  });
}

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

template <int D>
Particles<D> random_start(const RunParams& p, const LeesEdwardsBox<D>& box) {
  Particles<D> parts;
  parts.resize(p.n);
  parts.sigma = make_diameters(p.dispersion, p.n);
  std::mt19937_64 rng(p.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < p.n; ++i) {
    Vec<D> r;
    for (int d = 0; d < D; ++d) r[d] = u(rng) * box.length(d);
    parts.set_position(i, r);
  }
  return parts;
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
RunResult run_with(const RunParams& p, const Law& law, const Progress& progress) {
  using clock = std::chrono::steady_clock;
  const auto t_start = clock::now();

  RunResult res;
  const auto sigma = make_diameters(p.dispersion, p.n);
  res.box_side = box_side(D, sigma, p.phi);
  Vec<D> L;
  L.fill(res.box_side);
  LeesEdwardsBox<D> box(L, p.gdot);
  res.number_density = p.n / box.volume();

  Simulation<D, Law> sim(random_start<D>(p, box), box, law, p.dt, p.skin);
  const double k_ref = reference_stiffness(law.elastic);
  const double sigma_min = *std::min_element(sigma.begin(), sigma.end());
  res.relax_iterations = sim.relax(20000, soft_start_overlap(law.elastic), 0.2 / k_ref, 0.02 * sigma_min);

  const double strain_per_step = p.gdot * p.dt;
  const long steps_cap = static_cast<long>(std::ceil(p.strain / strain_per_step));
  // Target-error runs look at their error bar every check_steps.
  const long check_steps = std::max<long>(
      p.sample_every, static_cast<long>(std::ceil(std::min(1.0, p.strain / 20.0) / strain_per_step)));
  const long progress_steps = std::max<long>(1, steps_cap / 200);

  std::vector<double> wall_at;  // seconds since start, per sample
  const auto t_dyn = clock::now();
  const double relax_seconds = std::chrono::duration<double>(t_dyn - t_start).count();
  std::size_t first = 0;
  for (long s = 0; s < steps_cap; ++s) {
    if (s % p.sample_every == 0) {
      const double strain_now = sim.strain();
      const Sample m = sim.step_measured();
      res.series.push_back({strain_now, m.T, m.S, m.P, m.Z, m.S_kinetic, m.P_kinetic});
      wall_at.push_back(std::chrono::duration<double>(clock::now() - t_start).count());
    } else {
      sim.step();
    }
    if (progress && (s + 1) % progress_steps == 0) progress(sim.strain(), p.strain);
    if (p.target_error > 0.0 && (s + 1) % check_steps == 0 && sim.strain() >= 2.0 * p.discard_strain) {
      first = steady_start(res.series, p.discard_strain);
      const auto c = column(res.series, first, field_of(p.target_observable));
      const Estimate e = blocking_mean(c);
      if (e.converged && c.size() >= 64 && std::abs(e.err) <= p.target_error * std::abs(e.value)) {
        res.target_reached = true;
        break;
      }
    }
  }
  const double wall_end = std::chrono::duration<double>(clock::now() - t_start).count();

  first = steady_start(res.series, p.discard_strain);
  if (first >= res.series.size()) first = res.series.empty() ? 0 : res.series.size() - 1;
  res.strain = sim.strain();
  res.steps = sim.steps();
  res.discarded_strain = res.series.empty() ? 0.0 : res.series[first].strain;
  res.samples_used = static_cast<long>(res.series.size() - first);
  res.list_builds = sim.verlet().builds();

  const auto T = column(res.series, first, &SeriesRow::T);
  const auto S = column(res.series, first, &SeriesRow::S);
  res.T = blocking_mean(T);
  res.S = blocking_mean(S);
  res.P = blocking_mean(column(res.series, first, &SeriesRow::P));
  res.Z = blocking_mean(column(res.series, first, &SeriesRow::Z));
  res.S_kinetic = blocking_mean(column(res.series, first, &SeriesRow::S_kinetic));
  res.P_kinetic = blocking_mean(column(res.series, first, &SeriesRow::P_kinetic));
  {
    auto Sc = S;
    const auto Sk = column(res.series, first, &SeriesRow::S_kinetic);
    for (std::size_t i = 0; i < Sc.size(); ++i) Sc[i] -= Sk[i];
    res.S_contact = blocking_mean(Sc);
    auto Pc = column(res.series, first, &SeriesRow::P);
    const auto Pk = column(res.series, first, &SeriesRow::P_kinetic);
    for (std::size_t i = 0; i < Pc.size(); ++i) Pc[i] -= Pk[i];
    res.P_contact = blocking_mean(Pc);
  }
  res.omega = omega_estimate(p.gdot, res.number_density, S, T, res.S, res.T);

  res.wall_seconds = wall_end;
  const double wall_first = wall_at.empty() ? relax_seconds : wall_at[first];
  res.production_wall_seconds = wall_end - wall_first;
  const long steps_first = static_cast<long>(first) * p.sample_every;
  const double prod_steps = static_cast<double>(res.steps - steps_first);
  res.particle_steps_per_second =
      res.production_wall_seconds > 0 ? prod_steps * p.n / res.production_wall_seconds : 0.0;
  return res;
}

template <int D>
RunResult run_dim(const RunParams& p, const Progress& progress) {
  return with_contact_law(p.law, [&](auto law) { return run_with<D>(p, law, progress); });
}

template <int D, class Law>
Throughput throughput_with(const RunParams& p, const Law& law, double warm_strain, long timed_steps) {
  const auto sigma = make_diameters(p.dispersion, p.n);
  Vec<D> L;
  L.fill(box_side(D, sigma, p.phi));
  LeesEdwardsBox<D> box(L, p.gdot);
  Simulation<D, Law> sim(random_start<D>(p, box), box, law, p.dt, p.skin);
  const double sigma_min = *std::min_element(sigma.begin(), sigma.end());
  sim.relax(20000, soft_start_overlap(law.elastic), 0.2 / reference_stiffness(law.elastic), 0.02 * sigma_min);
  const long warm_steps = static_cast<long>(std::ceil(warm_strain / (p.gdot * p.dt)));
  for (long s = 0; s < warm_steps; ++s) sim.step();
  const long builds0 = sim.verlet().builds();
  const auto t0 = std::chrono::steady_clock::now();
  for (long s = 0; s < timed_steps; ++s) {
    if (s % p.sample_every == 0)
      sim.step_measured();
    else
      sim.step();
  }
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Throughput t;
  t.steps = timed_steps;
  t.seconds = sec;
  t.ns_per_particle_step = 1e9 * sec / (static_cast<double>(timed_steps) * p.n);
  t.mean_pairs_per_particle = static_cast<double>(sim.verlet().list().pairs()) / p.n;
  t.list_builds = sim.verlet().builds() - builds0;
  return t;
}

}  // namespace

RunResult run_state_point(const RunParams& params, const Progress& progress) {
  switch (params.dim) {
    case 2: return run_dim<2>(params, progress);
    case 3: return run_dim<3>(params, progress);
    case 4: return run_dim<4>(params, progress);
  }
  throw std::invalid_argument("dimension must be 2, 3 or 4");
}

Throughput measure_throughput(const RunParams& p, double warm_strain, long timed_steps) {
  auto go = [&](auto dim_tag) {
    constexpr int D = decltype(dim_tag)::value;
    return with_contact_law(p.law, [&](auto law) { return throughput_with<D>(p, law, warm_strain, timed_steps); });
  };
  switch (p.dim) {
    case 2: return go(std::integral_constant<int, 2>{});
    case 3: return go(std::integral_constant<int, 3>{});
    case 4: return go(std::integral_constant<int, 4>{});
  }
  throw std::invalid_argument("dimension must be 2, 3 or 4");
}

}  // namespace jamscale
