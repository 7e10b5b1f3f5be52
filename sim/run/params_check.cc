#include "params_check.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "dispersion.h"
#include "stability.h"

namespace jamscale {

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

std::string format_number(double x) {
  std::ostringstream os;
  os << std::setprecision(10) << x;
  return os.str();
}

std::optional<ParamError> check_law(const LawParams& law) {
  auto bad = [](double x) { return !std::isfinite(x); };
  if (!(law.delta > 0.0) || bad(law.delta)) return ParamError{"delta", format_number(law.delta), "Delta > 0"};
  if (!(law.k > 0.0) || bad(law.k)) return ParamError{"k", format_number(law.k), "k > 0"};
  if (!(law.eta >= 0.0) || bad(law.eta)) return ParamError{"eta", format_number(law.eta), "eta >= 0"};
  if (!(law.epsilon > 0.0) || bad(law.epsilon))
    return ParamError{"epsilon", format_number(law.epsilon), "epsilon > 0"};
  return std::nullopt;
}

std::optional<ParamError> check_run_params(RunParams& p, bool dt_given) {
  auto num = format_number;
  auto bad = [](double x) { return !std::isfinite(x); };
  if (p.dim < 2 || p.dim > 4) return ParamError{"dim", std::to_string(p.dim), "2, 3 or 4"};
  if (auto e = check_law(p.law)) return e;
  if (!(p.phi > 0.0 && p.phi < 1.0)) return ParamError{"phi", num(p.phi), "0 < phi < 1"};
  if (!(p.gdot > 0.0) || bad(p.gdot)) return ParamError{"gdot", num(p.gdot), "gdot > 0 (the run length is a strain)"};
  const int species = static_cast<int>(species_diameters(p.dispersion).size());
  const std::string disp = to_string(p.dispersion);
  if (p.n < 2 * species)
    return ParamError{"n", std::to_string(p.n), "N >= " + std::to_string(2 * species) + " for " + disp};
  if (p.n % species != 0)
    return ParamError{"n", std::to_string(p.n),
                      "a multiple of " + std::to_string(species) + " (equal numbers of each " + disp + " species)"};
  if (p.n > 50'000'000) return ParamError{"n", std::to_string(p.n), "N <= 5e7"};
  if (p.gr_r_max != 0.0) {
    if (!(p.gr_dr > 0.0 && p.gr_dr <= 0.5) || bad(p.gr_dr))
      return ParamError{"gr_dr", num(p.gr_dr), "0 < dr <= 0.5 (units of sigma_0)"};
    const auto sigma = make_diameters(p.dispersion, p.n);
    const double limit = 0.5 * box_side(p.dim, sigma, p.phi) - *std::max_element(sigma.begin(), sigma.end());
    if (!(p.gr_r_max >= 4.0 * p.gr_dr && p.gr_r_max < limit))
      return ParamError{"gr_r_max", num(p.gr_r_max),
                        "4 dr <= r_max < L/2 - sigma_max = " + num(limit) + " (0: no g(r)); a larger --n allows more"};
    if (!(p.gr_r_min >= 0.0 && p.gr_r_min <= p.gr_r_max - 4.0 * p.gr_dr) || bad(p.gr_r_min))
      return ParamError{"gr_r_min", num(p.gr_r_min), "0 <= r_min <= r_max - 4 dr = " + num(p.gr_r_max - 4.0 * p.gr_dr)};
  }
  // Checked whether g(r) is on or not, as a scene's [structure] always was.
  if (p.gr_every < 1 || p.gr_every > 1'000'000)
    return ParamError{"gr_every", std::to_string(p.gr_every), "1 to 1000000 measurements"};
  if (p.threads < 1 || p.threads > 256) return ParamError{"threads", std::to_string(p.threads), "1 to 256"};
  if (!(p.skin > 0.0 && p.skin <= 2.0)) return ParamError{"skin", num(p.skin), "0 < skin <= 2 (units of sigma_0)"};
  if (const auto why = check_box(p); !why.empty()) return ParamError{"n", std::to_string(p.n), why};

  if (dt_given) {
    if (!(p.dt > 0.0) || bad(p.dt)) return ParamError{"dt", num(p.dt), "dt > 0"};
  } else {
    // The paper's steps (Sec. III A), except Delta < 1: there the stiffness
    // k Delta xi^(Delta-1) diverges at grazing contact and dt = 0.2 heats the
    // system (measured at Delta = 0.5, phi = 0.84285, gdot = 5e-5, N = 500:
    // T 6.6e-6 at dt = 0.2 against 3.8e-7 at 0.1, 0.05 and 0.025; Z 1.5
    // against 3.4). 0.05 is the paper's own convergence check.
    p.dt = p.law.law == ElasticLaw::lj ? 0.01 : p.law.delta < 1.0 ? 0.05 : 0.2;
  }
  bool exact = false;
  const double bound = dt_bound(p.law, &exact);
  if (exact && p.dt >= bound)
    return ParamError{"dt", num(p.dt), "dt < " + num(bound) + " (leap-frog stability bound of one colliding pair)"};
  if (!(p.discard_strain >= 0.0) || bad(p.discard_strain))
    return ParamError{"discard_strain", num(p.discard_strain), "discard strain >= 0"};
  if (!(p.strain > p.discard_strain) || bad(p.strain))
    return ParamError{"strain", num(p.strain), "strain > discard_strain (" + num(p.discard_strain) + ")"};
  if (!(p.target_error >= 0.0 && p.target_error < 1.0))
    return ParamError{"target_error", num(p.target_error), "0 <= target error < 1 (0: off)"};
  const auto& t = p.target_observable;
  if (t != "S" && t != "P" && t != "T" && t != "Z")
    return ParamError{"target_observable", t, "S, P, T or Z"};
  if (p.sample_every < 0 || p.sample_every > 1'000'000)
    return ParamError{"sample_every", std::to_string(p.sample_every), "1 to 1000000 steps, or 0 for auto (from gdot)"};
  if (p.strain / (p.gdot * p.dt) > 1e13)
    return ParamError{"strain", num(p.strain), "at most 1e13 steps (strain / (gdot dt))"};
  return std::nullopt;
}

std::string dt_warning(const RunParams& p) {
  bool exact = false;
  const double bound = dt_bound(p.law, &exact);
  if (p.dt < 0.5 * bound) return {};
  std::ostringstream os;
  os << "dt " << p.dt << " is above half the " << (exact ? "exact" : "estimated (overlap 0.1)")
     << " single-pair stability bound " << std::setprecision(3) << bound
     << "; a grain with several contacts may go unstable";
  return os.str();
}

}  // namespace jamscale
