#include "merge.h"

#include <algorithm>
#include <filesystem>

#include "grid.h"
#include "params_check.h"

namespace jamscale::cli {

MergeSummary merge_directory(const std::string& dir, const Scene& scene, const Provenance& prov) {
  MergeSummary s;
  s.total = scene.points();
  std::vector<PointRecord> recs;
  for (std::size_t k = 0; k < scene.points(); ++k) {
    const std::string path = point_path(dir, k);
    if (!std::filesystem::exists(path)) {
      s.problems.push_back("point " + std::to_string(k) + " missing (" + path + ")");
      continue;
    }
    try {
      PointRecord rec = read_point_file(path);
      // A file copied over another point's is named, not used.
      check_point_identity(path, rec, {"", k, scene.point(k)});
      recs.push_back(std::move(rec));
    } catch (const PointFileError& e) {
      s.problems.push_back(e.what());
    }
  }
  s.present = recs.size();
  for (const auto& r : recs) s.point_seconds += r.result.wall_seconds;
  std::stable_sort(recs.begin(), recs.end(), [](const PointRecord& a, const PointRecord& b) {
    return a.params.phi != b.params.phi ? a.params.phi < b.params.phi : a.params.gdot < b.params.gdot;
  });

  Table t;
  auto col = [&](const std::string& name, auto get) {
    std::vector<double> v;
    v.reserve(recs.size());
    for (const auto& r : recs) v.push_back(get(r));
    t.add_column(name, std::move(v));
  };
  col("phi", [](const PointRecord& r) { return r.params.phi; });
  col("gdot", [](const PointRecord& r) { return r.params.gdot; });
  const std::pair<const char*, Estimate RunResult::*> observables[] = {
      {"T", &RunResult::T}, {"S", &RunResult::S}, {"P", &RunResult::P}, {"omega", &RunResult::omega},
      {"Z", &RunResult::Z}};
  for (const auto& [name, field] : observables) {
    if (std::find(scene.observables.begin(), scene.observables.end(), name) == scene.observables.end()) continue;
    const auto f = field;
    col(name, [f](const PointRecord& r) { return (r.result.*f).value; });
    col(std::string(name) + "_err", [f](const PointRecord& r) { return (r.result.*f).err; });
  }
  if (scene.base.gr_r_max > 0.0) {  // the first peak of g(r), Sec. IV F
    auto peak = [](const PointRecord& r) {
      return r.result.pair_correlation ? first_peak(*r.result.pair_correlation) : FirstPeak{NAN, NAN, NAN, NAN, NAN};
    };
    col("g0", [&](const PointRecord& r) { return peak(r).g0; });
    col("g0_err", [&](const PointRecord& r) { return peak(r).g0_err; });
    col("h0", [&](const PointRecord& r) { return peak(r).h0; });
    col("h0_err", [&](const PointRecord& r) { return peak(r).h0_err; });
  }
  col("N", [](const PointRecord& r) { return double(r.params.n); });
  col("D", [](const PointRecord& r) { return double(r.params.dim); });
  col("strain", [](const PointRecord& r) { return r.result.strain; });
  col("discarded_strain", [](const PointRecord& r) { return r.result.discarded_strain; });
  col("steps", [](const PointRecord& r) { return double(r.result.steps); });
  col("seed", [](const PointRecord& r) { return double(r.params.seed); });
  col("converged", [](const PointRecord& r) {
    const auto& x = r.result;
    return double(x.T.converged && x.S.converged && x.P.converged && x.omega.converged && x.Z.converged);
  });

  const RunParams& b = scene.base;
  t.metadata = {{"format", "jamscale table 2"},  // 2: with its checksum line (sim/table/table.cc)
                {"scene", scene.name},
                {"scene_description", scene.description},
                {"scene_hash", scene_hash(scene.text)},
                {"D", std::to_string(b.dim)},
                {"dispersion", to_string(b.dispersion)},
                {"law", to_string(b.law.law)},
                {"delta", format_number(b.law.law == ElasticLaw::lj ? 1.0 : b.law.delta)},
                {"damping", to_string(b.law.damping)},
                {"k", format_number(b.law.k)},
                {"eta", format_number(b.law.eta)},
                {"epsilon", format_number(b.law.epsilon)},
                {"dt", format_number(b.dt)},
                {"gr_dr", format_number(b.gr_dr)},
                {"gr_r_min", format_number(b.gr_r_min)},
                {"N", std::to_string(b.n)},
                {"points", std::to_string(s.present) + " of " + std::to_string(s.total)},
                {"units", "m = sigma_0 = k = 1 (epsilon = 1 for lj); *_err are one standard error"}};
  for (const auto& [k, v] : prov)
    if (k != "date" && k != "host") t.metadata.emplace_back("jamscale_" + k, v);
  write_table_h5(dir + "/table.h5", t);
  write_table_csv(dir + "/table.csv", t);
  return s;
}

}  // namespace jamscale::cli
