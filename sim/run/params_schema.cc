#include "params_schema.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <type_traits>

namespace jamscale {

namespace {

using K = ParamField::Kind;
using R = ParamField::Role;

ParamField described(const char* name, const char* key, const char* unit, const char* help, K kind, R role,
                     std::optional<double> before) {
  ParamField f;
  f.name = name;
  f.scene_key = key;
  f.unit = unit;
  f.help = help;
  f.kind = kind;
  f.role = role;
  f.before_recorded = before;
  return f;
}

// A number or integer field on a RunParams member (or a member of its law).
// An integer's lo and hi are what its member holds.
#define JAMSCALE_NUMBER(field, member, key, unit, kind, role, before, help)                                     \
  [] {                                                                                                         \
    using M = decltype(RunParams::member);                                                                     \
    ParamField f = described(field, key, unit, help, kind, role, before);                                      \
    f.number = [](const RunParams& p) { return static_cast<double>(p.member); };                              \
    f.set_number = [](RunParams& p, double v) { p.member = static_cast<M>(v); };                              \
    if constexpr (std::is_integral_v<M>) {                                                                     \
      f.lo = static_cast<std::int64_t>(std::numeric_limits<M>::min());                                        \
      f.hi = static_cast<std::uint64_t>(std::numeric_limits<M>::max());                                       \
      f.integer = [](const RunParams& p) { return static_cast<std::int64_t>(p.member); };                     \
      f.set_integer = [](RunParams& p, std::int64_t v) { p.member = static_cast<M>(v); };                     \
    }                                                                                                          \
    return f;                                                                                                  \
  }()

ParamField text_field(const char* name, const char* key, const char* help, const char* choices,
                      std::string (*get)(const RunParams&), bool (*set)(RunParams&, const std::string&)) {
  ParamField f = described(name, key, "", help, K::text, R::physics, std::nullopt);
  f.choices = choices;
  f.text = get;
  f.set_text = set;
  return f;
}

// A name field on the enum member that MEMBER reaches (a generic lambda), read by PARSE and
// written by to_string.
template <auto member, auto parse>
ParamField name_field(const char* name, const char* key, const char* help, const char* choices) {
  return text_field(
      name, key, help, choices, [](const RunParams& p) { return to_string(member(p)); },
      [](RunParams& p, const std::string& s) {
        const auto v = parse(s);
        if (v) member(p) = *v;
        return v.has_value();
      });
}

std::vector<ParamField> make_fields() {
  std::vector<ParamField> f;
  f.push_back(JAMSCALE_NUMBER("dim", dim, "system.dim", "", K::integer, R::physics, std::nullopt,
                              "Spatial dimension D: 2, 3 or 4"));
  f.push_back(name_field<[](auto& p) -> auto& { return p.dispersion; }, parse_dispersion>(
      "dispersion", "system.dispersion",
      "Diameters: poly (0.7, 0.8, 0.9, 1.0, N/4 each), bi (5/7 and 1, N/2 each), mono (1)", "poly, bi or mono"));
  f.push_back(name_field<[](auto& p) -> auto& { return p.law.law; }, parse_law>(
      "law", "contact.law",
      "Elastic contact law: 'power' = k xi^Delta, Eq. (elastic:force); 'lj' = repulsive Lennard-Jones cut at "
      "sigma_ij, Eq. (repLJ)",
      "power or lj"));
  f.push_back(JAMSCALE_NUMBER("delta", law.delta, "contact.delta", "", K::number, R::physics, std::nullopt,
                              "Exponent Delta of the power law (> 0; 1 = linear spring, 1.5 = Hertz)"));
  f.push_back(name_field<[](auto& p) -> auto& { return p.law.damping; }, parse_damping>(
      "damping", "contact.damping",
      "Dashpot: 'linear' f_vis = -eta v_n, Eq. (dis:lin); 'hertz' f_vis = -eta sqrt(xi) v_n, Eq. (dis:her)",
      "linear or hertz"));
  // Units (docs/model.md): m = sigma_0 = 1 and k = 1 (epsilon = 1 for LJ),
  // so t_0 = sqrt(m sigma_0^(1-Delta) / k).
  f.push_back(JAMSCALE_NUMBER("k", law.k, "contact.k", "m sigma_0^(1-Delta) / t_0^2", K::number, R::physics,
                              std::nullopt, "Spring constant k of the power law (> 0; the unit of force, k = 1)"));
  f.push_back(JAMSCALE_NUMBER("eta", law.eta, "contact.eta", "m / t_0 (linear), m / (t_0 sigma_0^(1/2)) (hertz)",
                              K::number, R::physics, std::nullopt,
                              "Viscous constant eta (>= 0); eta = 1 gives restitution e = 0.043 for the linear "
                              "model, eta = 0.018 gives e = 0.96"));
  f.push_back(JAMSCALE_NUMBER("epsilon", law.epsilon, "contact.epsilon", "m sigma_0^2 / t_0^2", K::number,
                              R::physics, std::nullopt, "Energy scale epsilon of the LJ law (> 0; the unit of energy)"));
  f.push_back(JAMSCALE_NUMBER("phi", phi, "grid.phi", "", K::number, R::physics, std::nullopt,
                              "Packing fraction phi, sum of ball volumes / box volume (0 < phi < 1)"));
  f.push_back(JAMSCALE_NUMBER("gdot", gdot, "grid.gdot", "1 / t_0", K::number, R::physics, std::nullopt,
                              "Shear rate gdot (> 0), in inverse time units"));
  f.push_back(JAMSCALE_NUMBER("n", n, "system.n", "grains", K::integer, R::physics, std::nullopt,
                              "Number of particles N (a multiple of the number of species, at most 5e7)"));
  f.push_back(JAMSCALE_NUMBER("dt", dt, "run.dt", "t_0", K::number, R::physics, std::nullopt,
                              "Time step (default 0.2, or 0.01 for the LJ law, as in the paper; 0.05 for Delta < 1, "
                              "where 0.2 heats the system)"));
  f.push_back(JAMSCALE_NUMBER("strain", strain, "run.strain", "", K::number, R::physics, std::nullopt,
                              "Total strain gdot t to run; with a target error, the strain cap"));
  f.push_back(JAMSCALE_NUMBER("discard_strain", discard_strain, "run.discard_strain", "", K::number, R::physics,
                              std::nullopt,
                              "Strain discarded as transient at least (more if the automated test finds more)"));
  f.push_back(JAMSCALE_NUMBER("target_error", target_error, "run.target_error", "relative", K::number, R::physics,
                              std::nullopt,
                              "Stop once the relative standard error of the target observable is below this (0: off)"));
  f.push_back(text_field(
      "target_observable", "run.target_observable", "Observable for the target error: S, P, T or Z",
      "S, P, T or Z", [](const RunParams& p) { return p.target_observable; },
      [](RunParams& p, const std::string& s) {
        const bool ok = s == "T" || s == "S" || s == "P" || s == "Z";
        if (ok) p.target_observable = s;
        return ok;
      }));
  f.push_back(JAMSCALE_NUMBER("seed", seed, "run.seed", "", K::integer, R::physics, std::nullopt,
                              "Random seed, 0 to 2^64-1 (same inputs and seed give identical results)"));
  f.push_back(JAMSCALE_NUMBER("sample_every", sample_every, "run.sample_every", "steps", K::integer, R::physics,
                              std::nullopt,
                              "Steps between measurements, 0 to 1000000 (0: auto, from gdot: every 10 steps above "
                              "gdot = 3.1e-5, 30 at 1e-5, 110 at 1e-6; 10 with g(r))"));
  f.push_back(JAMSCALE_NUMBER("skin", skin, "run.skin", "sigma_0", K::number, R::physics, std::nullopt,
                              "Verlet-list skin, units of sigma_0 (0 < skin <= 2)"));
  // Point files before these were recorded: the one thread they ran with,
  // and g(r) settings unknown (NaN: inputs_mismatch does not compare them).
  f.push_back(JAMSCALE_NUMBER("threads", threads, "", "", K::integer, R::how, 1.0,
                              "Threads for the pair loop and the update, 1 to 256 (same physics to round-off; pays "
                              "from N ~ 10^4)"));
  f.push_back(JAMSCALE_NUMBER("gr_r_max", gr_r_max, "structure.r_max", "sigma_0", K::number, R::structure, NAN,
                              "Range of g(r), units of sigma_0 (below L/2 - sigma_max; 2.5 where g(r) is taken "
                              "without it)"));
  f.push_back(JAMSCALE_NUMBER("gr_dr", gr_dr, "structure.dr", "sigma_0", K::number, R::structure, 0.01,
                              "Bin width of g(r), units of sigma_0 (0 < dr <= 0.5)"));
  f.push_back(JAMSCALE_NUMBER("gr_r_min", gr_r_min, "structure.r_min", "sigma_0", K::number, R::structure, 0.0,
                              "First bin's lower edge, units of sigma_0: fine bins over the first peak only (no S(k) "
                              "then; Z and P from g(r) assume no pair closer)"));
  f.push_back(JAMSCALE_NUMBER("gr_every", gr_every, "structure.every", "measurements", K::integer, R::structure,
                              10.0,
                              "Measurements between g(r) configurations, 1 to 1000000 (each costs a neighbour search "
                              "out to the range of g(r))"));
  return f;
}

#undef JAMSCALE_NUMBER

}  // namespace

std::string ParamField::shown(const RunParams& p) const {
  if (kind == Kind::text) return text(p);
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", number(p));
  return buf;
}

bool ParamField::same(const RunParams& a, const RunParams& b) const {
  return kind == Kind::text ? text(a) == text(b) : number(a) == number(b);
}

std::string ParamField::scene_table() const { return scene_key.substr(0, scene_key.find('.')); }

std::string ParamField::scene_name() const {
  const auto dot = scene_key.find('.');
  return dot == std::string::npos ? "" : scene_key.substr(dot + 1);
}

const std::vector<ParamField>& param_fields() {
  static const std::vector<ParamField> fields = make_fields();
  return fields;
}

const ParamField& param_field(const std::string& name) {
  for (const auto& f : param_fields())
    if (f.name == name) return f;
  throw std::out_of_range("no state point input named " + name);
}

}  // namespace jamscale
