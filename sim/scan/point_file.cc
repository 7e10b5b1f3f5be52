#include "point_file.h"

#include "atomic_file.h"
#include "params_schema.h"

#include <H5Cpp.h>
#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <thread>
#include <tuple>
#include <type_traits>
#include <variant>
#include <sstream>
#include <vector>

namespace jamscale {

namespace {

// FNV-1a over the bytes of every number written.
struct Checksum {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= b[i];
      h *= 1099511628211ull;
    }
  }
  void add(double x) { add(&x, sizeof x); }
  void add(const std::vector<double>& v) { add(v.data(), v.size() * sizeof(double)); }
  void add(const std::string& s) { add(s.data(), s.size()); }
};

const H5::StrType& str_type() {
  static const H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
  return t;
}

struct Writer {
  H5::Group g;
  Checksum* sum;
  void num(const std::string& name, double v) {
    g.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR))
        .write(H5::PredType::NATIVE_DOUBLE, &v);
    sum->add(v);
  }
  void text(const std::string& name, const std::string& v) {
    g.createAttribute(name, str_type(), H5::DataSpace(H5S_SCALAR)).write(str_type(), v);
    sum->add(v);
  }
  void array(const std::string& name, const std::vector<double>& v) {
    const hsize_t n = v.size();
    H5::DSetCreatPropList plist;
    const hsize_t chunk = std::max<hsize_t>(1, std::min<hsize_t>(n, 65536));
    plist.setChunk(1, &chunk);
    plist.setFletcher32();  // HDF5 verifies each chunk on read
    H5::DataSet ds = g.createDataSet(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, &n), plist);
    if (n) ds.write(v.data(), H5::PredType::NATIVE_DOUBLE);
    sum->add(v);
  }
};

struct Reader {
  H5::Group g;
  Checksum* sum;
  double num(const std::string& name) {
    double v = 0;
    g.openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &v);
    sum->add(v);
    return v;
  }
  // For a number files before it lack (those add nothing to the checksum).
  double num_or(const std::string& name, double fallback) { return g.attrExists(name) ? num(name) : fallback; }
  std::string text(const std::string& name) {
    std::string v;
    g.openAttribute(name).read(str_type(), v);
    sum->add(v);
    return v;
  }
  std::vector<double> array(const std::string& name) {
    H5::DataSet ds = g.openDataSet(name);
    hsize_t n = 0;
    ds.getSpace().getSimpleExtentDims(&n);
    std::vector<double> v(n);
    if (n) ds.read(v.data(), H5::PredType::NATIVE_DOUBLE);
    sum->add(v);
    return v;
  }
};

template <class Body>
void write_h5(const std::string& path, Body&& body) {
  write_h5_atomically(path, [&](H5::H5File& file) {
    Checksum sum;
    body(file, sum);
    const double h = static_cast<double>(sum.h >> 11);  // exact in a double
    file.openGroup("/").createAttribute("checksum", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR))
        .write(H5::PredType::NATIVE_DOUBLE, &h);
  });
}

template <class Body>
auto read_h5(const std::string& path, Body&& body) {
  std::lock_guard<std::mutex> lock(h5_mutex());
  try {
    H5::Exception::dontPrint();
    H5::H5File file = open_h5_checked(path);  // every byte checked before HDF5 parses one
    Checksum sum;
    auto out = body(file, sum);
    double stored = -1;
    file.openGroup("/").openAttribute("checksum").read(H5::PredType::NATIVE_DOUBLE, &stored);
    if (stored != static_cast<double>(sum.h >> 11)) throw PointFileError(path + ": checksum mismatch (corrupt file)");
    return out;
  } catch (const H5::Exception& e) {
    throw PointFileError(path + ": unreadable or truncated HDF5 file (" + e.getDetailMsg() + ")");
  } catch (const FileIntegrityError& e) {
    throw PointFileError(e.what());
  }
}

// The inputs, field by field in the schema's order (params_schema.h).
void write_params(Writer w, const RunParams& p) {
  for (const ParamField& f : param_fields()) {
    if (f.kind == ParamField::Kind::text)
      w.text(f.name, f.text(p));
    else
      w.num(f.name, f.number(p));
  }
}

RunParams read_params(Reader r) {
  RunParams p;
  for (const ParamField& f : param_fields()) {
    if (f.kind == ParamField::Kind::text) {
      f.set_text(p, r.text(f.name));  // an unknown name keeps RunParams' default, as files always did
    } else {
      f.set_number(p, f.before_recorded ? r.num_or(f.name, *f.before_recorded) : r.num(f.name));
    }
  }
  return p;
}


using EstimateField = Estimate RunResult::*;
const std::vector<std::pair<std::string, EstimateField>>& estimate_fields() {
  static const std::vector<std::pair<std::string, EstimateField>> f{
      {"T", &RunResult::T},
      {"S", &RunResult::S},
      {"P", &RunResult::P},
      {"omega", &RunResult::omega},
      {"Z", &RunResult::Z},
      {"S_contact", &RunResult::S_contact},
      {"S_kinetic", &RunResult::S_kinetic},
      {"P_contact", &RunResult::P_contact},
      {"P_kinetic", &RunResult::P_kinetic}};
  return f;
}

using SeriesField = double SeriesRow::*;
const std::vector<std::pair<std::string, SeriesField>>& series_fields() {
  static const std::vector<std::pair<std::string, SeriesField>> f{
      {"strain", &SeriesRow::strain}, {"T", &SeriesRow::T}, {"S", &SeriesRow::S},
      {"P", &SeriesRow::P},           {"Z", &SeriesRow::Z}, {"S_kinetic", &SeriesRow::S_kinetic},
      {"P_kinetic", &SeriesRow::P_kinetic}};
  return f;
}

void write_series(Writer w, const std::vector<SeriesRow>& rows) {
  for (const auto& [name, field] : series_fields()) {
    std::vector<double> v(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) v[i] = rows[i].*field;
    w.array(name, v);
  }
}

std::vector<SeriesRow> read_series(Reader r) {
  std::vector<SeriesRow> rows;
  for (const auto& [name, field] : series_fields()) {
    const auto v = r.array(name);
    if (rows.empty()) rows.resize(v.size());
    if (v.size() != rows.size()) throw PointFileError("series columns of different lengths");
    for (std::size_t i = 0; i < v.size(); ++i) rows[i].*field = v[i];
  }
  return rows;
}

}  // namespace

std::string inputs_mismatch(const RunParams& a, const RunParams& b) {
  // g(r) changes the cadence and what the file holds: compared where the file
  // records it (gr_r_max not NaN), its details only where it is taken.
  // The first difference is named: the physics numbers, then g(r), then the
  // names (the order the message always had).
  const bool records_gr = !std::isnan(a.gr_r_max);
  const auto compared = [&](const ParamField& f, int pass) {
    if (f.role == ParamField::Role::how) return false;
    if (f.role == ParamField::Role::structure)
      return pass == 1 && records_gr && (f.name == "gr_r_max" || a.gr_r_max > 0);
    return pass == (f.kind == ParamField::Kind::text ? 2 : 0);
  };
  for (int pass = 0; pass < 3; ++pass)
    for (const ParamField& f : param_fields())
      if (compared(f, pass) && !f.same(a, b)) return f.name + " " + f.shown(a) + ", not " + f.shown(b);
  return "";
}

void check_point_identity(const std::string& path, const PointRecord& rec, const PointIdentity& id) {
  const std::string k = std::to_string(id.index);
  if (const auto i = rec.provenance.find("point"); i != rec.provenance.end() && i->second != k)
    throw PointFileError(path + ": the file of point " + i->second + ", not of point " + k);
  if (const std::string d = inputs_mismatch(rec.params, id.params); !d.empty())
    throw PointFileError(path + ": not point " + k + "'s inputs (" + d + ")");
}

void write_point_file(const std::string& path, const RunParams& p, const RunResult& r, const Provenance& prov) {
  write_h5(path, [&](H5::H5File& f, Checksum& sum) {
    write_params({f.createGroup("/inputs"), &sum}, p);
    Writer res{f.createGroup("/results"), &sum};
    for (const auto& [name, field] : estimate_fields()) {
      res.num(name, (r.*field).value);
      res.num(name + "_err", (r.*field).err);
      res.num(name + "_converged", (r.*field).converged ? 1.0 : 0.0);
    }
    res.num("strain", r.strain);
    res.num("steps", static_cast<double>(r.steps));
    res.num("discarded_strain", r.discarded_strain);
    res.num("samples_used", static_cast<double>(r.samples_used));
    res.num("list_builds", static_cast<double>(r.list_builds));
    res.num("relax_iterations", r.relax_iterations);
    res.num("box_side", r.box_side);
    res.num("number_density", r.number_density);
    res.num("target_reached", r.target_reached ? 1.0 : 0.0);
    res.num("wall_seconds", r.wall_seconds);
    res.num("production_wall_seconds", r.production_wall_seconds);
    res.num("particle_steps_per_second", r.particle_steps_per_second);
    res.num("series_block", static_cast<double>(r.series_block));
    res.num("sample_every", r.sample_every);
    res.num("correlation_steps", r.correlation_steps);
    write_series({f.createGroup("/series"), &sum}, r.series);
    if (r.pair_correlation) {  // g(r) with its error bars, Eq. (barg:def)
      const PairCorrelationResult& g = *r.pair_correlation;
      Writer st{f.createGroup("/structure"), &sum};
      std::vector<double> gv, ge;
      for (const auto& e : g.g) gv.push_back(e.value), ge.push_back(e.err);
      st.array("r", g.r);
      st.array("g", gv);
      st.array("g_err", ge);
      st.num("dr", g.dr);
      st.num("r_max", g.r_max);
      st.num("number_density", g.number_density);
      st.num("dim", g.dim);
      st.num("configurations", static_cast<double>(g.configurations));
    }
    Writer pv{f.createGroup("/provenance"), &sum};
    for (const auto& [k, v] : prov) pv.text(k, v);
  });
}

PointRecord read_point_file(const std::string& path) {
  return read_h5(path, [&](H5::H5File& f, Checksum& sum) {
    PointRecord rec;
    rec.params = read_params({f.openGroup("/inputs"), &sum});
    Reader res{f.openGroup("/results"), &sum};
    RunResult& r = rec.result;
    for (const auto& [name, field] : estimate_fields()) {
      (r.*field).value = res.num(name);
      (r.*field).err = res.num(name + "_err");
      (r.*field).converged = res.num(name + "_converged") != 0.0;
    }
    r.strain = res.num("strain");
    r.steps = static_cast<long>(res.num("steps"));
    r.discarded_strain = res.num("discarded_strain");
    r.samples_used = static_cast<long>(res.num("samples_used"));
    r.list_builds = static_cast<long>(res.num("list_builds"));
    r.relax_iterations = static_cast<int>(res.num("relax_iterations"));
    r.box_side = res.num("box_side");
    r.number_density = res.num("number_density");
    r.target_reached = res.num("target_reached") != 0.0;
    r.wall_seconds = res.num("wall_seconds");
    r.production_wall_seconds = res.num("production_wall_seconds");
    r.particle_steps_per_second = res.num("particle_steps_per_second");
    r.series_block = static_cast<long>(res.num_or("series_block", 1));
    // Files before the automatic cadence ran at their inputs' sample_every.
    r.sample_every = static_cast<int>(res.num_or("sample_every", rec.params.sample_every));
    r.correlation_steps = res.num_or("correlation_steps", 0.0);
    r.series = read_series({f.openGroup("/series"), &sum});
    if (f.nameExists("/structure")) {
      Reader st{f.openGroup("/structure"), &sum};
      PairCorrelationResult g;
      g.r = st.array("r");
      const auto gv = st.array("g"), ge = st.array("g_err");
      if (gv.size() != g.r.size() || ge.size() != g.r.size()) throw PointFileError(path + ": g(r) columns of different lengths");
      for (std::size_t i = 0; i < gv.size(); ++i) g.g.push_back({gv[i], ge[i]});
      g.dr = st.num("dr");
      g.r_max = st.num("r_max");
      // The first bin's lower edge (not stored: files before r_min have 0 there).
      if (!g.r.empty() && g.r[0] - 0.5 * g.dr > 1e-9 * g.dr) g.r_min = g.r[0] - 0.5 * g.dr;
      g.number_density = st.num("number_density");
      g.dim = static_cast<int>(st.num("dim"));
      g.configurations = static_cast<long>(st.num("configurations"));
      r.pair_correlation = g;
    }
    H5::Group pg = f.openGroup("/provenance");
    Reader pv{pg, &sum};
    for (int a = 0; a < pg.getNumAttrs(); ++a) {
      const std::string name = pg.openAttribute(static_cast<unsigned>(a)).getName();
      rec.provenance[name] = pv.text(name);
    }
    return rec;
  });
}

namespace {

// A simulation's state as the checkpoint's datasets: per-grain arrays
// axis-major (D * N numbers: all x, then all y, ...). The order of the
// writes is the order of the reads (the checksum runs over them): the outer
// list's reference comes last, after the series' block (it came with the
// two-level list).
template <std::size_t D>
std::vector<double> axis_major(const std::array<std::vector<double>, D>& a) {
  std::vector<double> out;
  for (const auto& axis : a) out.insert(out.end(), axis.begin(), axis.end());
  return out;
}

template <int D>
void write_simulation_state(Writer& w, const SimulationState<D>& st) {
  w.num("dim", D);
  w.num("n", static_cast<double>(st.particles.size()));
  w.array("x", axis_major(st.particles.x));
  w.array("v", axis_major(st.particles.v));
  w.array("x0", axis_major(st.list.x0));
  w.array("sigma", st.particles.sigma);
  w.num("time", st.time);
  w.num("time0", st.list.time0);
  w.num("steps", static_cast<double>(st.steps));
  w.num("builds", static_cast<double>(st.list.builds));
}

template <int D>
void write_outer_list(Writer& w, const SimulationState<D>& st) {
  w.array("outer_x0", axis_major(st.list.outer_x0));
  w.num("outer_time0", st.list.outer_time0);
}

template <int D>
void split_axes(const std::vector<double>& a, std::size_t n, std::array<std::vector<double>, D>& out) {
  for (int d = 0; d < D; ++d) out[d].assign(a.begin() + d * n, a.begin() + (d + 1) * n);
}

template <int D>
SimulationState<D> simulation_state(Reader& r, const std::string& path, std::size_t n) {
  SimulationState<D> st;
  st.particles.resize(n);
  const std::vector<double> x = r.array("x"), v = r.array("v"), x0 = r.array("x0");
  st.particles.sigma = r.array("sigma");
  if (x.size() != D * n || v.size() != D * n || x0.size() != D * n || st.particles.sigma.size() != n)
    throw PointFileError(path + ": the checkpoint's arrays do not hold " + std::to_string(n) + " grains in " +
                         std::to_string(D) + " dimensions");
  split_axes<D>(x, n, st.particles.x);
  split_axes<D>(v, n, st.particles.v);
  split_axes<D>(x0, n, st.list.x0);
  st.time = r.num("time");
  st.list.time0 = r.num("time0");
  st.steps = static_cast<long>(r.num("steps"));
  st.list.builds = static_cast<long>(r.num("builds"));
  return st;
}

using AnySimulationState = std::variant<SimulationState<2>, SimulationState<3>, SimulationState<4>>;

AnySimulationState read_simulation_state(Reader& r, const std::string& path) {
  const double dim = r.num("dim"), n = r.num("n");
  if (!(n >= 1 && n <= 1e9 && n == std::floor(n)))
    throw PointFileError(path + ": the checkpoint's grain count " + std::to_string(n) + " is not a whole number 1..1e9");
  const auto grains = static_cast<std::size_t>(n);
  if (dim == 2) return simulation_state<2>(r, path, grains);
  if (dim == 3) return simulation_state<3>(r, path, grains);
  if (dim == 4) return simulation_state<4>(r, path, grains);
  throw PointFileError(path + ": the checkpoint's dimension " + std::to_string(dim) + " is not 2, 3 or 4");
}

// Checkpoints before the two-level list lack outer_x0 and outer_time0: the
// state keeps them empty, and VerletList::restore searches the cells as they
// were at x0.
void read_outer_list(Reader& r, const std::string& path, AnySimulationState& sim) {
  if (!r.g.nameExists("outer_x0")) return;
  std::visit(
      [&](auto& st) {
        constexpr int D = static_cast<int>(std::tuple_size_v<std::decay_t<decltype(st.list.x0)>>);
        const std::size_t n = st.particles.size();
        const std::vector<double> outer = r.array("outer_x0");
        const double outer_time0 = r.num("outer_time0");
        if (outer.empty()) return;  // as written for a state without the outer list
        if (outer.size() != D * n)
          throw PointFileError(path + ": the checkpoint's outer_x0 does not hold " + std::to_string(n) + " grains");
        split_axes<D>(outer, n, st.list.outer_x0);
        st.list.outer_time0 = outer_time0;
      },
      sim);
}

}  // namespace

void write_checkpoint(const std::string& path, const PointCheckpoint& c, const PointIdentity& id) {
  write_h5(path, [&](H5::H5File& f, Checksum& sum) {
    write_params({f.createGroup("/inputs"), &sum}, id.params);
    Writer w{f.createGroup("/checkpoint"), &sum};
    w.text("scene_hash", id.scene_hash);
    w.num("point", static_cast<double>(id.index));
    std::visit([&](const auto& st) { write_simulation_state(w, st); }, c.simulation);
    w.num("relax_iterations", c.relax_iterations);
    w.num("wall_seconds", c.wall_seconds);
    w.array("series_wall", c.series.walls);
    w.num("target_reached", c.target_reached ? 1.0 : 0.0);
    w.num("finished", c.finished ? 1.0 : 0.0);
    // g(r): empty arrays and zeros where the point takes none.
    const PairCorrelationState gr = c.pair_correlation.value_or(PairCorrelationState{});
    w.array("gr_chunks", gr.chunks);
    w.array("gr_current", gr.current);
    w.num("gr_in_current", static_cast<double>(gr.in_current));
    w.num("gr_configurations", static_cast<double>(gr.configurations));
    w.num("gr_n", gr.n);
    w.num("gr_density", gr.density);
    w.num("gr_chunk", static_cast<double>(gr.chunk));
    const SeriesBlocks::State& sb = c.series;
    const SeriesRow& q = sb.partial_sum;  // strain, then the sums of the other fields; empty: no partial block
    w.num("series_block", static_cast<double>(sb.block));
    w.array("series_partial", sb.partial_count > 0 ? std::vector<double>{q.strain, q.T, q.S, q.P, q.Z, q.S_kinetic, q.P_kinetic}
                                                   : std::vector<double>{});
    w.num("series_partial_count", static_cast<double>(sb.partial_count));
    w.num("series_partial_wall", sb.partial_wall);
    w.num("series_measurements", static_cast<double>(sb.measurements));
    std::visit([&](const auto& st) { write_outer_list(w, st); }, c.simulation);
    write_series({f.createGroup("/series"), &sum}, sb.rows);
  });
}

PointCheckpoint read_checkpoint(const std::string& path, const PointIdentity& id) {
  return read_h5(path, [&](H5::H5File& f, Checksum& sum) {
    // Older checkpoints have no /inputs and no point index: scene hash alone.
    const bool identified = f.nameExists("/inputs");
    const RunParams inputs = identified ? read_params({f.openGroup("/inputs"), &sum}) : id.params;
    Reader r{f.openGroup("/checkpoint"), &sum};
    PointCheckpoint c;
    const std::string hash = r.text("scene_hash");
    if (!identified && hash != id.scene_hash && (id.legacy_scene_hash.empty() || hash != id.legacy_scene_hash))
      throw PointFileError(path + ": checkpoint of another scene");
    if (identified) {
      const long point = static_cast<long>(r.num("point"));
      if (point != static_cast<long>(id.index))
        throw PointFileError(path + ": the checkpoint of point " + std::to_string(point) + ", not of point " +
                             std::to_string(id.index));
      if (const std::string d = inputs_mismatch(inputs, id.params); !d.empty())
        throw PointFileError(path + ": not point " + std::to_string(id.index) + "'s inputs (" + d + ")");
      if (id.params.threads > 0 && inputs.threads != id.params.threads)
        throw ThreadCountMismatch(path + ": run with --threads " + std::to_string(inputs.threads) + ", resumed with " +
                                  std::to_string(id.params.threads) +
                                  " (the thread count changes the rounding of the measured sums, and with the scalar pair loop the trajectory): resume with --threads " +
                                  std::to_string(inputs.threads) + ", or delete the checkpoint to start afresh");
    }
    c.simulation = read_simulation_state(r, path);
    c.relax_iterations = static_cast<int>(r.num("relax_iterations"));
    c.wall_seconds = r.num("wall_seconds");
    SeriesBlocks::State& sb = c.series;
    sb.walls = r.array("series_wall");
    c.target_reached = r.num("target_reached") != 0.0;
    c.finished = r.num("finished") != 0.0;
    PairCorrelationState gr;
    gr.chunks = r.array("gr_chunks");
    gr.current = r.array("gr_current");
    gr.in_current = static_cast<long>(r.num("gr_in_current"));
    gr.configurations = static_cast<long>(r.num("gr_configurations"));
    gr.n = r.num("gr_n");
    gr.density = r.num("gr_density");
    gr.chunk = static_cast<long>(r.num("gr_chunk"));
    if (!gr.current.empty()) c.pair_correlation = std::move(gr);  // empty: the point takes no g(r)
    const bool blocked = r.g.attrExists("series_block");  // checkpoints before series blocks kept every measurement
    if (blocked) {
      sb.block = static_cast<long>(r.num("series_block"));
      const std::vector<double> q = r.array("series_partial");
      sb.partial_count = static_cast<long>(r.num("series_partial_count"));
      if (sb.partial_count > 0) {
        if (q.size() != 7) throw PointFileError(path + ": the partial series block is not 7 numbers");
        sb.partial_sum = {q[0], q[1], q[2], q[3], q[4], q[5], q[6]};
      }
      sb.partial_wall = r.num("series_partial_wall");
      sb.measurements = static_cast<long>(r.num("series_measurements"));
    }
    read_outer_list(r, path, c.simulation);
    sb.rows = read_series({f.openGroup("/series"), &sum});
    if (!blocked) sb.measurements = static_cast<long>(sb.rows.size());
    return c;
  });
}

}  // namespace jamscale
