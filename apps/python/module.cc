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
                int bootstrap, int knots, const std::string& corrections, bool window_test, bool scan,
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

std::string simulate(int dim, double phi, double gdot, int n, double strain, double discard_strain, double target_error,
                     const std::string& target_observable, std::uint64_t seed, int sample_every, std::optional<double> dt,
                     const std::string& dispersion, const std::string& law, const std::string& damping, double delta,
                     double k, double eta, double epsilon, double skin, int threads) {
  cli::SimulateOptions o;
  o.p.dim = dim;
  o.p.phi = phi;
  o.p.gdot = gdot;
  o.p.n = n;
  o.p.strain = strain;
  o.p.discard_strain = discard_strain;
  o.p.target_error = target_error;
  o.p.target_observable = target_observable;
  o.p.seed = seed;
  o.p.sample_every = sample_every;
  o.dt_given = dt.has_value();
  o.p.dt = dt.value_or(0.0);
  o.dispersion = dispersion;
  o.law.law = law;
  o.law.damping = damping;
  o.law.delta = delta;
  o.law.k = k;
  o.law.eta = eta;
  o.law.epsilon = epsilon;
  o.p.skin = skin;
  o.p.threads = threads;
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
  m.attr("__version__") = JAMSCALE_VERSION;
  m.attr("git_commit") = JAMSCALE_GIT_COMMIT;
}
