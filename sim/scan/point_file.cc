#include "point_file.h"

#include "atomic_file.h"

#include <H5Cpp.h>
#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <thread>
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

void write_params(Writer w, const RunParams& p) {
  w.num("dim", p.dim);
  w.text("dispersion", to_string(p.dispersion));
  w.text("law", to_string(p.law.law));
  w.num("delta", p.law.delta);
  w.text("damping", to_string(p.law.damping));
  w.num("k", p.law.k);
  w.num("eta", p.law.eta);
  w.num("epsilon", p.law.epsilon);
  w.num("phi", p.phi);
  w.num("gdot", p.gdot);
  w.num("n", p.n);
  w.num("dt", p.dt);
  w.num("strain", p.strain);
  w.num("discard_strain", p.discard_strain);
  w.num("target_error", p.target_error);
  w.text("target_observable", p.target_observable);
  w.num("seed", static_cast<double>(p.seed));
  w.num("sample_every", p.sample_every);
  w.num("skin", p.skin);
  w.num("threads", p.threads);
  w.num("gr_r_max", p.gr_r_max);
  w.num("gr_dr", p.gr_dr);
  w.num("gr_r_min", p.gr_r_min);
  w.num("gr_every", p.gr_every);
}

RunParams read_params(Reader r) {
  RunParams p;
  p.dim = static_cast<int>(r.num("dim"));
  p.dispersion = parse_dispersion(r.text("dispersion")).value_or(Dispersion::poly);
  p.law.law = parse_law(r.text("law")).value_or(ElasticLaw::power);
  p.law.delta = r.num("delta");
  p.law.damping = parse_damping(r.text("damping")).value_or(Damping::linear);
  p.law.k = r.num("k");
  p.law.eta = r.num("eta");
  p.law.epsilon = r.num("epsilon");
  p.phi = r.num("phi");
  p.gdot = r.num("gdot");
  p.n = static_cast<int>(r.num("n"));
  p.dt = r.num("dt");
  p.strain = r.num("strain");
  p.discard_strain = r.num("discard_strain");
  p.target_error = r.num("target_error");
  p.target_observable = r.text("target_observable");
  p.seed = static_cast<std::uint64_t>(r.num("seed"));
  p.sample_every = static_cast<int>(r.num("sample_every"));
  p.skin = r.num("skin");
  // Files before these were recorded: the thread count they ran with, and
  // g(r) settings unknown (NaN: inputs_mismatch does not compare them).
  p.threads = static_cast<int>(r.num_or("threads", 1));
  p.gr_r_max = r.num_or("gr_r_max", NAN);
  p.gr_dr = r.num_or("gr_dr", 0.01);
  p.gr_r_min = r.num_or("gr_r_min", 0.0);
  p.gr_every = static_cast<int>(r.num_or("gr_every", 10));
  return p;
}

std::string num_text(double x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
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
  const std::pair<const char*, std::pair<double, double>> nums[] = {
      {"dim", {a.dim, b.dim}},
      {"delta", {a.law.delta, b.law.delta}},
      {"k", {a.law.k, b.law.k}},
      {"eta", {a.law.eta, b.law.eta}},
      {"epsilon", {a.law.epsilon, b.law.epsilon}},
      {"phi", {a.phi, b.phi}},
      {"gdot", {a.gdot, b.gdot}},
      {"n", {a.n, b.n}},
      {"dt", {a.dt, b.dt}},
      {"strain", {a.strain, b.strain}},
      {"discard_strain", {a.discard_strain, b.discard_strain}},
      {"target_error", {a.target_error, b.target_error}},
      {"seed", {static_cast<double>(a.seed), static_cast<double>(b.seed)}},
      {"sample_every", {a.sample_every, b.sample_every}},
      {"skin", {a.skin, b.skin}}};
  for (const auto& [name, v] : nums)
    if (v.first != v.second) return std::string(name) + " " + num_text(v.first) + ", not " + num_text(v.second);
  // g(r) changes the cadence and what the file holds; compared where the file records it.
  if (!std::isnan(a.gr_r_max)) {
    if (a.gr_r_max != b.gr_r_max) return "gr_r_max " + num_text(a.gr_r_max) + ", not " + num_text(b.gr_r_max);
    if (a.gr_r_max > 0) {
      const std::pair<const char*, std::pair<double, double>> gr[] = {
          {"gr_dr", {a.gr_dr, b.gr_dr}}, {"gr_r_min", {a.gr_r_min, b.gr_r_min}}, {"gr_every", {a.gr_every, b.gr_every}}};
      for (const auto& [name, v] : gr)
        if (v.first != v.second) return std::string(name) + " " + num_text(v.first) + ", not " + num_text(v.second);
    }
  }
  const std::pair<const char*, std::pair<std::string, std::string>> texts[] = {
      {"dispersion", {to_string(a.dispersion), to_string(b.dispersion)}},
      {"law", {to_string(a.law.law), to_string(b.law.law)}},
      {"damping", {to_string(a.law.damping), to_string(b.law.damping)}},
      {"target_observable", {a.target_observable, b.target_observable}}};
  for (const auto& [name, v] : texts)
    if (v.first != v.second) return std::string(name) + " " + v.first + ", not " + v.second;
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

void write_checkpoint(const std::string& path, const PointCheckpoint& c, const PointIdentity& id) {
  write_h5(path, [&](H5::H5File& f, Checksum& sum) {
    write_params({f.createGroup("/inputs"), &sum}, id.params);
    Writer w{f.createGroup("/checkpoint"), &sum};
    w.text("scene_hash", id.scene_hash);
    w.num("point", static_cast<double>(id.index));
    w.num("dim", c.dim);
    w.num("n", static_cast<double>(c.n));
    w.array("x", c.x);
    w.array("v", c.v);
    w.array("x0", c.x0);
    w.array("sigma", c.sigma);
    w.num("time", c.time);
    w.num("time0", c.time0);
    w.num("steps", static_cast<double>(c.steps));
    w.num("builds", static_cast<double>(c.builds));
    w.num("relax_iterations", c.relax_iterations);
    w.num("wall_seconds", c.wall_seconds);
    w.array("series_wall", c.series.walls);
    w.num("target_reached", c.target_reached ? 1.0 : 0.0);
    w.num("finished", c.finished ? 1.0 : 0.0);
    w.array("gr_chunks", c.gr_chunks);
    w.array("gr_current", c.gr_current);
    w.num("gr_in_current", static_cast<double>(c.gr_in_current));
    w.num("gr_configurations", static_cast<double>(c.gr_configurations));
    w.num("gr_n", c.gr_n);
    w.num("gr_density", c.gr_density);
    w.num("gr_chunk", static_cast<double>(c.gr_chunk));
    const SeriesBlocks::State& sb = c.series;
    const SeriesRow& q = sb.partial_sum;  // strain, then the sums of the other fields; empty: no partial block
    w.num("series_block", static_cast<double>(sb.block));
    w.array("series_partial", sb.partial_count > 0 ? std::vector<double>{q.strain, q.T, q.S, q.P, q.Z, q.S_kinetic, q.P_kinetic}
                                                   : std::vector<double>{});
    w.num("series_partial_count", static_cast<double>(sb.partial_count));
    w.num("series_partial_wall", sb.partial_wall);
    w.num("series_measurements", static_cast<double>(sb.measurements));
    w.array("outer_x0", c.outer_x0);
    w.num("outer_time0", c.outer_time0);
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
                                  " (the thread count changes the trajectory): resume with --threads " +
                                  std::to_string(inputs.threads) + ", or delete the checkpoint to start afresh");
    }
    c.dim = static_cast<int>(r.num("dim"));
    c.n = static_cast<long>(r.num("n"));
    c.x = r.array("x");
    c.v = r.array("v");
    c.x0 = r.array("x0");
    c.sigma = r.array("sigma");
    c.time = r.num("time");
    c.time0 = r.num("time0");
    c.steps = static_cast<long>(r.num("steps"));
    c.builds = static_cast<long>(r.num("builds"));
    c.relax_iterations = static_cast<int>(r.num("relax_iterations"));
    c.wall_seconds = r.num("wall_seconds");
    SeriesBlocks::State& sb = c.series;
    sb.walls = r.array("series_wall");
    c.target_reached = r.num("target_reached") != 0.0;
    c.finished = r.num("finished") != 0.0;
    c.gr_chunks = r.array("gr_chunks");
    c.gr_current = r.array("gr_current");
    c.gr_in_current = static_cast<long>(r.num("gr_in_current"));
    c.gr_configurations = static_cast<long>(r.num("gr_configurations"));
    c.gr_n = r.num("gr_n");
    c.gr_density = r.num("gr_density");
    c.gr_chunk = static_cast<long>(r.num("gr_chunk"));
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
    if (r.g.nameExists("outer_x0")) {  // checkpoints before the two-level list lack both
      c.outer_x0 = r.array("outer_x0");
      c.outer_time0 = r.num("outer_time0");
    }
    sb.rows = read_series({f.openGroup("/series"), &sum});
    if (!blocked) sb.measurements = static_cast<long>(sb.rows.size());
    return c;
  });
}

}  // namespace jamscale
