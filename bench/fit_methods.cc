// Collapse methods side by side on synthetic tables with a known truth
// (fit/synthetic.h): our spline collapse (Ceres, fit/collapse.h), the
// two-point local exponents of Eqs. (eq20)-(eq21) (given the true phi_J, at
// the table's phi nearest to it), and the Houdayer-Hartmann quality function
// minimised by Nelder-Mead (fit/quality_collapse.h).
//
// Run: build/bench/fit_methods OUTDIR [replicas]   (scripts/bench draws the charts)
// Writes OUTDIR/methods_{noise,window,nphi,stability}.dat, one row per
// (condition, method):
//   x method bias_phiJ rms_phiJ bias_yg rms_yg cover_phiJ cover_yg
//   fail_converge fail_wrong fail_cover cpu_ms label
// method: 0 spline collapse, 1 quality function + Nelder-Mead, 2 local
// exponents. cover_*: fraction of converged fits whose 1-sigma interval holds
// the truth. fail_wrong: |phi_J - truth| > 0.01 or |y_gamma - truth| > 0.1.
// fail_cover: not wrong, but the truth lies beyond 2 error bars.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <initializer_list>
#include <random>
#include <string>
#include <vector>

#include "collapse.h"
#include "synthetic.h"
#include "quality_collapse.h"

namespace {

using namespace jamscale;

struct Condition {
  std::string label;
  double x;                 // the swept value, for the chart's axis
  double noise = 0.02;      // relative noise (= the error bars)
  double phi_lo = 0.80, phi_hi = 0.88, phi_step = 0.01;
  double decades = 3.0;     // gdot from 1e-3 down by this many decades
  double correction = 0.0;  // X (1 + c |phi - phi_J|^(1/2)): corrections to scaling
};

struct Outcome {
  bool converged = false;
  double phi_J = 0, err_phi_J = 0, y_gamma = 0, err_y_gamma = 0;
  double seconds = 0;
};

CollapseData table(const synthetic::Truth& t, const Condition& c, unsigned seed) {
  CollapseData d = synthetic::make_table(t, c.noise, c.noise, seed, c.phi_lo, c.phi_hi, c.phi_step);
  CollapseData out;
  out.observable = d.observable;
  const double gdot_min = 1e-3 * std::pow(10.0, -c.decades) * (1 - 1e-9);
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d.gdot[i] < gdot_min) continue;
    const double corr = 1.0 + c.correction * std::sqrt(std::abs(d.phi[i] - t.phi_J));
    out.phi.push_back(d.phi[i]);
    out.gdot.push_back(d.gdot[i]);
    out.value.push_back(d.value[i] * corr);
    out.err.push_back(d.err[i] * corr);
  }
  return out;
}

Outcome timed(const std::function<Outcome()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  Outcome o = f();
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

Outcome spline(const CollapseData& d) {
  FitSpec s;
  s.bootstrap = 0;
  s.windows = false;
  Outcome o;
  try {
    const FitResult r = fit_collapse({d}, s);
    const FitParam* yg = r.find("y_gamma");
    o.converged = r.converged && r.identifiable;
    o.phi_J = r.phi_J.value;
    o.err_phi_J = r.phi_J.err;
    o.y_gamma = yg->value;
    o.err_y_gamma = yg->err;
  } catch (const FitError&) {
  }
  return o;
}

Outcome quality(const CollapseData& d) {
  QualitySpec s;  // the same start as the spline fit's first: mean field, middle of the phi range
  s.phi_J0 = 0.84;
  s.a0 = 1.0;
  s.b0 = 1.0 / 3.0;
  const QualityFit r = fit_quality(d, s);
  Outcome o;
  o.converged = r.converged;
  o.phi_J = r.phi_J;
  o.err_phi_J = r.err_phi_J;
  o.y_gamma = r.b;
  o.err_y_gamma = r.err_b;
  return o;
}

Outcome local(const CollapseData& d, double phi_J) {
  const LocalExponent le = local_exponent(d, phi_J);
  Outcome o;
  o.converged = !le.values.empty();
  o.phi_J = phi_J;  // given, not fitted
  o.y_gamma = le.mean;
  o.err_y_gamma = 0.5 * le.two_sd;
  return o;
}

void sweep(const std::string& path, const std::vector<Condition>& conds, int replicas) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    std::perror(path.c_str());
    std::exit(1);
  }
  std::fprintf(f, "# x method bias_phiJ rms_phiJ bias_yg rms_yg cover_phiJ cover_yg fail_converge fail_wrong "
                  "fail_cover cpu_ms label\n");
  const synthetic::Truth t;
  for (const Condition& c : conds) {
    for (int m = 0; m < 3; ++m) {
      double b_p = 0, r_p = 0, b_y = 0, r_y = 0, cpu = 0;
      int conv = 0, cov_p = 0, cov_y = 0, wrong = 0, nocover = 0;
      for (int k = 0; k < replicas; ++k) {
        const CollapseData d = table(t, c, 5000 + 17 * k);
        const Outcome o = timed([&] { return m == 0 ? spline(d) : m == 1 ? quality(d) : local(d, t.phi_J); });
        cpu += o.seconds;
        if (!o.converged) continue;
        ++conv;
        const double dp = o.phi_J - t.phi_J, dy = o.y_gamma - t.b;
        b_p += dp;
        r_p += dp * dp;
        b_y += dy;
        r_y += dy * dy;
        cov_p += m == 2 || std::abs(dp) <= o.err_phi_J;
        cov_y += std::abs(dy) <= o.err_y_gamma;
        const bool is_wrong = std::abs(dp) > 0.01 || std::abs(dy) > 0.1;
        wrong += is_wrong;
        nocover += !is_wrong && (std::abs(dy) > 2 * o.err_y_gamma || (m != 2 && std::abs(dp) > 2 * o.err_phi_J));
      }
      const double n = std::max(1, conv);
      std::fprintf(f, "%g %d %.6g %.6g %.6g %.6g %.4f %.4f %.4f %.4f %.4f %.4g \"%s\"\n", c.x, m, b_p / n,
                   std::sqrt(r_p / n), b_y / n, std::sqrt(r_y / n), cov_p / n, cov_y / n,
                   1.0 - static_cast<double>(conv) / replicas, wrong / static_cast<double>(replicas),
                   nocover / static_cast<double>(replicas), 1e3 * cpu / replicas, c.label.c_str());
      std::fflush(f);
    }
    std::fprintf(stderr, "  %s: %s done\n", path.c_str(), c.label.c_str());
  }
  std::fclose(f);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: fit_methods OUTDIR [replicas]\n");
    return 2;
  }
  const std::string dir = argv[1];
  const int replicas = argc > 2 ? std::atoi(argv[2]) : 16;

  // One sweep: the baseline condition with one field set to each value.
  auto one_field = [&](const char* name, double Condition::*field, std::initializer_list<double> values,
                       double (*axis)(double)) {
    std::vector<Condition> conds;
    for (double v : values) {
      Condition c{std::string(name) + " " + std::to_string(v), axis(v)};
      c.*field = v;
      conds.push_back(c);
    }
    sweep(dir + "/methods_" + name + ".dat", conds, replicas);
  };
  auto same = [](double v) { return v; };
  one_field("noise", &Condition::noise, {0.005, 0.01, 0.02, 0.05, 0.1}, same);
  one_field("window", &Condition::decades, {1.0, 1.5, 2.0, 2.5, 3.0}, same);
  one_field("nphi", &Condition::phi_step, {0.04, 0.02, 0.01, 0.005, 0.0025},
            [](double step) { return std::round(0.08 / step) + 1; });  // axis: the number of phi values

  std::vector<Condition> stab;
  auto add = [&](const std::string& label, auto&& tweak) {
    Condition c{label, static_cast<double>(stab.size())};
    tweak(c);
    stab.push_back(c);
  };
  add("baseline", [](Condition&) {});
  add("below phi_J only", [](Condition& c) { c.phi_hi = 0.84; });
  add("above phi_J only", [](Condition& c) { c.phi_lo = 0.85; });
  add("corrections c=1", [](Condition& c) { c.correction = 1.0; });
  add("corrections c=3", [](Condition& c) { c.correction = 3.0; });
  add("noise 10%", [](Condition& c) { c.noise = 0.1; });
  add("1 decade of gdot", [](Condition& c) { c.decades = 1.0; });
  add("3 phi values", [](Condition& c) { c.phi_step = 0.04; });
  sweep(dir + "/methods_stability.dat", stab, replicas);
  return 0;
}
