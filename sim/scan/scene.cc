#include "scene.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

#include "params_check.h"
#include "params_schema.h"

namespace jamscale {

namespace {

struct Reader {
  const std::string& path;

  [[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& range) const {
    throw SceneError("scene " + path + ": " + key + " = " + value + ": accepted " + range);
  }

  void only_keys(const toml::table& t, const std::string& where, const std::set<std::string>& allowed) const {
    for (const auto& [k, v] : t) {
      const std::string key(k.str());
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        throw SceneError("scene " + path + ": unknown key '" + (where.empty() ? "" : where + ".") + key +
                         "' (accepted: " + list + ")");
      }
    }
  }

  static std::string shown(const toml::node& n) {
    std::ostringstream os;
    n.visit([&](auto&& x) { os << x; });
    return os.str();
  }

  double number(const toml::table& t, const std::string& where, const char* key, double def) const {
    const toml::node* n = t.get(key);
    if (!n) return def;
    if (auto v = n->value<double>(); v && (n->is_floating_point() || n->is_integer())) return *v;
    fail(where + "." + key, shown(*n), "range: a number");
  }
  long integer(const toml::table& t, const std::string& where, const char* key, long def) const {
    const toml::node* n = t.get(key);
    if (!n) return def;
    if (n->is_integer()) return static_cast<long>(*n->value<std::int64_t>());
    fail(where + "." + key, shown(*n), "range: an integer");
  }
  std::string string(const toml::table& t, const std::string& where, const char* key, const std::string& def) const {
    const toml::node* n = t.get(key);
    if (!n) return def;
    if (!n->is_string()) fail(where + "." + key, shown(*n), "range: a string");
    const std::string v = *n->value<std::string>();
    // Names and descriptions are printed and put in reports: no terminal escapes.
    for (const unsigned char c : v)
      if ((c < 0x20 && c != '\t') || c == 0x7f) fail(where + "." + key, shown(*n), "range: printable text (no control bytes)");
    return v;
  }
  const toml::table* table(const toml::table& root, const char* key) const {
    const toml::node* n = root.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail(key, shown(*n), "range: a table [" + std::string(key) + "]");
    return n->as_table();
  }

  // A list of numbers, or a range table.
  std::vector<double> values(const toml::table& grid, const char* list_key, const char* range_key, bool log) const {
    const toml::node* l = grid.get(list_key);
    const toml::node* r = grid.get(range_key);
    const std::string where = std::string("grid.");
    if (l && r) fail(where + list_key, shown(*l), "range: give either " + std::string(list_key) + " or " + range_key);
    std::vector<double> out;
    if (l) {
      if (!l->is_array()) fail(where + list_key, shown(*l), "range: a list of numbers");
      for (const auto& e : *l->as_array()) {
        auto v = e.value<double>();
        if (!v || !(e.is_floating_point() || e.is_integer())) fail(where + list_key, shown(e), "range: numbers");
        out.push_back(*v);
      }
    } else if (r) {
      if (!r->is_table()) fail(where + range_key, shown(*r), "range: a table {from, to, ...}");
      const auto& t = *r->as_table();
      const std::string w = where + range_key;
      if (log) {
        only_keys(t, w, {"from", "to", "per_decade"});
        const double from = number(t, w, "from", NAN), to = number(t, w, "to", NAN);
        const long per = integer(t, w, "per_decade", 1);
        if (!(from > 0.0)) fail(w + ".from", format_number(from), "range: from > 0");
        if (!(to >= from)) fail(w + ".to", format_number(to), "range: to >= from");
        if (per < 1 || per > 100) fail(w + ".per_decade", std::to_string(per), "range: 1 to 100");
        // Both ends exactly, about per_decade values per decade between.
        const long steps = std::max(0L, std::lround(std::log10(to / from) * per));
        for (long k = 0; k <= steps; ++k)
          out.push_back(k == steps ? to : from * std::pow(to / from, double(k) / double(std::max(1L, steps))));
      } else {
        only_keys(t, w, {"from", "to", "count"});
        const double from = number(t, w, "from", NAN), to = number(t, w, "to", NAN);
        const long count = integer(t, w, "count", 2);
        if (!std::isfinite(from)) fail(w + ".from", format_number(from), "range: a number");
        if (!(to >= from)) fail(w + ".to", format_number(to), "range: to >= from");
        if (count < 1 || count > 10000) fail(w + ".count", std::to_string(count), "range: 1 to 10000");
        for (long k = 0; k < count; ++k) out.push_back(count == 1 ? from : from + (to - from) * k / (count - 1));
      }
    } else {
      fail(where + list_key, "(missing)", "range: a list " + std::string(list_key) + " = [...] or " + range_key);
    }
    if (out.empty()) fail(where + list_key, "[]", "range: at least one value");
    // A value twice would run the same point twice and give duplicate rows;
    // replicas are scenes of their own, with other seeds.
    std::vector<double> sorted = out;
    std::sort(sorted.begin(), sorted.end());
    if (const auto twice = std::adjacent_find(sorted.begin(), sorted.end()); twice != sorted.end())
      fail(where + (l ? list_key : range_key), format_number(*twice) + " given twice",
           "range: distinct values (replicas: one scene per seed)");
    if (out.size() > 10000) fail(where + list_key, std::to_string(out.size()) + " values", "range: at most 10000");
    return out;
  }
};

// Scene key of a RunParams field (params_schema.h); check_run_params names
// nothing else, but a name the schema lacks still reads as a run key.
std::string key_of(const std::string& field) {
  for (const ParamField& f : param_fields())
    if (f.name == field && !f.scene_key.empty()) return f.scene_key;
  return "run." + field;
}

}  // namespace

RunParams Scene::point(std::size_t k) const {
  RunParams p = base;
  p.phi = phi[k / gdot.size()];
  p.gdot = gdot[k % gdot.size()];
  p.seed = base.seed + k;
  return p;
}

const std::vector<std::string>& scene_analysis_kinds() {
  static const std::vector<std::string> k{"viscosity", "garcia_rojo", "omega", "critical", "g0", "hatano_windows"};
  return k;
}

std::string scene_hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  std::ostringstream os;
  os << std::hex << std::setw(16) << std::setfill('0') << h;
  return os.str();
}

Scene parse_scene_text(const std::string& text, const std::string& path) {
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << "scene " << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
       << e.description();
    throw SceneError(os.str());
  }
  const Reader rd{path};
  if (root.contains("collection"))
    throw SceneError("scene " + path + ": a collection of scenes ([collection]), not one scene: run it with jamscale pipeline");
  rd.only_keys(root, "", {"scene", "system", "contact", "run", "grid", "structure", "analysis"});
  Scene s;
  s.path = path;
  s.text = text;
  const toml::table empty;
  const toml::table& meta = rd.table(root, "scene") ? *rd.table(root, "scene") : empty;
  const toml::table& sys = rd.table(root, "system") ? *rd.table(root, "system") : empty;
  const toml::table& con = rd.table(root, "contact") ? *rd.table(root, "contact") : empty;
  const toml::table& run = rd.table(root, "run") ? *rd.table(root, "run") : empty;
  const toml::table* grid = rd.table(root, "grid");
  if (!grid) throw SceneError("scene " + path + ": missing table [grid] (phi and gdot lists)");

  // The keys of each table: the schema's (params_schema.h), and the scan's own.
  std::map<std::string, std::set<std::string>> keys{{"system", {}}, {"contact", {}}, {"run", {"checkpoint_seconds"}},
                                                    {"structure", {}}};
  for (const ParamField& f : param_fields())
    if (keys.count(f.scene_table())) keys[f.scene_table()].insert(f.scene_name());
  rd.only_keys(meta, "scene", {"name", "description"});
  rd.only_keys(sys, "system", keys["system"]);
  rd.only_keys(con, "contact", keys["contact"]);
  rd.only_keys(run, "run", keys["run"]);
  rd.only_keys(*grid, "grid", {"phi", "phi_range", "gdot", "gdot_log", "observables"});

  s.name = rd.string(meta, "scene", "name", path);
  s.description = rd.string(meta, "scene", "description", "");
  // Every input the schema gives a scene key, its default RunParams{}'s:
  // g(r) ([structure], sim/run/pair_correlation.h) only where the table is
  // given, out to RunParams::gr_r_max_when_on unless r_max says. The grid's
  // phi and gdot come from [grid] below; the ranges are checked once the
  // points are made.
  RunParams& p = s.base;
  const toml::table* st = rd.table(root, "structure");
  if (st) rd.only_keys(*st, "structure", keys["structure"]);
  RunParams defaults;
  defaults.gr_r_max = RunParams::gr_r_max_when_on;
  for (const ParamField& f : param_fields()) {
    const std::string where = f.scene_table();
    const toml::table* t = where == "system"      ? &sys
                           : where == "contact"   ? &con
                           : where == "run"       ? &run
                           : where == "structure" ? st
                                                  : nullptr;
    if (!t) continue;
    const std::string name = f.scene_name();
    switch (f.kind) {
      case ParamField::Kind::number:
        f.set_number(p, rd.number(*t, where, name.c_str(), f.number(defaults)));
        break;
      case ParamField::Kind::integer: {
        // Checked as the 64-bit value written, before it is narrowed.
        const long v = rd.integer(*t, where, name.c_str(), static_cast<long>(f.number(defaults)));
        if (v < f.lo) rd.fail(f.scene_key, std::to_string(v), "range: at least " + std::to_string(f.lo));
        if (v > 0 && static_cast<std::uint64_t>(v) > f.hi)
          rd.fail(f.scene_key, std::to_string(v), "range: at most " + std::to_string(f.hi));
        f.set_integer(p, v);
        break;
      }
      case ParamField::Kind::text: {
        const std::string v = rd.string(*t, where, name.c_str(), f.text(defaults));
        if (!f.set_text(p, v)) rd.fail(f.scene_key, "\"" + v + "\"", "range: " + f.choices);
        break;
      }
    }
  }
  s.dt_given = run.contains("dt");
  s.checkpoint_seconds = rd.number(run, "run", "checkpoint_seconds", 300.0);
  if (!(s.checkpoint_seconds > 0.0))
    rd.fail("run.checkpoint_seconds", format_number(s.checkpoint_seconds), "range: > 0");
  if (const toml::table* an = rd.table(root, "analysis")) {
    rd.only_keys(*an, "analysis", {"kinds", "phi_J", "x_max"});
    if (const toml::node* k = an->get("kinds")) {
      std::string list;
      for (const auto& a : scene_analysis_kinds()) list += (list.empty() ? "" : ", ") + a;
      if (!k->is_array()) rd.fail("analysis.kinds", Reader::shown(*k), "range: a list of " + list);
      for (const auto& e : *k->as_array()) {
        const auto v = e.value<std::string>();
        const auto& kinds = scene_analysis_kinds();
        if (!v || std::find(kinds.begin(), kinds.end(), *v) == kinds.end()) rd.fail("analysis.kinds", Reader::shown(e), "range: " + list);
        s.analyses.push_back(*v);
      }
    }
    s.analysis_phi_J = rd.number(*an, "analysis", "phi_J", NAN);
    if (an->contains("phi_J") && !(s.analysis_phi_J > 0.0 && s.analysis_phi_J < 1.0))
      rd.fail("analysis.phi_J", format_number(s.analysis_phi_J), "range: 0 < phi_J < 1");
    s.analysis_x_max = rd.number(*an, "analysis", "x_max", 3.0);
    if (!(s.analysis_x_max > 0.0) || !std::isfinite(s.analysis_x_max))
      rd.fail("analysis.x_max", format_number(s.analysis_x_max), "range: > 0");
  }

  s.phi = rd.values(*grid, "phi", "phi_range", false);
  s.gdot = rd.values(*grid, "gdot", "gdot_log", true);
  if (const toml::node* obs = grid->get("observables")) {
    if (!obs->is_array()) rd.fail("grid.observables", Reader::shown(*obs), "range: a list of T, S, P, omega, Z");
    s.observables.clear();
    for (const auto& e : *obs->as_array()) {
      const auto v = e.value<std::string>();
      if (!v || (*v != "T" && *v != "S" && *v != "P" && *v != "omega" && *v != "Z"))
        rd.fail("grid.observables", Reader::shown(e), "range: T, S, P, omega, Z");
      s.observables.push_back(*v);
    }
    if (s.observables.empty()) rd.fail("grid.observables", "[]", "range: at least one observable");
  }

  // Every point's parameters, checked once here.
  for (std::size_t k = 0; k < s.points(); ++k) {
    RunParams q = s.point(k);
    if (const auto e = check_run_params(q, s.dt_given)) {
      std::string key = key_of(e->field);
      if (e->field == "phi") key += "[" + std::to_string(k / s.gdot.size()) + "]";
      if (e->field == "gdot") key += "[" + std::to_string(k % s.gdot.size()) + "]";
      throw SceneError("scene " + path + ": " + key + " = " + e->value + ": accepted range " + e->range);
    }
    if (k == 0) s.base.dt = q.dt;  // the law's default, filled in
  }
  return s;
}

std::string scene_to_toml(const Scene& s, const std::string& comment) {
  const RunParams& p = s.base;
  toml::array phi, gdot, obs;
  for (double x : s.phi) phi.push_back(x);
  for (double x : s.gdot) gdot.push_back(x);
  for (const auto& o : s.observables) obs.push_back(o);
  // Every input with a scene key, from the schema (params_schema.h); toml++
  // orders each table's keys. [structure] only where g(r) is taken, r_min
  // only where not 0 (as scenes before r_min). This text is the scene's
  // identity (simulation_identity): tests/reference_scan_test.cc holds it.
  toml::table t{{"scene", toml::table{{"name", s.name}, {"description", s.description}}},
                {"system", toml::table{}},
                {"contact", toml::table{}},
                {"run", toml::table{{"checkpoint_seconds", s.checkpoint_seconds}}},
                {"grid", toml::table{{"phi", phi}, {"gdot", gdot}, {"observables", obs}}}};
  if (p.gr_r_max > 0.0) t.insert("structure", toml::table{});
  for (const ParamField& f : param_fields()) {
    toml::table* at = t[f.scene_table()].as_table();
    if (!at || f.scene_table() == "grid") continue;
    if (f.name == "gr_r_min" && p.gr_r_min == 0.0) continue;
    const std::string key = f.scene_name();
    if (f.kind == ParamField::Kind::text)
      at->insert(key, f.text(p));
    else if (f.kind == ParamField::Kind::integer)
      at->insert(key, f.integer(p));
    else
      at->insert(key, f.number(p));
  }
  if (!s.analyses.empty() || std::isfinite(s.analysis_phi_J)) {
    toml::array kinds;
    for (const auto& k : s.analyses) kinds.push_back(k);
    toml::table an{{"kinds", kinds}, {"x_max", s.analysis_x_max}};
    if (std::isfinite(s.analysis_phi_J)) an.insert("phi_J", s.analysis_phi_J);
    t.insert("analysis", an);
  }
  std::ostringstream os;
  std::istringstream lines(comment);
  std::string line;
  while (std::getline(lines, line)) os << "# " << line << "\n";
  os << t << "\n";
  return os.str();
}

std::string legacy_simulation_identity(const Scene& s) {
  Scene c = s;
  c.analyses.clear();
  c.analysis_phi_J = NAN;
  c.analysis_x_max = 3.0;
  return scene_to_toml(c, "");
}

std::string simulation_identity(const Scene& s) {
  Scene c = s;
  c.checkpoint_seconds = 300.0;  // how often a run is saved, not what it computes
  return legacy_simulation_identity(c);
}

namespace {

std::string read_scene_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw SceneError("scene " + path + ": a directory, not a scene file (a scan directory's scene is " + path +
                     "/scene.toml)");
  std::ifstream in(path);
  if (!in) throw SceneError("scene " + path + ": cannot read the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::optional<Collection> load_collection(const std::string& path) {
  const std::string text = read_scene_file(path);
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << "scene " << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": " << e.description();
    throw SceneError(os.str());
  }
  const Reader rd{path};
  const toml::table* c = rd.table(root, "collection");
  if (!c) return std::nullopt;
  rd.only_keys(root, "", {"scene", "collection"});
  rd.only_keys(*c, "collection", {"scenes", "analysis"});
  Collection col;
  col.path = path;
  col.text = text;
  const toml::table empty;
  const toml::table& meta = rd.table(root, "scene") ? *rd.table(root, "scene") : empty;
  rd.only_keys(meta, "scene", {"name", "description"});
  col.name = rd.string(meta, "scene", "name", path);
  col.description = rd.string(meta, "scene", "description", "");
  col.analysis = rd.string(*c, "collection", "analysis", "delta_scan");
  if (col.analysis != "delta_scan") rd.fail("collection.analysis", "\"" + col.analysis + "\"", "range: delta_scan");
  const toml::node* list = c->get("scenes");
  if (!list || !list->is_array() || list->as_array()->empty())
    rd.fail("collection.scenes", list ? Reader::shown(*list) : "(missing)", "range: a list of scene files");
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  for (const auto& e : *list->as_array()) {
    const auto v = e.value<std::string>();
    if (!v) rd.fail("collection.scenes", Reader::shown(e), "range: scene file names (strings)");
    const std::string sub = (base / *v).string();
    try {
      load_scene(sub);
    } catch (const SceneError& err) {
      throw SceneError("scene " + path + ": collection.scenes entry '" + *v + "': " + err.what());
    }
    col.scenes.push_back(sub);
  }
  return col;
}

Scene load_scene(const std::string& path) { return parse_scene_text(read_scene_file(path), path); }

}  // namespace jamscale
