// The compiled part of the Python module jamscale (jamscale/__init__.py wraps
// it): the same C++ as the jamscale command (apps/fit_tools.h,
// apps/simulate_tools.h), called without files or subprocesses. Results cross
// as the JSON the command writes, so that a field means the same in both.
#include <glog/logging.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "blow_up.h"
#include "cli_common.h"
#include "fit_tools.h"
#include "simulate_tools.h"
#include "table.h"
#include "version.h"

namespace py = pybind11;

namespace jamscale::python {

namespace {

using Column = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Provenance names the Python call, as the command's names its command line.
nlohmann::json with_caller(nlohmann::json j, const char* name) {
  j["provenance"]["command_line"] = std::string("python3: jamscale.") + name;
  return j;
}

Table table_of(const std::map<std::string, Column>& columns, const std::vector<std::string>& order) {
  Table t;
  std::size_t rows = 0;
  for (const auto& name : order) {
    const Column& a = columns.at(name);
    if (a.ndim() != 1)
      throw cli::InvalidValue("jamscale.fit: " + name + " must be one-dimensional (got " + std::to_string(a.ndim()) +
                              " dimensions)");
    if (t.columns.empty())
      rows = a.size();
    else if (static_cast<std::size_t>(a.size()) != rows)
      throw cli::InvalidValue("jamscale.fit: " + name + " has " + std::to_string(a.size()) + " values, " +
                              t.columns.front() + " has " + std::to_string(rows));
    t.add_column(name, std::vector<double>(a.data(), a.data() + a.size()));
  }
  return t;
}

std::string fit(const std::map<std::string, Column>& columns, const std::vector<std::string>& order,
                const std::string& observable, const std::string& mode, double delta,
                const std::map<std::string, double>& fix, double gdot_min, double gdot_max, double dphi_max,
                int bootstrap, int knots, int search, const std::string& corrections, bool window_test, bool scan,
                bool shared_alpha, double relative_error, int threads) {
  const Table t = table_of(columns, order);
  cli::FitOptions o;
  o.observable = observable;
  o.mode = mode;
  o.delta = delta;
  for (const auto& [k, v] : fix) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);  // read back exactly by make_spec
    o.fix.push_back(k + "=" + buf);
  }
  o.gdot_min = gdot_min;
  o.gdot_max = gdot_max;
  o.dphi_max = dphi_max;
  o.bootstrap = bootstrap;
  o.knots = knots;
  o.search = search;
  o.corrections = corrections;
  o.window_test = window_test;
  o.scan = scan;
  o.shared_alpha = shared_alpha;
  o.relative_error = relative_error;
  o.threads = threads;
  py::gil_scoped_release released;  // the fit (bootstrap threads included) runs without the GIL
  return with_caller(cli::compute_fit(o, t, "jamscale.fit").json, "fit").dump();
}

py::tuple read_table(const std::string& path) {
  const Table t = cli::load_table(path);
  py::dict columns;
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    Column a(static_cast<py::ssize_t>(t.data[c].size()));
    std::copy(t.data[c].begin(), t.data[c].end(), a.mutable_data());
    columns[py::str(t.columns[c])] = a;
  }
  py::dict metadata;
  for (const auto& [k, v] : t.metadata) metadata[py::str(k)] = v;
  return py::make_tuple(columns, metadata);
}

// The arguments of jamscale.simulate, by name as the command's options:
// every input of the schema (params_schema.h) but g(r)'s (the command's
// --structure writes a file of its own). The package checks each value's
// type and passes it as text, which set_param reads as the command line's.
bool simulate_takes(const ParamField& f) { return f.role != ParamField::Role::structure; }

py::list simulate_arguments() {
  py::list out;
  const RunParams& d = cli::shown_defaults();
  for (const ParamField& f : param_fields()) {
    if (!simulate_takes(f)) continue;
    py::dict a;
    a["name"] = f.name;
    a["kind"] = f.kind == ParamField::Kind::text ? "text" : f.kind == ParamField::Kind::integer ? "integer" : "number";
    a["unit"] = f.unit;
    a["help"] = f.help;
    if (f.name == "dt")
      a["default"] = py::none();  // the law's (check_run_params)
    else if (f.kind == ParamField::Kind::text)
      a["default"] = f.text(d);
    else if (f.kind == ParamField::Kind::integer)
      a["default"] = py::int_(static_cast<long long>(f.number(d)));
    else
      a["default"] = f.number(d);
    out.append(a);
  }
  return out;
}

std::string simulate(const std::map<std::string, std::string>& args) {
  cli::SimulateOptions o;
  for (const auto& [name, text] : args) {
    bool known = false;
    for (const ParamField& f : param_fields()) known = known || (f.name == name && simulate_takes(f));
    if (!known) {
      std::string names;
      for (const ParamField& f : param_fields())
        if (simulate_takes(f)) names += (names.empty() ? "" : ", ") + f.name;
      throw cli::InvalidValue("jamscale.simulate: no argument " + name + " (accepted: " + names + ")");
    }
  }
  o.given = args;
  const RunParams p = cli::validate_simulate(o);
  RunResult r;
  {
    py::gil_scoped_release released;  // other Python threads run meanwhile
    r = run_state_point(p);
  }
  return with_caller(cli::simulate_json(p, r), "simulate").dump();
}

}  // namespace

}  // namespace jamscale::python

PYBIND11_MODULE(_jamscale, m) {
  using namespace jamscale;
  namespace jp = jamscale::python;
  m.doc() = "jamscale's C++ core: collapse fits, tables and state points (use the jamscale package, not this module)";
  FLAGS_minloglevel = 3;  // Ceres logs through glog; jamscale reports what matters itself, as the command does
  // Bad arguments and bad data: the command's one-line messages, as ValueError.
  py::register_exception<cli::InvalidValue>(m, "InvalidValue", PyExc_ValueError);
  py::register_exception<BlowUp>(m, "BlowUp", PyExc_RuntimeError);
  m.def("fit", &jp::fit);
  m.def("read_table", &jp::read_table);
  m.def("simulate", &jp::simulate);
  m.def("simulate_arguments", &jp::simulate_arguments);
  m.attr("__version__") = JAMSCALE_VERSION;
  m.attr("git_commit") = JAMSCALE_GIT_COMMIT;
}
