#include "collapse.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <random>
#include <set>
#include <thread>

#include "collapse_residual.h"
#include "master_curve.h"
#include "model_choice.h"

namespace jamscale {

std::string to_string(FitMode m) {
  switch (m) {
    case FitMode::free: return "free";
    case FitMode::mean_field: return "mean-field";
    case FitMode::hatano: return "hatano";
  }
  return "?";
}

std::string to_string(Corrections c) {
  switch (c) {
    case Corrections::off: return "off";
    case Corrections::on: return "on";
    case Corrections::automatic: return "auto";
  }
  return "?";
}

const FitParam* FitResult::find(const std::string& name) const {
  if (name == "phi_J") return &phi_J;
  if (name == "correction_exponent") return correction_exponent ? &*correction_exponent : nullptr;
  if (name == "alpha") return alpha ? &*alpha : nullptr;
  for (const auto& f : fits)
    for (const auto& p : f.params)
      if (p.name == name) return &p;
  return nullptr;
}

namespace {

// The parameters of one observable's collapse.
struct Block {
  double a = 1, b = 0.5, lnA = 0, lnr = 0;
  double corr = 0;  // amplitude c of the correction to scaling (0 without one)
  std::vector<double> s;  // free spline values (all knots but u = 0 and the jammed end)
};

struct State {
  double phi_J = 0;
  std::vector<Block> blocks;
  double ratio = 0.5;  // 1/alpha of Eq. (alpha) when the ratio a/b is shared
  double w = 0.5;      // exponent of the correction to scaling, shared by the observables
};

struct Prepared {  // one observable's points in the window
  Observable obs;
  std::vector<double> phi, ln_gdot, ln_x, inv_sigma;
  std::vector<std::size_t> index;
  std::shared_ptr<ClampedSpline> spline;
  int zero_knot = 0;
};

double zeta_of(double phi, double ln_gdot, double phi_J, const Block& b) {
  const double u = (phi - phi_J) * std::exp(-(b.b / b.a) * (b.lnr + ln_gdot));
  return std::asinh(0.5 * u);
}

// Knots over the data's zeta range (plus a margin on the jammed side), one at 0.
std::shared_ptr<ClampedSpline> make_spline(const Prepared& d, double phi_J, const Block& b, int K, int* zero) {
  double lo = 0, hi = 0;
  for (std::size_t i = 0; i < d.phi.size(); ++i) {
    const double z = zeta_of(d.phi[i], d.ln_gdot[i], phi_J, b);
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  lo -= 0.3;
  hi += 1.0;
  std::vector<double> x(K);
  for (int k = 0; k < K; ++k) x[k] = lo + (hi - lo) * k / (K - 1);
  int iz = 0;
  for (int k = 1; k < K - 1; ++k)
    if (std::abs(x[k]) < std::abs(x[iz]) || iz == 0) iz = k;
  x[iz] = 0.0;
  std::sort(x.begin(), x.end());
  for (int k = 0; k < K; ++k)
    if (x[k] == 0.0) iz = k;
  *zero = iz;
  return std::make_shared<ClampedSpline>(x);
}

struct Fixed {
  bool phi_J = false;
  bool shared_ratio = false;
  bool no_correction = true;  // c = 0 (and w unused) for every observable
  std::vector<std::array<bool, 4>> obs;  // a, b, lnA, lnr
};

// The correction's exponent w is kept away from 0, where c (r gdot)^w turns
// into c + c w ln(r gdot) and trades against ln A and b.
constexpr double kCorrectionExponentMin = 0.15, kCorrectionExponentMax = 2.0;
// |c| at most this: beyond, the term would be the model, not a correction.
constexpr double kCorrectionAmplitudeMax = 50.0;
// A fit whose amplitude reaches that bound is refitted with the bound this
// many times wider; how far the parameters move goes into their systematic
// errors (bound_sensitivity).
constexpr double kBoundRelaxation = 10.0;

struct Solved {
  State st;
  double cost = 0;
  bool ok = false;
};

// Builds and solves the problem from a start; the knots are fixed.
Solved solve(const std::vector<Prepared>& data, const State& start, const Fixed& fixed, double phi_lo,
             double phi_hi, ceres::Problem** keep = nullptr, State* keep_state = nullptr,
             double c_max = kCorrectionAmplitudeMax) {
  Solved out;
  out.st = start;
  auto problem = std::make_unique<ceres::Problem>();
  State& st = keep_state ? *keep_state : out.st;
  if (keep_state) st = start;
  for (std::size_t o = 0; o < data.size(); ++o) {
    const Prepared& d = data[o];
    Block& b = st.blocks[o];
    const Asymptotes as = asymptotes(d.obs);
    for (std::size_t i = 0; i < d.phi.size(); ++i) {
      auto* f = new CollapseCost(CollapsePoint{d.phi[i], d.ln_gdot[i], d.ln_x[i], d.inv_sigma[i], as, d.spline.get(),
                                               d.zero_knot, fixed.shared_ratio});
      double* b_or_ratio = fixed.shared_ratio ? &st.ratio : &b.b;
      problem->AddResidualBlock(f, nullptr, {&st.phi_J, &b.a, b_or_ratio, &b.lnA, &b.lnr, b.s.data(), &b.corr, &st.w});
    }
    if (fixed.no_correction) {
      b.corr = 0.0;
      problem->SetParameterBlockConstant(&b.corr);
    } else {
      problem->SetParameterLowerBound(&b.corr, 0, -c_max);
      problem->SetParameterUpperBound(&b.corr, 0, c_max);
    }
    problem->SetParameterLowerBound(&b.a, 0, 0.2);
    problem->SetParameterUpperBound(&b.a, 0, 20.0);
    if (fixed.shared_ratio) {
      problem->SetParameterLowerBound(&st.ratio, 0, 0.01);
      problem->SetParameterUpperBound(&st.ratio, 0, 5.0);
    } else {
      problem->SetParameterLowerBound(&b.b, 0, 0.02);
      problem->SetParameterUpperBound(&b.b, 0, 3.0);
    }
    double* p[4] = {&b.a, &b.b, &b.lnA, &b.lnr};
    for (int k = 0; k < 4; ++k)
      if (fixed.obs[o][k] && !(k == 1 && fixed.shared_ratio)) problem->SetParameterBlockConstant(p[k]);
  }
  if (fixed.no_correction) {
    problem->SetParameterBlockConstant(&st.w);
  } else {
    problem->SetParameterLowerBound(&st.w, 0, kCorrectionExponentMin);
    problem->SetParameterUpperBound(&st.w, 0, kCorrectionExponentMax);
  }
  if (fixed.phi_J) {
    problem->SetParameterBlockConstant(&st.phi_J);
  } else {
    problem->SetParameterLowerBound(&st.phi_J, 0, phi_lo);
    problem->SetParameterUpperBound(&st.phi_J, 0, phi_hi);
  }
  ceres::Solver::Options opt;
  opt.linear_solver_type = ceres::DENSE_QR;
  opt.max_num_iterations = 400;
  opt.function_tolerance = 1e-15;
  opt.gradient_tolerance = 1e-15;
  opt.parameter_tolerance = 1e-13;
  opt.num_threads = 1;
  opt.logging_type = ceres::SILENT;
  ceres::Solver::Summary sum;
  ceres::Solve(opt, problem.get(), &sum);
  out.cost = sum.final_cost;
  out.ok = sum.IsSolutionUsable() && std::isfinite(sum.final_cost);
  if (fixed.shared_ratio)
    for (auto& b : st.blocks) b.b = b.a * st.ratio;
  if (keep_state) out.st = st;
  if (keep) *keep = problem.release();
  return out;
}

// Data-derived starts: phi_J across the phi range, b from the log-slope in
// gdot, a from a small grid, amplitudes from the extreme points.
std::vector<State> starts(const std::vector<Prepared>& data, const std::vector<Block>& given, const Fixed& fixed,
                          double phi_J_given) {
  std::vector<double> phis;
  for (const auto& d : data) phis.insert(phis.end(), d.phi.begin(), d.phi.end());
  std::sort(phis.begin(), phis.end());
  phis.erase(std::unique(phis.begin(), phis.end()), phis.end());
  std::vector<double> phi_starts;
  if (fixed.phi_J) {
    phi_starts = {phi_J_given};
  } else {
    const double lo = phis.front(), hi = phis.back();
    for (int k = 1; k <= 5; ++k) phi_starts.push_back(lo + (hi - lo) * k / 6.0);
  }
  std::vector<State> out;
  for (double pj : phi_starts) {
    for (double a_scale : {0.5, 1.0, 2.0}) {
      State s;
      s.phi_J = pj;
      for (std::size_t o = 0; o < data.size(); ++o) {
        const Prepared& d = data[o];
        Block b = given[o];
        if (!fixed.obs[o][1]) {
          // Median log-slope d ln X / d ln gdot at the phi nearest pj.
          double best = 1e9, phi_near = pj;
          for (double p : d.phi)
            if (std::abs(p - pj) < best) best = std::abs(p - pj), phi_near = p;
          std::vector<std::pair<double, double>> pts;
          for (std::size_t i = 0; i < d.phi.size(); ++i)
            if (d.phi[i] == phi_near) pts.push_back({d.ln_gdot[i], d.ln_x[i]});
          std::sort(pts.begin(), pts.end());
          double slope = 0.5;
          if (pts.size() >= 2) slope = (pts.back().second - pts.front().second) / (pts.back().first - pts.front().first);
          b.b = std::clamp(slope, 0.1, 1.9);
        }
        if (!fixed.obs[o][0]) b.a = std::clamp(a_scale * std::max(1.0, 2.0 * b.b), 0.25, 10.0);
        // lnA from the densest point at the smallest rate; lnr from the point nearest pj.
        if (!fixed.obs[o][2]) {
          std::size_t imax = 0;
          for (std::size_t i = 0; i < d.phi.size(); ++i)
            if (d.phi[i] > d.phi[imax] || (d.phi[i] == d.phi[imax] && d.ln_gdot[i] < d.ln_gdot[imax])) imax = i;
          const double dphi = d.phi[imax] - pj;
          b.lnA = dphi > 0 ? d.ln_x[imax] - b.a * std::log(dphi) : d.ln_x[imax];
        }
        if (!fixed.obs[o][3]) {
          std::size_t inear = 0;
          for (std::size_t i = 0; i < d.phi.size(); ++i)
            if (std::abs(d.phi[i] - pj) < std::abs(d.phi[inear] - pj)) inear = i;
          b.lnr = std::clamp((d.ln_x[inear] - b.lnA) / b.b - d.ln_gdot[inear], -30.0, 30.0);
        }
        std::fill(b.s.begin(), b.s.end(), 0.0);
        s.blocks.push_back(b);
      }
      if (fixed.shared_ratio) {
        double sum = 0;
        for (const auto& b : s.blocks) sum += b.b / b.a;
        s.ratio = std::clamp(sum / s.blocks.size(), 0.02, 4.0);
        for (auto& b : s.blocks) b.b = b.a * s.ratio;
      }
      out.push_back(s);
    }
  }
  return out;
}

struct Core {
  std::vector<Prepared> data;
  Fixed fixed;
  State best;
  double cost = 0;
  double phi_lo = 0, phi_hi = 1;
  int knots = 10;
};

std::vector<Prepared> prepare(const std::vector<CollapseData>& in, const FitSpec& spec, double phi_J_for_window) {
  std::vector<Prepared> out;
  for (const auto& d : in) {
    Prepared p;
    p.obs = d.observable;
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (!in_gdot_window(d.gdot[i], spec)) continue;
      if (std::isfinite(spec.dphi_max) && std::abs(d.phi[i] - phi_J_for_window) > spec.dphi_max) continue;
      p.phi.push_back(d.phi[i]);
      p.ln_gdot.push_back(std::log(d.gdot[i]));
      p.ln_x.push_back(std::log(d.value[i]));
      p.inv_sigma.push_back(d.value[i] / d.err[i]);
      p.index.push_back(i);
    }
    out.push_back(std::move(p));
  }
  return out;
}

// Places K knots around the collapse of st and carries each master curve
// over (the old spline evaluated at the new knots).
void reknot(std::vector<Prepared>& d, State& st, int K) {
  for (std::size_t o = 0; o < d.size(); ++o) {
    auto old = d[o].spline;
    const int old_zero = d[o].zero_knot;
    d[o].spline = make_spline(d[o], st.phi_J, st.blocks[o], K, &d[o].zero_knot);
    std::vector<double> y(old->size());
    spread_free_values(st.blocks[o].s.data(), old->size(), old_zero, y.data());
    std::vector<double> s_new;
    for (int k = 0; k < d[o].spline->size(); ++k)
      if (is_free_knot(k, d[o].spline->size(), d[o].zero_knot))
        s_new.push_back((*old)(d[o].spline->knots()[k], y.data()));
    st.blocks[o].s = s_new;
  }
}

// Multi-start fit of prepared data; knots placed from each start. With
// runners_up, also the next best optima (each at least 1e-6 in cost from the
// one before: the same optimum reached from several starts counts once),
// best first, at most that many.
bool fit_core(Core& c, const std::vector<Block>& given, double phi_J_given, std::size_t wanted = 0,
              std::vector<Core>* runners_up = nullptr) {
  const auto st = starts(c.data, given, c.fixed, phi_J_given);
  bool any = false;
  std::vector<Core> finals;
  for (State s : st) {
    std::vector<Prepared> d = c.data;
    for (std::size_t o = 0; o < d.size(); ++o) {
      d[o].spline = make_spline(d[o], s.phi_J, s.blocks[o], c.knots, &d[o].zero_knot);
      s.blocks[o].s.assign(c.knots - 2, 0.0);
    }
    Solved r = solve(d, s, c.fixed, c.phi_lo, c.phi_hi);
    if (!r.ok) continue;
    // Re-place the knots around the fitted collapse and polish.
    reknot(d, r.st, c.knots);
    Solved r2 = solve(d, r.st, c.fixed, c.phi_lo, c.phi_hi);
    if (!r2.ok) continue;
    if (runners_up) {
      Core f = c;
      f.data = d;
      f.best = r2.st;
      f.cost = r2.cost;
      finals.push_back(std::move(f));
    }
    if (!any || r2.cost < c.cost) {
      c.cost = r2.cost;
      c.best = r2.st;
      for (std::size_t o = 0; o < d.size(); ++o) {
        c.data[o].spline = d[o].spline;
        c.data[o].zero_knot = d[o].zero_knot;
      }
      any = true;
    }
  }
  if (runners_up) {
    runners_up->clear();
    std::stable_sort(finals.begin(), finals.end(), [](const Core& a, const Core& b) { return a.cost < b.cost; });
    double last = any ? c.cost : INFINITY;
    for (Core& f : finals) {
      if (runners_up->size() >= wanted) break;
      if (f.cost <= last * (1 + 1e-6)) continue;
      last = f.cost;
      runners_up->push_back(std::move(f));
    }
  }
  return any;
}

// Refit from the best state with the same knots (bootstrap, windows).
bool refit(const std::vector<Prepared>& data, const Core& c, State& out, double* cost = nullptr) {
  Solved r = solve(data, c.best, c.fixed, c.phi_lo, c.phi_hi);
  out = r.st;
  if (cost) *cost = r.cost;
  return r.ok;
}

// The headline parameters flattened, in named slots: phi_J, then per
// observable a, b, lnA, lnr, c; then the correction's exponent w.
enum Slot { kA = 0, kB = 1, kLnA = 2, kLnR = 3, kCorr = 4, kSlotsPerObservable = 5 };
constexpr std::size_t kPhiJSlot = 0;
constexpr std::size_t slot(std::size_t o, Slot k) { return 1 + kSlotsPerObservable * o + k; }
constexpr std::size_t w_slot(std::size_t observables) { return 1 + kSlotsPerObservable * observables; }
// A derived slot after w: alpha = a / b of the first observable, the shared
// alpha of --shared-alpha (where every observable's a / b is the same), so
// that the windows, the bootstrap, the model choice and the bound's refit
// give alpha its systematic and model errors as they give every parameter.
constexpr std::size_t alpha_slot(std::size_t observables) { return w_slot(observables) + 1; }

std::vector<double> headline(const State& s) {
  std::vector<double> v{s.phi_J};
  for (const auto& b : s.blocks) v.insert(v.end(), {b.a, b.b, b.lnA, b.lnr, b.corr});
  v.push_back(s.w);
  v.push_back(s.blocks.empty() ? NAN : s.blocks[0].a / s.blocks[0].b);
  return v;
}

double sd(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  const double m = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}

// --- stage 1: what is fixed, and to what -----------------------------------
struct Setup {
  Fixed fixed;
  std::vector<Block> given;
  double phi_J_given = 0;
};

Setup configure(const std::vector<CollapseData>& in, const FitSpec& spec) {
  Setup s;
  s.given.resize(in.size());
  std::set<std::string> used_names;
  const bool joint = in.size() > 1;
  s.fixed.obs.assign(in.size(), {false, false, false, false});
  for (std::size_t o = 0; o < in.size(); ++o) {
    const Observable ob = in[o].observable;
    const ExponentNames nm = exponent_names(ob);
    std::optional<ExponentPair> values;
    if (spec.mode == FitMode::mean_field) values = mean_field(ob, spec.delta);
    if (spec.mode == FitMode::hatano) {
      values = hatano(ob, spec.delta);
      if (!values)
        throw FitError("--mode hatano: Hatano's exponents exist for T, S and P with Delta = 1 or 3/2 only (observable " +
                       to_string(ob) + ", Delta " + std::to_string(spec.delta) + ")");
    }
    if (values) {
      s.given[o].a = values->a;
      s.given[o].b = values->b;
      s.fixed.obs[o][kA] = s.fixed.obs[o][kB] = true;
    }
    auto take = [&](const std::string& name, double* dst, Slot k, bool log_scale) {
      const auto it = spec.fixed.find(name);
      if (it == spec.fixed.end()) return;
      if (log_scale && !(it->second > 0)) throw FitError("--fix " + name + ": must be > 0");
      *dst = log_scale ? std::log(it->second) : it->second;
      s.fixed.obs[o][k] = true;
      used_names.insert(name);
    };
    take(nm.phi, &s.given[o].a, kA, false);
    take(nm.gamma, &s.given[o].b, kB, false);
    if (!joint) {
      take("A", &s.given[o].lnA, kLnA, true);
      take("rate_scale", &s.given[o].lnr, kLnR, true);
    }
  }
  if (spec.shared_alpha) {
    if (in.size() < 2) throw FitError("--shared-alpha: needs a joint fit of several observables");
    for (const auto& f : s.fixed.obs)
      if (f[kA] || f[kB]) throw FitError("--shared-alpha: the exponents must be free (mode free, no --fix of exponents)");
    s.fixed.shared_ratio = true;
  }
  if (auto it = spec.fixed.find("phi_J"); it != spec.fixed.end()) {
    s.fixed.phi_J = true;
    s.phi_J_given = it->second;
    used_names.insert("phi_J");
  }
  for (const auto& [k, v] : spec.fixed)
    if (!used_names.count(k)) throw FitError("--fix " + k + ": not a parameter of this fit");
  return s;
}

// --- stage 2: covariance at the optimum (DENSE_SVD), rank deficiency --------
struct CovarianceStage {
  std::vector<double> err;  // per headline slot, scaled by sqrt(chi2/dof) when above 1
  std::vector<bool> ident;
  std::vector<std::string> notes;
};

CovarianceStage covariance_stage(const Core& c, double chi2_per_dof) {
  CovarianceStage out;
  State st = c.best;
  ceres::Problem* raw = nullptr;
  solve(c.data, c.best, c.fixed, c.phi_lo, c.phi_hi, &raw, &st);
  std::unique_ptr<ceres::Problem> problem(raw);
  std::vector<const double*> blocks{&st.phi_J};
  for (auto& b : st.blocks)
    blocks.insert(blocks.end(), {&b.a, c.fixed.shared_ratio ? &st.ratio : &b.b, &b.lnA, &b.lnr, &b.corr});
  blocks.push_back(&st.w);
  const std::size_t nh = blocks.size();
  std::vector<double> cov_a_ratio(st.blocks.size(), 0.0);
  std::vector<double> var(nh, NAN);
  out.ident.assign(nh, true);
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = 0;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (auto* b : blocks)
    if (std::find(pairs.begin(), pairs.end(), std::make_pair(b, b)) == pairs.end()) pairs.push_back({b, b});
  if (c.fixed.shared_ratio)
    for (auto& b : st.blocks) pairs.push_back({&b.a, &st.ratio});
  auto read = [&](ceres::Covariance& from) {
    for (std::size_t h = 0; h < nh; ++h) from.GetCovarianceBlock(blocks[h], blocks[h], &var[h]);
    if (c.fixed.shared_ratio)
      for (std::size_t o = 0; o < st.blocks.size(); ++o) from.GetCovarianceBlock(&st.blocks[o].a, &st.ratio, &cov_a_ratio[o]);
  };
  if (cov.Compute(pairs, problem.get())) {
    read(cov);
  } else {
    // Which parameters lie in the null space: from the Jacobian's SVD.
    ceres::CRSMatrix jac;
    ceres::Problem::EvaluateOptions eo;
    std::vector<double*> all;
    problem->GetParameterBlocks(&all);
    eo.parameter_blocks = all;
    problem->Evaluate(eo, nullptr, nullptr, nullptr, &jac);
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(jac.num_rows, jac.num_cols);
    for (int r = 0; r < jac.num_rows; ++r)
      for (int k = jac.rows[r]; k < jac.rows[r + 1]; ++k) J(r, jac.cols[k]) = jac.values[k];
    // Column scaling so that units do not matter.
    Eigen::VectorXd scale = J.colwise().norm();
    for (int k = 0; k < scale.size(); ++k)
      if (scale[k] > 0) J.col(k) /= scale[k];
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
    const auto& s = svd.singularValues();
    // Column offset of each headline block in the evaluated Jacobian.
    std::vector<int> offset(all.size());
    for (std::size_t k = 0, off = 0; k < all.size(); ++k) {
      offset[k] = static_cast<int>(off);
      off += problem->IsParameterBlockConstant(all[k]) ? 0 : problem->ParameterBlockTangentSize(all[k]);
    }
    for (int k = 0; k < s.size(); ++k) {
      if (s[k] > 1e-7 * s[0]) continue;
      const Eigen::VectorXd v = svd.matrixV().col(k);
      for (std::size_t h = 0; h < nh; ++h) {
        const auto it = std::find(all.begin(), all.end(), blocks[h]);
        if (it == all.end() || problem->IsParameterBlockConstant(*it)) continue;
        if (std::abs(v[offset[it - all.begin()]]) > 0.05) out.ident[h] = false;
      }
    }
    const bool headline_lost = std::find(out.ident.begin(), out.ident.end(), false) != out.ident.end();
    out.notes.push_back(headline_lost ? "the Jacobian is rank deficient: parameters marked not identifiable are not "
                                        "determined by the data"
                                      : "the Jacobian is rank deficient only in master-curve spline values (knots "
                                        "the data do not reach); phi_J, exponents and amplitudes are determined");
    co.null_space_rank = -1;
    co.min_reciprocal_condition_number = 1e-12;
    ceres::Covariance pinv(co);
    if (pinv.Compute(pairs, problem.get())) read(pinv);
  }
  // With a shared ratio the b slots hold var(1/alpha): turn them into var(b),
  // b = a / alpha, by the delta method.
  double var_ratio = NAN;  // var of 1/alpha
  if (c.fixed.shared_ratio) {
    var_ratio = var[slot(0, kB)];
    for (std::size_t o = 0; o < st.blocks.size(); ++o) {
      const double a = st.blocks[o].a, q = st.ratio;
      var[slot(o, kB)] = q * q * var[slot(o, kA)] + a * a * var_ratio + 2 * a * q * cov_a_ratio[o];
    }
  }
  const double inflate = std::max(1.0, chi2_per_dof);
  out.err.resize(nh);
  for (std::size_t h = 0; h < nh; ++h) out.err[h] = std::sqrt(std::max(0.0, var[h]) * inflate);
  // The derived alpha slot (alpha_slot): with a shared ratio q, alpha = 1 / q
  // and err(alpha) = err(q) / q^2; without one it is not reported.
  out.err.push_back(c.fixed.shared_ratio ? std::sqrt(std::max(0.0, var_ratio) * inflate) / (st.ratio * st.ratio) : 0.0);
  out.ident.push_back(out.ident[slot(0, kB)]);
  return out;
}

// --- stage 3: nested windows for the systematic spread ----------------------
// Drop the largest rate, the smallest rate, the farthest quarter in
// |phi - phi_J|. A mask per prepared point (flattened): kept or not.
using Mask = std::vector<bool>;

std::vector<Mask> systematic_windows(const Core& c, std::size_t n_free) {
  std::vector<Mask> windows;
  std::set<double> rates;
  double dmax = 0;
  for (const auto& d : c.data) {
    for (double lg : d.ln_gdot) rates.insert(lg);
    for (double p : d.phi) dmax = std::max(dmax, std::abs(p - c.best.phi_J));
  }
  auto mask = [&](auto keep) {
    Mask m;
    for (const auto& d : c.data)
      for (std::size_t i = 0; i < d.phi.size(); ++i) m.push_back(keep(d.phi[i], d.ln_gdot[i]));
    return m;
  };
  if (rates.size() >= 4) {
    const double top = *rates.rbegin(), bottom = *rates.begin();
    windows.push_back(mask([&](double, double lg) { return lg < top; }));
    windows.push_back(mask([&](double, double lg) { return lg > bottom; }));
  }
  windows.push_back(mask([&](double p, double) { return std::abs(p - c.best.phi_J) <= 0.75 * dmax; }));
  windows.erase(std::remove_if(windows.begin(), windows.end(),
                               [&](const Mask& m) {
                                 return static_cast<std::size_t>(std::count(m.begin(), m.end(), true)) <= n_free + 2;
                               }),
                windows.end());
  return windows;
}

std::vector<Prepared> apply(const std::vector<Prepared>& data, const Mask& m) {
  std::vector<Prepared> out = data;
  std::size_t flat = 0;
  for (std::size_t o = 0; o < data.size(); ++o) {
    Prepared q = data[o];
    q.phi.clear(), q.ln_gdot.clear(), q.ln_x.clear(), q.inv_sigma.clear(), q.index.clear();
    for (std::size_t i = 0; i < data[o].phi.size(); ++i, ++flat)
      if (m[flat]) {
        q.phi.push_back(data[o].phi[i]);
        q.ln_gdot.push_back(data[o].ln_gdot[i]);
        q.ln_x.push_back(data[o].ln_x[i]);
        q.inv_sigma.push_back(data[o].inv_sigma[i]);
        q.index.push_back(data[o].index[i]);
      }
    out[o] = q;
  }
  return out;
}

// Headline parameters refitted on each window (empty where it failed).
std::vector<std::vector<double>> refit_windows(const std::vector<Prepared>& data, const Core& c,
                                               const std::vector<Mask>& windows) {
  std::vector<std::vector<double>> out;
  for (const auto& m : windows) {
    State s;
    out.push_back(refit(apply(data, m), c, s) ? headline(s) : std::vector<double>{});
  }
  return out;
}

// --- stage 4: parametric bootstrap (the windows refitted on every replica) ---
struct BootstrapStage {
  std::vector<std::vector<double>> headline;                // per slot, the replicas' values
  std::vector<std::vector<std::vector<double>>> window_diff;  // per window, per slot: window - full
  std::vector<State> states;                                 // the replicas' fits (for the master-curve band)
};

BootstrapStage bootstrap_stage(const Core& c, const std::vector<Mask>& windows, const FitSpec& spec, std::size_t nh) {
  BootstrapStage out;
  out.headline.resize(nh);
  out.window_diff.assign(windows.size(), std::vector<std::vector<double>>(nh));
  if (spec.bootstrap <= 0) return out;
  struct Rep {
    std::vector<double> h;
    std::vector<std::vector<double>> w;
    State s;
  };
  std::vector<Rep> reps(spec.bootstrap);
  auto worker = [&](int t) {
    for (int r = t; r < spec.bootstrap; r += std::max(1, spec.threads)) {
      std::mt19937_64 rng(spec.seed * 1000003ull + r);
      std::normal_distribution<double> g(0.0, 1.0);
      std::vector<Prepared> d = c.data;
      for (auto& p : d)
        for (std::size_t i = 0; i < p.ln_x.size(); ++i) p.ln_x[i] += g(rng) / p.inv_sigma[i];
      State s;
      if (!refit(d, c, s)) continue;
      reps[r].h = headline(s);
      reps[r].w = refit_windows(d, c, windows);
      reps[r].s = s;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, spec.threads); ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& th : pool) th.join();
  for (const auto& r : reps) {
    if (r.h.empty()) continue;
    out.states.push_back(r.s);
    for (std::size_t h = 0; h < nh; ++h) out.headline[h].push_back(r.h[h]);
    for (std::size_t w = 0; w < windows.size(); ++w)
      if (!r.w[w].empty())
        for (std::size_t h = 0; h < nh; ++h) out.window_diff[w][h].push_back(r.w[w][h] - r.h[h]);
  }
  return out;
}

// Systematic variance per slot: only the excess of (p_w - p_full)^2 over its
// expectation under the statistical errors alone counts, averaged over windows.
std::vector<double> systematic_variance(const std::vector<double>& best, const std::vector<Mask>& windows,
                                        const std::vector<std::vector<double>>& window_h, const BootstrapStage& boot,
                                        double boot_scale, const std::vector<double>& err_cov, std::size_t n) {
  std::vector<double> sys2(best.size(), 0.0);
  int used = 0;
  for (std::size_t w = 0; w < windows.size(); ++w) {
    if (window_h[w].empty()) continue;
    const double frac = static_cast<double>(n) / static_cast<double>(std::count(windows[w].begin(), windows[w].end(), true));
    for (std::size_t k = 0; k < best.size(); ++k) {
      const double diff2 = (window_h[w][k] - best[k]) * (window_h[w][k] - best[k]);
      // Expected statistical part: from the bootstrap when there is one,
      // else the full fit's variance scaled by the fraction of points removed.
      const double expect = boot.window_diff[w][k].size() >= 10 ? std::pow(boot_scale * sd(boot.window_diff[w][k]), 2)
                                                                : err_cov[k] * err_cov[k] * (frac - 1.0);
      sys2[k] += std::max(0.0, diff2 - expect);
    }
    ++used;
  }
  if (used > 0)
    for (auto& x : sys2) x /= used;
  return sys2;
}

// The observables of s whose correction amplitude ran to the bound |c| = c_max.
std::vector<std::size_t> amplitudes_at_bound(const State& s, const Fixed& fixed,
                                             double c_max = kCorrectionAmplitudeMax) {
  std::vector<std::size_t> out;
  if (fixed.no_correction) return out;
  for (std::size_t o = 0; o < s.blocks.size(); ++o)
    if (std::abs(s.blocks[o].corr) >= c_max * (1 - 1e-6)) out.push_back(o);
  return out;
}

// The refit of bound_sensitivity: each headline slot's move (empty when no
// amplitude is at the bound or the refit fails), the refit's cost, and
// whether it reached the wider bound too.
struct BoundRefit {
  std::vector<double> move;
  double cost = NAN;
  bool still_at_bound = false;
};

// With an amplitude of the correction at its bound the optimum is the
// bound's, not the data's: neither the covariance there nor a bootstrap of
// refits under the same bound measures how far the data would let the
// parameters go. So the chosen model is refitted on its knots, from its
// optimum, with the bound kBoundRelaxation times wider, and each headline
// parameter's move is returned, to be added in quadrature to its systematic
// error: wide where the correction is nearly degenerate with the exponents,
// as issue "the decisive answer" asks, not falsely precise. Empty when no
// amplitude is at the bound or the refit fails.
BoundRefit bound_sensitivity(const Core& c) {
  BoundRefit out;
  if (amplitudes_at_bound(c.best, c.fixed).empty()) return out;
  const double wider = kBoundRelaxation * kCorrectionAmplitudeMax;
  const Solved r = solve(c.data, c.best, c.fixed, c.phi_lo, c.phi_hi, nullptr, nullptr, wider);
  if (!r.ok) return out;
  out.cost = r.cost;
  out.still_at_bound = !amplitudes_at_bound(r.st, c.fixed, wider).empty();
  const std::vector<double> best = headline(c.best), relaxed = headline(r.st);
  for (std::size_t h = 0; h < best.size(); ++h) out.move.push_back(relaxed[h] - best[h]);
  return out;
}

// The spline values of block b at every knot (zero at the knot u = 0).
std::vector<double> knot_values(const Block& b, const Prepared& d) {
  std::vector<double> y(d.spline->knots().size());
  spread_free_values(b.s.data(), static_cast<int>(y.size()), d.zero_knot, y.data());
  return y;
}

// X / |Phi|^a of block b at collapse abscissa x = gdot / |Phi|^(a/b) on one
// branch: with u = (r x)^(-b/a), A u^(-a) H(branch u), as the report draws it.
double scaled_curve(const Block& b, const Prepared& d, const std::vector<double>& y, const Asymptotes& as, int branch,
                    double x) {
  const double r = std::exp(b.lnr), u = std::pow(r * x, -b.b / b.a);
  const double jp = b.a * (1 - as.c_jammed / b.b), jm = b.a * (1 - as.c_unjammed / b.b);
  return std::exp(b.lnA) * std::pow(u, -b.a) * std::exp(log_master_curve(branch * u, jp, jm, *d.spline, y.data()));
}

// The 16-84 % band of the master curve over the bootstrap replicas, on 60
// points spanning the data's x on one branch (x from the best fit); its
// distances from the best fit's curve, in ln X, scaled by boot_scale as the
// bootstrap's errors are (sqrt(chi2/dof) where above 1).
std::vector<BandPoint> master_curve_band(const Core& c, std::size_t o, const std::vector<State>& replicas, int branch,
                                         double boot_scale) {
  std::vector<BandPoint> band;
  if (replicas.size() < 10) return band;
  const Prepared& d = c.data[o];
  const Block& best = c.best.blocks[o];
  double lo = INFINITY, hi = 0;
  for (std::size_t i = 0; i < d.phi.size(); ++i) {
    const double Phi = d.phi[i] - c.best.phi_J;
    if (Phi * branch <= 0) continue;
    const double x = std::exp(d.ln_gdot[i]) / std::pow(std::abs(Phi), best.a / best.b);
    lo = std::min(lo, x), hi = std::max(hi, x);
  }
  if (!(hi > lo)) return band;
  const Asymptotes as = asymptotes(d.obs);
  std::vector<std::vector<double>> ys;
  for (const State& s : replicas) ys.push_back(knot_values(s.blocks[o], d));
  const std::vector<double> y_best = knot_values(best, d);
  for (int k = 0; k < 60; ++k) {
    const double x = lo * std::pow(hi / lo, k / 59.0);
    const double centre = scaled_curve(best, d, y_best, as, branch, x);
    if (!(centre > 0)) continue;
    std::vector<double> v;
    for (std::size_t r = 0; r < replicas.size(); ++r) {
      const double y = scaled_curve(replicas[r].blocks[o], d, ys[r], as, branch, x);
      if (std::isfinite(y)) v.push_back(y);
    }
    if (v.size() < 10) continue;
    std::sort(v.begin(), v.end());
    auto pct = [&](double q) {
      const double y = v[static_cast<std::size_t>(std::lround(q * (v.size() - 1)))];
      return centre * std::pow(y / centre, boot_scale);
    };
    band.push_back({x, pct(0.16), pct(0.84)});
  }
  return band;
}

// One parameter's value and error parts from the stages; jac converts a
// log-scale slot (lnA, lnr) to the reported amplitude.
FitParam make_param(const std::string& name, double value, double jac, bool fixed_flag, bool ident, double err_cov,
                    const std::vector<double>& boot, double boot_scale, double sys2, double model2) {
  FitParam p;
  p.name = name;
  p.value = value;
  p.fixed = fixed_flag;
  p.identifiable = fixed_flag || ident;
  if (fixed_flag) return p;
  p.err_cov = std::abs(jac) * err_cov;
  p.err_boot = std::abs(jac) * boot_scale * sd(boot);
  p.err_sys = std::abs(jac) * std::sqrt(sys2);
  p.err_model = std::abs(jac) * std::sqrt(model2);
  // Two estimates of the same statistical variance: their mean; but when
  // they disagree by more than a factor 2 (a nonlinear fit, or a covariance
  // from a pseudo-inverse) the larger.
  double stat = p.err_cov;
  if (p.err_boot > 0) {
    const double lo = std::min(p.err_cov, p.err_boot), hi = std::max(p.err_cov, p.err_boot);
    stat = hi > 2 * lo ? hi : std::sqrt(0.5 * (p.err_cov * p.err_cov + p.err_boot * p.err_boot));
  }
  p.err = std::sqrt(stat * stat + p.err_sys * p.err_sys + p.err_model * p.err_model);
  if (!std::isfinite(p.err)) p.identifiable = false;
  return p;
}

// --- stage 1b: the master curves' flexibility and the correction to scaling,
// chosen by the data. Each candidate number of knots is refitted from the
// multi-start optimum and from its FitSpec::search next best (knots
// re-placed, curves carried over, polished twice), and keeps the best; each
// of these bases is also refitted with the correction, first from one
// exponent w, and the most promising of these from three
// (refit_with_correction). Each fit
// is scored by the corrected Akaike criterion
//   AICc = chi2 + 2 k + 2 k (k + 1) / (n - k - 1)   (k free parameters, n points):
// as flexible as the data ask, no more. Knots and correction are chosen
// together (choosing the knots first, without the correction, and adding it
// after could leave both in a worse optimum).
struct Candidate {
  Core core;
  double aicc = INFINITY;
};

double aicc_of(double cost, double k, std::size_t n) {
  const double nd = static_cast<double>(n);
  return nd - k - 1 > 0 ? 2 * cost + 2 * k + 2 * k * (k + 1) / (nd - k - 1) : INFINITY;
}

// base refitted with K knots (no correction).
bool refit_knots(const Core& base, int K, Core& out) {
  out = base;
  out.knots = K;
  State st = base.best;
  for (int pass = 0; pass < 2; ++pass) {
    reknot(out.data, st, K);
    const Solved r = solve(out.data, st, out.fixed, out.phi_lo, out.phi_hi);
    if (!r.ok) return false;
    st = r.st;
    out.cost = r.cost;
  }
  out.best = st;
  return true;
}

// How many knot counts, the best of the screen, get the full refit with the
// correction; the exponent w the screen starts from.
constexpr std::size_t kScreenedKept = 3;
constexpr double kScreenW = 0.6;

// c with the correction switched on into t, solved from the exponent w0 and
// c = 0 (so no worse than c itself), knots kept.
Solved solve_with_correction(const Core& c, double w0, Core& t) {
  t = c;
  t.fixed.no_correction = false;
  State st = c.best;
  st.w = w0;
  for (auto& b : st.blocks) b.corr = 0.0;
  return solve(t.data, st, t.fixed, t.phi_lo, t.phi_hi);
}

// The screen of choose_model: one solve, from w = kScreenW.
bool screen_correction(const Core& c, Core& out) {
  const Solved r = solve_with_correction(c, kScreenW, out);
  if (!r.ok) return false;
  out.best = r.st;
  out.cost = r.cost;
  return true;
}

// c refitted with the correction from w = 0.3, kScreenW and 1: knots kept,
// then re-placed and polished; the best of the six (re-placing the knots can
// land in a worse optimum). screened, if given, is c's screen: the third of
// the six (w = kScreenW, knots kept), not solved again. Returns whether any
// converged.
bool refit_with_correction(const Core& c, const Core* screened, Core& out) {
  bool any = false;
  auto consider = [&](const Core& t, const Solved& r) {
    if (!r.ok || (any && r.cost >= out.cost)) return;
    out = t;
    out.best = r.st;
    out.cost = r.cost;
    any = true;
  };
  if (screened) {
    out = *screened;
    any = true;
  }
  for (double w0 : {0.3, kScreenW, 1.0}) {
    Core t;
    Solved r;
    if (screened && w0 == kScreenW) {
      t = *screened;
      r = {screened->best, screened->cost, true};
    } else {
      r = solve_with_correction(c, w0, t);
      if (!r.ok) continue;
      consider(t, r);
    }
    Core u = t;
    reknot(u.data, r.st, u.knots);
    consider(u, solve(u.data, r.st, u.fixed, u.phi_lo, u.phi_hi));
  }
  return any;
}

// Returns whether the correction was kept; c becomes the chosen fit.
template <class FreeParameters>
bool choose_model(Core& c, const std::vector<int>& knots, std::size_t n, std::size_t observables,
                  FreeParameters free_parameters, Corrections corrections, const std::vector<Core>& runners_up,
                  FitResult& res, std::vector<ScoredModel>& considered) {
  Candidate plain, corrected;
  std::vector<Candidate> fitted, seeds;
  std::vector<Candidate> corrected_at(knots.size());  // the best with the correction, per knot count
  const double k_corr = static_cast<double>(observables + 1);  // a c per observable, one w
  for (int K : knots) {
    // From the multi-start optimum and from its runners-up (FitSpec::search):
    // from one optimum alone a knot count can end in a poorer minimum, and
    // which one can hang on round-off. The count keeps its best fit; each
    // distinct fit is a base for the correction's screen below.
    Candidate t;
    bool have = false;
    auto from_base = [&](const Core& base) {
      Candidate u;
      if (K == base.knots) {
        u.core = base;
      } else if (!refit_knots(base, K, u.core)) {
        return;
      }
      for (const Candidate& b : seeds)  // the same optimum again: no new base
        if (b.core.knots == K && std::abs(b.core.cost - u.core.cost) <= 1e-6 * b.core.cost) return;
      if (!have || u.core.cost < t.core.cost) t.core = u.core, have = true;
      seeds.push_back(std::move(u));
    };
    from_base(c);
    for (const Core& base : runners_up) from_base(base);
    if (!have) continue;  // no base refitted at K
    t.aicc = aicc_of(t.core.cost, static_cast<double>(free_parameters(K)), n);
    if (knots.size() > 1) res.knot_scan.push_back({K, t.aicc, NAN});
    if (t.aicc < plain.aicc) plain = t;
    fitted.push_back(std::move(t));
  }
  // The correction at every number of knots: a correction may take the
  // place of several knots (on the decisive table, S: 12 knots with it have
  // an AICc 49 below the best without, at 20 knots, whose neighbours were all
  // that had been tried). Each is screened by one solve (w = 0.6, c = 0,
  // knots kept); the kScreenedKept best of the screen get the full refit
  // (three w, knots re-placed), which costs six solves.
  if (corrections != Corrections::off && std::isfinite(plain.aicc)) {
    auto record = [&](const Candidate& u) {
      for (auto& k : res.knot_scan)
        if (k.knots == u.core.knots && !(k.aicc_corrected <= u.aicc)) k.aicc_corrected = u.aicc;
      if (u.aicc < corrected.aicc) corrected = u;
      for (std::size_t i = 0; i < knots.size(); ++i)
        if (knots[i] == u.core.knots && u.aicc < corrected_at[i].aicc) corrected_at[i] = u;
    };
    // Screened from every base of the scan, not only from each count's best
    // plain fit: the best start for the correction is not always the best
    // fit without it (on the decisive table, T in the seed's window: the
    // best fit with the correction has AICc 95.5 this way, 106.2 screened
    // only from each count's best fit without it).
    const std::vector<Candidate>& from = seeds;
    std::vector<Candidate> screen(from.size());
    std::vector<char> screen_ok(from.size());
    for (std::size_t i = 0; i < from.size(); ++i) {
      screen_ok[i] = screen_correction(from[i].core, screen[i].core);
      if (!screen_ok[i]) continue;  // its AICc stays infinite: sorted last
      screen[i].aicc = aicc_of(screen[i].core.cost, static_cast<double>(free_parameters(screen[i].core.knots)) + k_corr, n);
      record(screen[i]);
    }
    std::vector<std::size_t> order(from.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return screen[a].aicc < screen[b].aicc; });
    // The best screens get the full refit, and so does a knot count whose
    // screen failed (rare; the refit's other starts may converge).
    for (std::size_t rank = 0; rank < order.size(); ++rank) {
      const std::size_t i = order[rank];
      if (rank >= kScreenedKept && screen_ok[i]) continue;
      Candidate u;
      if (!refit_with_correction(from[i].core, screen_ok[i] ? &screen[i].core : nullptr, u.core)) continue;
      u.aicc = aicc_of(u.core.cost, static_cast<double>(free_parameters(u.core.knots)) + k_corr, n);
      record(u);
    }
  }
  if (!std::isfinite(plain.aicc)) return false;  // c stays: the multi-start optimum
  // What the model choice chose among (model_choice.h): with the correction
  // forced on, only the fits with it.
  if (corrections != Corrections::on)
    for (const Candidate& t : fitted)
      considered.push_back({headline(t.core.best), 2 * t.core.cost, static_cast<double>(free_parameters(t.core.knots)), false});
  for (const Candidate& u : corrected_at)
    if (std::isfinite(u.aicc))
      considered.push_back(
          {headline(u.core.best), 2 * u.core.cost, static_cast<double>(free_parameters(u.core.knots)) + k_corr, true});
  res.aicc_without_correction = plain.aicc;
  bool keep = false;
  if (corrections != Corrections::off) {
    res.aicc_with_correction = corrected.aicc;
    keep = std::isfinite(corrected.aicc) &&
           (corrections == Corrections::on || corrected.aicc < plain.aicc - 2.0);
    char buf[200];
    if (!std::isfinite(corrected.aicc))
      std::snprintf(buf, sizeof buf, "the fit with a correction to scaling did not converge: fitted without one");
    else
      std::snprintf(buf, sizeof buf, "correction to scaling c (r gdot)^w %s: AICc %.4g with it, %.4g without",
                    keep ? "included" : "not needed", corrected.aicc, plain.aicc);
    res.notes.push_back(buf);
  }
  c = keep ? corrected.core : plain.core;
  if (knots.size() > 1)
    res.notes.push_back("master-curve knots chosen by AICc: " + std::to_string(c.knots) + " (the smallest AICc of " +
                        std::to_string(knots.size()) + " candidates, 5 to 28" +
                        (corrections != Corrections::off ? ", each with and without the correction)" : ")"));
  return keep;
}

}  // namespace

FitResult fit_collapse(const std::vector<CollapseData>& in, const FitSpec& spec) {
  if (in.empty()) throw FitError("nothing to fit");
  const bool auto_knots = spec.knots == 0;
  if (!auto_knots && (spec.knots < 4 || spec.knots > 40)) throw FitError("knots: accepted range 4 to 40 (0: auto)");
  FitResult res;
  res.mode = spec.mode;
  const Setup setup = configure(in, spec);
  Core c;
  c.fixed = setup.fixed;
  const double phi_J_given = setup.phi_J_given;

  // Window in |phi - phi_J|: needs phi_J; a first fit without it gives it.
  double phi_J_window = phi_J_given;
  if (std::isfinite(spec.dphi_max) && !c.fixed.phi_J) {
    FitSpec first = spec;
    first.dphi_max = std::numeric_limits<double>::infinity();
    first.bootstrap = 0;
    first.windows = false;
    phi_J_window = fit_collapse(in, first).phi_J.value;
  }
  c.data = prepare(in, spec, phi_J_window);
  std::size_t n = 0;
  double phi_min = 1e9, phi_max = -1e9;
  for (const auto& d : c.data) {
    n += d.phi.size();
    for (double p : d.phi) phi_min = std::min(phi_min, p), phi_max = std::max(phi_max, p);
  }
  auto free_parameters = [&](int knots) {
    std::size_t k = c.fixed.phi_J ? 0 : 1;
    for (std::size_t o = 0; o < in.size(); ++o) {
      for (bool f : c.fixed.obs[o]) k += !f;
      k += knots - 2;
    }
    if (c.fixed.shared_ratio) k -= in.size() - 1;  // one ratio instead of one b each
    return k;
  };
  // Auto: candidates from 5 knots up while AICc is defined; the multi-start
  // fit at the largest of them up to 12, the others refitted from it.
  std::vector<int> candidates;
  for (int k : {5, 6, 8, 10, 12, 14, 17, 20, 24, 28})
    if (n > free_parameters(k) + 2) candidates.push_back(k);
  c.knots = auto_knots ? 12 : spec.knots;
  if (auto_knots && !candidates.empty())
    for (int k : candidates)
      if (k <= 12) c.knots = k;
  std::size_t n_free = free_parameters(c.knots);
  for (const auto& d : c.data)
    if (d.phi.empty()) throw FitError("no points of " + to_string(d.obs) + " in the window");
  if (n <= n_free)
    throw FitError("too few points: " + std::to_string(n) + " in the window for " + std::to_string(n_free) +
                   " parameters (" + std::to_string(c.knots - 2) + " per master curve); widen the window or use --knots");
  const double span = phi_max - phi_min;
  c.phi_lo = phi_min - 0.25 * span - 1e-6;
  c.phi_hi = phi_max + 0.25 * span + 1e-6;
  if (c.fixed.phi_J) c.phi_lo = c.phi_hi = phi_J_given;

  if (spec.search < 0 || spec.search > 8) throw FitError("search: accepted range 0 to 8");
  std::vector<Core> runners_up;
  const std::size_t wanted = auto_knots ? static_cast<std::size_t>(spec.search) : 0;
  if (!fit_core(c, setup.given, phi_J_given, wanted, wanted > 0 ? &runners_up : nullptr))
    throw FitError("the fit did not converge from any start");
  const std::vector<int> knots = auto_knots ? candidates : std::vector<int>{c.knots};
  std::vector<ScoredModel> considered;
  const bool corrected =
      choose_model(c, knots, n, in.size(), free_parameters, spec.corrections, runners_up, res, considered);
  n_free = free_parameters(c.knots) + (corrected ? in.size() + 1 : 0);
  res.knots = c.knots;
  res.n_points = n;
  res.n_params = n_free;
  res.chi2 = 2.0 * c.cost;
  const double dof = static_cast<double>(n - n_free);
  res.chi2_per_dof = res.chi2 / dof;
  res.aic = res.chi2 + 2.0 * n_free;

  CovarianceStage cov = covariance_stage(c, res.chi2_per_dof);
  res.notes.insert(res.notes.end(), cov.notes.begin(), cov.notes.end());
  std::vector<bool>& ident = cov.ident;
  // phi_J needs points on both sides of it.
  if (!c.fixed.phi_J) {
    const bool below = phi_min < c.best.phi_J, above = phi_max > c.best.phi_J;
    if (!below || !above) {
      ident[kPhiJSlot] = false;
      res.notes.push_back("all points lie on one side of phi_J: phi_J is not identifiable");
    }
    if (c.best.phi_J <= c.phi_lo + 1e-9 || c.best.phi_J >= c.phi_hi - 1e-9) {
      ident[kPhiJSlot] = false;
      res.notes.push_back("phi_J ran to the edge of the allowed range: not identifiable from these data");
    }
  }

  const std::vector<double> best_h = headline(c.best);
  const std::vector<Mask> windows = spec.windows ? systematic_windows(c, n_free) : std::vector<Mask>{};
  const auto window_h = refit_windows(c.data, c, windows);
  const BootstrapStage boot = bootstrap_stage(c, windows, spec, best_h.size());
  // The bootstrap resamples from the table's error bars; where the residuals
  // are larger than those (chi2/dof > 1) its spreads are scaled as the
  // covariance's is (else the mean of the two errors would undo that scaling
  // by half, and the windows' expected statistical moves would be too small).
  const double boot_scale = std::sqrt(std::max(1.0, res.chi2_per_dof));
  std::vector<double> sys2 = systematic_variance(best_h, windows, window_h, boot, boot_scale, cov.err, n);
  const BoundRefit bound = bound_sensitivity(c);
  const std::vector<double>& bound_move = bound.move;
  for (std::size_t h = 0; h < bound_move.size(); ++h) sys2[h] += bound_move[h] * bound_move[h];
  // The model choice's own uncertainty (model_choice.h).
  std::vector<bool> corrected_only(best_h.size(), false);
  for (std::size_t o = 0; o < c.data.size(); ++o) corrected_only[slot(o, kCorr)] = true;
  corrected_only[w_slot(c.data.size())] = true;
  const std::vector<double> model2 =
      considered.size() > 1 ? model_choice_variance(considered, best_h, corrected, corrected_only, n)
                            : std::vector<double>(best_h.size(), 0.0);
  if (considered.size() > 1) {
    const std::vector<double> weight = akaike_weights(considered, n);
    double chosen_weight = 0;
    for (std::size_t i = 0; i < considered.size(); ++i)
      if (considered[i].values == best_h) chosen_weight = std::max(chosen_weight, weight[i]);
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "model choice: %zu candidate master curves, the chosen one's Akaike weight %.2f; each error bar "
                  "includes the weighted spread over them (err_model; phi_J: %.2g)",
                  considered.size(), chosen_weight, std::sqrt(model2[kPhiJSlot]));
    res.notes.push_back(buf);
  }

  // --- assemble ------------------------------------------------------------
  auto make = [&](std::size_t h, const std::string& name, double value, double jac, bool fixed_flag) {
    return make_param(name, value, jac, fixed_flag, ident[h], cov.err[h], boot.headline[h], boot_scale, sys2[h],
                      model2[h]);
  };
  res.phi_J = make(kPhiJSlot, "phi_J", c.best.phi_J, 1.0, c.fixed.phi_J);
  if (c.fixed.shared_ratio) {
    // Its covariance error from var(1/alpha), its bootstrap, windows, model
    // choice and bound parts from the derived slot, as for any parameter.
    res.alpha = make(alpha_slot(c.data.size()), "alpha", 1.0 / c.best.ratio, 1.0, false);
  }
  res.identifiable = res.phi_J.identifiable;
  for (std::size_t o = 0; o < c.data.size(); ++o) {
    const Block& b = c.best.blocks[o];
    const ExponentNames nm = exponent_names(c.data[o].obs);
    ObservableFit f;
    f.observable = c.data[o].obs;
    f.params.push_back(make(slot(o, kA), nm.phi, b.a, 1.0, c.fixed.obs[o][kA]));
    f.params.push_back(make(slot(o, kB), nm.gamma, b.b, 1.0, c.fixed.obs[o][kB]));
    // An exponent that ran to its bound is not determined by the data: its
    // covariance error would be a statement about the bound.
    auto at_bound = [](double v, double lo, double hi) { return v <= lo * (1 + 1e-6) || v >= hi * (1 - 1e-6); };
    if (!c.fixed.obs[o][kA] && at_bound(b.a, 0.2, 20.0)) {
      f.params[0].identifiable = false;
      res.notes.push_back(std::string(nm.phi) + " ran to the edge of its allowed range (0.2 to 20): not identifiable from these data");
    }
    if (!c.fixed.obs[o][kB] && !c.fixed.shared_ratio && at_bound(b.b, 0.02, 3.0)) {
      f.params[1].identifiable = false;
      res.notes.push_back(std::string(nm.gamma) + " ran to the edge of its allowed range (0.02 to 3): not identifiable from these data");
    }
    f.params.push_back(make(slot(o, kLnA), "A", std::exp(b.lnA), std::exp(b.lnA), c.fixed.obs[o][kLnA]));
    f.params.push_back(make(slot(o, kLnR), "rate_scale", std::exp(b.lnr), std::exp(b.lnr), c.fixed.obs[o][kLnR]));
    if (!c.fixed.no_correction) f.params.push_back(make(slot(o, kCorr), "correction", b.corr, 1.0, false));
    if (!f.params[0].identifiable || !f.params[1].identifiable) {
      // A degenerate collapse: phi_J's error bar means nothing either.
      if (!res.phi_J.fixed && res.phi_J.identifiable) {
        res.phi_J.identifiable = false;
        res.notes.push_back("phi_J is not identifiable when an exponent is not");
      }
    }
    for (const auto& p : f.params) res.identifiable = res.identifiable && p.identifiable;
    f.knots = c.data[o].spline->knots();
    f.spline = knot_values(b, c.data[o]);
    f.band_jammed = master_curve_band(c, o, boot.states, 1, boot_scale);
    f.band_unjammed = master_curve_band(c, o, boot.states, -1, boot_scale);
    f.n_points = c.data[o].phi.size();
    f.used = c.data[o].index;
    const Asymptotes as = asymptotes(f.observable);
    for (std::size_t i = 0; i < c.data[o].phi.size(); ++i) {
      const double model = log_collapse_model(c.best.phi_J, b.a, b.b, b.lnA, b.lnr, b.corr, c.best.w, c.data[o].phi[i],
                                              c.data[o].ln_gdot[i], as, *c.data[o].spline, f.spline.data());
      const double out = (c.data[o].ln_x[i] - model) * c.data[o].inv_sigma[i];
      f.residuals.push_back(out);
      f.chi2 += out * out;
    }
    res.fits.push_back(std::move(f));
  }
  if (!c.fixed.no_correction) {
    res.correction_exponent = make(w_slot(c.data.size()), "correction_exponent", c.best.w, 1.0, false);
    if (c.best.w <= kCorrectionExponentMin * (1 + 1e-6) || c.best.w >= kCorrectionExponentMax * (1 - 1e-6)) {
      res.correction_exponent->identifiable = false;
      res.notes.push_back("the correction's exponent ran to the edge of its range (0.15 to 2): not identifiable");
    }
    // An amplitude at its bound: the covariance there does not measure its
    // error, nor, through it, the exponents'; the refit with a wider bound
    // (bound_sensitivity) does, and says how far they moved.
    const std::vector<std::size_t> at_bound = amplitudes_at_bound(c.best, c.fixed);
    if (!at_bound.empty()) {
      std::string who;
      for (std::size_t o : at_bound) who += (who.empty() ? "" : ", ") + to_string(c.data[o].obs);
      std::string note = "the correction's amplitude for " + who + (at_bound.size() > 1 ? " ran to their bound" : " ran to its bound") + " (|c| = 50): ";
      if (bound_move.empty()) {
        note += "the refit with a wider bound failed, and the error bars understate how poorly the correction is "
                "determined";
      } else {
        char buf[96];
        std::snprintf(buf, sizeof buf, "refitted with |c| <= %g (chi2 %.4g instead of %.4g), ",
                      kBoundRelaxation * kCorrectionAmplitudeMax, 2 * bound.cost, res.chi2);
        note += buf;
        std::snprintf(buf, sizeof buf, "phi_J moved by %+.2g", bound_move[kPhiJSlot]);
        note += buf;
        for (std::size_t o = 0; o < c.data.size(); ++o) {
          const ExponentNames nm = exponent_names(c.data[o].obs);
          std::snprintf(buf, sizeof buf, ", %s by %+.2g, %s by %+.2g", nm.phi, bound_move[slot(o, kA)], nm.gamma,
                        bound_move[slot(o, kB)]);
          note += buf;
        }
        if (c.fixed.shared_ratio) {
          std::snprintf(buf, sizeof buf, ", alpha by %+.2g", bound_move[alpha_slot(c.data.size())]);
          note += buf;
        }
        note += "; each move is in its parameter's systematic error";
        if (bound.still_at_bound)
          note += " (the wider bound is reached too: the moves are a lower bound of what the data allow)";
      }
      res.notes.push_back(note);
    }
  }
  if (res.chi2_per_dof > 1) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "covariance and bootstrap errors scaled by sqrt(chi2/dof) = %.3g",
                  std::sqrt(res.chi2_per_dof));
    res.notes.push_back(buf);
  }
  // Do the observables share the joint phi_J? Each alone (a lighter
  // bootstrap: their errors only weigh the tension).
  if (in.size() > 1 && spec.consistency && !c.fixed.phi_J) {
    std::vector<PhiJConsistency::Single> single;
    for (const auto& d : in) {
      FitSpec alone = spec;
      alone.consistency = false;
      alone.shared_alpha = false;
      alone.bootstrap = std::min(spec.bootstrap, 50);
      // Only the fixes that name this observable's exponents.
      const ExponentNames nm = exponent_names(d.observable);
      alone.fixed.clear();
      for (const auto& [k, v] : spec.fixed)
        if (k == nm.phi || k == nm.gamma) alone.fixed[k] = v;
      try {
        const FitResult r = fit_collapse({d}, alone);
        single.push_back({d.observable, r.phi_J.value, r.phi_J.err, r.phi_J.identifiable, ""});
      } catch (const FitError& e) {
        single.push_back({d.observable, NAN, NAN, false, e.what()});
      }
    }
    res.consistency = include_tension(res, single);
  }
  return res;
}

double model_log_value(const FitResult& r, std::size_t k, double phi, double gdot) {
  const ObservableFit& f = r.fits.at(k);
  const ClampedSpline s(f.knots);
  const double corr = f.params.size() > 4 ? f.params[4].value : 0.0;
  const double w = r.correction_exponent ? r.correction_exponent->value : 0.0;
  return log_collapse_model(r.phi_J.value, f.params[0].value, f.params[1].value, std::log(f.params[2].value),
                            std::log(f.params[3].value), corr, w, phi, std::log(gdot), asymptotes(f.observable), s,
                            f.spline.data());
}

LocalExponent local_exponent(const CollapseData& d, double phi_J) {
  LocalExponent le;
  if (d.size() == 0) return le;
  le.phi = d.phi[0];
  for (double p : d.phi)
    if (std::abs(p - phi_J) < std::abs(le.phi - phi_J)) le.phi = p;
  std::map<double, std::pair<double, double>> x;  // gdot -> (ln X, its error) at phi
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d.phi[i] == le.phi) x[d.gdot[i]] = {std::log(d.value[i]), d.err[i] / d.value[i]};
  auto at = [&](double g) -> std::optional<std::pair<double, double>> {
    for (const auto& [gd, v] : x)
      if (std::abs(gd / g - 1) < 0.02) return v;
    return std::nullopt;
  };
  std::vector<double> errs;
  auto add = [&](double g1, double g2, std::pair<double, double> v1, std::pair<double, double> v2) {
    const double dl = std::log(g1) - std::log(g2);
    le.pairs.push_back({g1, g2});
    le.values.push_back((v1.first - v2.first) / dl);
    errs.push_back(std::hypot(v1.second, v2.second) / std::abs(dl));
  };
  const std::pair<double, double> paper[] = {{5e-7, 1.5e-6}, {1.5e-6, 5e-6}, {5e-6, 1.5e-5},
                                             {1.5e-5, 5e-5}, {5e-7, 5e-6},   {5e-6, 5e-5}};
  for (const auto& [g1, g2] : paper)
    if (const auto v1 = at(g1), v2 = at(g2); v1 && v2) add(g1, g2, *v1, *v2);
  if (le.values.size() < 2) {  // not the paper's rates: neighbouring pairs of the table's
    le.pairs.clear(), le.values.clear(), errs.clear();
    for (auto it = x.begin(); it != x.end() && std::next(it) != x.end(); ++it)
      add(it->first, std::next(it)->first, it->second, std::next(it)->second);
  }
  le.errors = errs;
  if (!le.values.empty()) {
    le.mean = std::accumulate(le.values.begin(), le.values.end(), 0.0) / le.values.size();
    le.two_sd_propagated = le.values.size() < 2;
    le.two_sd = le.two_sd_propagated ? 2.0 * errs[0] : 2.0 * sd(le.values);
  }
  return le;
}

std::vector<WindowPoint> window_scan(const CollapseData& d, const FitSpec& spec) {
  std::set<double> rates(d.gdot.begin(), d.gdot.end());
  std::vector<WindowPoint> out;
  std::vector<double> r(rates.begin(), rates.end());
  for (std::size_t k = 2; k < r.size(); ++k) {
    FitSpec s = spec;
    s.gdot_max = r[k];
    s.bootstrap = 0;
    s.windows = false;
    try {
      FitResult fr = fit_collapse({d}, s);
      // A window with fewer than two points per parameter over-fits: skip it.
      if (fr.n_points >= 2 * fr.n_params) out.push_back({r[k], std::move(fr)});
    } catch (const FitError&) {
    }
  }
  return out;
}

}  // namespace jamscale
