#include "params_schema.h"

#include <cstdio>
#include <stdexcept>

namespace jamscale {

namespace {

using K = ParamField::Kind;
using R = ParamField::Role;

// A number or integer field on a RunParams member (or a member of its law).
#define JAMSCALE_NUMBER(field, member, key, unit, kind, role, before)                                       \
  ParamField {                                                                                               \
    field, key, unit, kind, role, before, [](const RunParams& p) { return static_cast<double>(p.member); }, \
        [](RunParams& p, double v) { p.member = static_cast<decltype(p.member)>(v); }, nullptr, nullptr      \
  }

ParamField text_field(const char* name, const char* key, std::string (*get)(const RunParams&),
                      bool (*set)(RunParams&, const std::string&)) {
  ParamField f{name, key, "", K::text, R::physics, std::nullopt};
  f.text = get;
  f.set_text = set;
  return f;
}

std::vector<ParamField> make_fields() {
  std::vector<ParamField> f;
  f.push_back(JAMSCALE_NUMBER("dim", dim, "system.dim", "", K::integer, R::physics, std::nullopt));
  f.push_back(text_field(
      "dispersion", "system.dispersion", [](const RunParams& p) { return to_string(p.dispersion); },
      [](RunParams& p, const std::string& s) {
        const auto d = parse_dispersion(s);
        if (d) p.dispersion = *d;
        return d.has_value();
      }));
  f.push_back(text_field(
      "law", "contact.law", [](const RunParams& p) { return to_string(p.law.law); },
      [](RunParams& p, const std::string& s) {
        const auto l = parse_law(s);
        if (l) p.law.law = *l;
        return l.has_value();
      }));
  f.push_back(JAMSCALE_NUMBER("delta", law.delta, "contact.delta", "", K::number, R::physics, std::nullopt));
  f.push_back(text_field(
      "damping", "contact.damping", [](const RunParams& p) { return to_string(p.law.damping); },
      [](RunParams& p, const std::string& s) {
        const auto d = parse_damping(s);
        if (d) p.law.damping = *d;
        return d.has_value();
      }));
  // Units (docs/model.md): m = sigma_0 = 1 and k = 1 (epsilon = 1 for LJ),
  // so t_0 = sqrt(m sigma_0^(1-Delta) / k).
  f.push_back(JAMSCALE_NUMBER("k", law.k, "contact.k", "m sigma_0^(1-Delta) / t_0^2", K::number, R::physics, std::nullopt));
  f.push_back(JAMSCALE_NUMBER("eta", law.eta, "contact.eta", "m / t_0 (linear), m / (t_0 sigma_0^(1/2)) (hertz)", K::number, R::physics, std::nullopt));
  f.push_back(JAMSCALE_NUMBER("epsilon", law.epsilon, "contact.epsilon", "m sigma_0^2 / t_0^2", K::number, R::physics, std::nullopt));
  f.push_back(JAMSCALE_NUMBER("phi", phi, "grid.phi", "", K::number, R::physics, std::nullopt));
  f.push_back(JAMSCALE_NUMBER("gdot", gdot, "grid.gdot", "1 / t_0", K::number, R::physics, std::nullopt));
  f.push_back(JAMSCALE_NUMBER("n", n, "system.n", "grains", K::integer, R::physics, std::nullopt));
  f.push_back(JAMSCALE_NUMBER("dt", dt, "run.dt", "t_0", K::number, R::physics, std::nullopt));
  f.push_back(JAMSCALE_NUMBER("strain", strain, "run.strain", "", K::number, R::physics, std::nullopt));
  f.push_back(JAMSCALE_NUMBER("discard_strain", discard_strain, "run.discard_strain", "", K::number, R::physics, std::nullopt));
  f.push_back(JAMSCALE_NUMBER("target_error", target_error, "run.target_error", "relative", K::number, R::physics, std::nullopt));
  f.push_back(text_field(
      "target_observable", "run.target_observable", [](const RunParams& p) { return p.target_observable; },
      [](RunParams& p, const std::string& s) {
        const bool ok = s == "T" || s == "S" || s == "P" || s == "Z";
        if (ok) p.target_observable = s;
        return ok;
      }));
  f.push_back(JAMSCALE_NUMBER("seed", seed, "run.seed", "", K::integer, R::physics, std::nullopt));
  f.push_back(JAMSCALE_NUMBER("sample_every", sample_every, "run.sample_every", "steps", K::integer, R::physics, std::nullopt));
  f.push_back(JAMSCALE_NUMBER("skin", skin, "run.skin", "sigma_0", K::number, R::physics, std::nullopt));
  // Point files before these were recorded: the one thread they ran with,
  // and g(r) settings unknown (NaN: inputs_mismatch does not compare them).
  f.push_back(JAMSCALE_NUMBER("threads", threads, "", "", K::integer, R::how, 1.0));
  f.push_back(JAMSCALE_NUMBER("gr_r_max", gr_r_max, "structure.r_max", "sigma_0", K::number, R::structure, NAN));
  f.push_back(JAMSCALE_NUMBER("gr_dr", gr_dr, "structure.dr", "sigma_0", K::number, R::structure, 0.01));
  f.push_back(JAMSCALE_NUMBER("gr_r_min", gr_r_min, "structure.r_min", "sigma_0", K::number, R::structure, 0.0));
  f.push_back(JAMSCALE_NUMBER("gr_every", gr_every, "structure.every", "measurements", K::integer, R::structure, 10.0));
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
