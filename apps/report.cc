#include "report.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "atomic_file.h"
#include "cli_common.h"
#include "exponents.h"
#include "fit_tools.h"
#include "grid.h"
#include "master_curve.h"
#include "report_analyses.h"
#include "report_tools.h"

namespace jamscale::cli {

namespace fs = std::filesystem;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8 | (unsigned char)in[i + 2];
    out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], t[v & 63]};
  }
  if (i + 1 == in.size()) {
    const unsigned v = (unsigned char)in[i] << 16;
    out += {t[v >> 18], t[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == in.size()) {
    const unsigned v = (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8;
    out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], '='};
  }
  return out;
}

// A figure in the HTML page: its SVG, embedded (the page stands alone).
std::string figure_html(const std::string& fig_dir, const Figure& f) {
  return "<figure><img alt='" + f.name + "' src='data:image/svg+xml;base64," + base64(slurp(fig_dir + "/" + f.name + ".svg")) +
         "'><figcaption>" + f.caption + "</figcaption></figure>";
}

// The analyses section leaves a placeholder per figure: the image goes in, inline.
void embed_figures(AnalysesSection& sec, const std::string& fig_dir) {
  for (const auto& f : sec.figures) {
    const std::string mark = "<figure data-figure='" + f.name + "'></figure>";
    const auto at = sec.html.find(mark);
    if (at != std::string::npos)
      sec.html.replace(at, mark.size(), figure_html(fig_dir, f));
  }
}

// A collection's report: its joint analyses and links to each part's report.
std::string write_collection_report(const std::string& dir, const nlohmann::json& an) {
  const std::string fig_dir = dir + "/report";
  fs::create_directories(fig_dir);
  AnalysesSection sec = render_analyses(an["analyses"], fig_dir);
  const std::string name = an.value("collection", std::string("collection"));
  std::ostringstream md, html, parts;
  for (const auto& p : an["parts"])
    parts << "- " << p["scene"].get<std::string>() << " (Delta = " << num(p["delta"].get<double>()) << "): "
          << p["dir"].get<std::string>() << "/report.html\n";
  const auto& prov = an["provenance"];
  std::ostringstream provenance;
  provenance << "- collection: " << an.value("path", std::string("?")) << "\n- jamscale " << prov.value("version", "")
             << ", commit " << prov.value("git_commit", "") << ", host " << prov.value("host", "") << ", "
             << prov.value("date", "") << "\n- command: `" << prov.value("command_line", "") << "`\n";
  md << "# jamscale report: " << name << "\n\n" << an.value("description", std::string()) << "\n\n## Parts\n\n"
     << parts.str() << sec.md << "## Provenance\n\n" << provenance.str();
  write_file_atomically(dir + "/report.md", md.str());
  embed_figures(sec, fig_dir);
  html << "<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>jamscale report: " << html_escape(name)
       << "</title>\n<style>body{font-family:sans-serif;max-width:1100px;margin:auto}table{border-collapse:collapse}"
          "td,th{border:1px solid #ccc;padding:3px 6px}img{max-width:100%}</style></head><body>\n<h1>jamscale report: "
       << html_escape(name) << "</h1>\n<h2>Parts</h2><pre>" << html_escape(parts.str()) << "</pre>\n" << sec.html
       << "<h2>Provenance</h2><pre>" << html_escape(provenance.str()) << "</pre>\n</body></html>\n";
  write_file_atomically(dir + "/report.html", html.str());
  return dir + "/report.html";
}

}  // namespace

namespace {

// The report's first screen: phi_J (joint, and each observable alone, with
// the consistency check), the exponents against mean-field and Hatano, and
// the verdict per window. Every number carries the data-key of the parameter
// table (OBS.MODE.PARAM.FIELD), so the browser test checks it against
// analysis.json too.
struct Answer {
  std::string html, md;
};

Answer the_answer(const nlohmann::json& an) {
  std::ostringstream h, m;
  auto cell = [&](const std::string& key, const nlohmann::json& p, bool with_err) {
    if (!p.is_object() || !p.contains("value") || !p["value"].is_number()) return std::string("not identifiable");
    std::ostringstream c;
    c << "<span class='num' data-key='" << key << ".value' data-value='" << exact(p["value"].get<double>()) << "'>"
      << num(p["value"].get<double>(), 6) << "</span>";
    if (with_err && p.contains("err") && !p.contains("fixed"))
      c << " &plusmn; <span class='num' data-key='" << key << ".err' data-value='" << exact(p["err"].get<double>())
        << "'>" << num(p["err"].get<double>(), 2) << "</span>";
    return c.str();
  };
  auto text = [&](const nlohmann::json& p) {
    if (!p.is_object() || !p.contains("value") || !p["value"].is_number()) return std::string("not identifiable");
    return num(p["value"].get<double>(), 6) + " +- " + (p.contains("err") ? num(p["err"].get<double>(), 2) : "?");
  };
  h << "<section id='answer'><h2>The answer</h2>\n";
  m << "## The answer\n\n";
  const nlohmann::json& obs = an.at("observables");
  if (an.contains("joint") && !an["joint"].contains("error")) {
    const auto& j = an["joint"];
    h << "<p class='headline'><b>phi_J = " << cell("joint.free.phi_J", j["phi_J"], true) << "</b> (one phi_J for";
    m << "**phi_J = " << text(j["phi_J"]) << "** (one phi_J for";
    for (const auto& [name, oa] : obs.items()) h << " " << name, m << " " << name;
    h << "; chi2/dof " << num(j.value("chi2_per_dof", NAN), 3) << ")</p>\n";
    m << "; chi2/dof " << num(j.value("chi2_per_dof", NAN), 3) << ")\n\n";
    if (j.contains("phi_J_consistency") && !j["phi_J_consistency"].value("checked", false)) {
      h << "<p id='consistency'>phi_J of the observables not cross-checked (fewer than two single fits determine it).</p>\n";
      m << "phi_J of the observables not cross-checked (fewer than two single fits determine it).\n\n";
    } else if (j.contains("phi_J_consistency")) {
      const auto& c = j["phi_J_consistency"];
      const bool tension = c.value("tension", false);
      h << "<p id='consistency'>" << (tension ? "<b>The observables disagree on phi_J</b>" : "The observables agree on phi_J")
        << ": chi2 = " << num(c.value("chi2", NAN), 3) << " for " << c.value("dof", 0) << " dof (p = "
        << num(c.value("p_value", NAN), 2) << ", Birge ratio " << num(c.value("birge_ratio", NAN), 3) << ")"
        << (tension ? "; the joint error bar includes the tension (it was +- " + num(c.value("joint_err_before", NAN), 2) + ")"
                    : std::string())
        << ".</p>\n";
      m << (tension ? "**The observables disagree on phi_J**" : "The observables agree on phi_J") << ": chi2 = "
        << num(c.value("chi2", NAN), 3) << " for " << c.value("dof", 0) << " dof (p = " << num(c.value("p_value", NAN), 2)
        << ", Birge ratio " << num(c.value("birge_ratio", NAN), 3) << ").\n\n";
    }
  }
  h << "<table id='answer-table'><tr><th>observable</th><th>phi_J alone</th><th>a (phi exponent)</th><th>mean-field</th>"
       "<th>Hatano</th><th>b (rate exponent)</th><th>mean-field</th><th>Hatano</th><th>chi2/dof</th></tr>\n";
  m << "| observable | phi_J alone | a | mean-field | Hatano | b | mean-field | Hatano | chi2/dof |\n"
       "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& [name, oa] : obs.items()) {
    if (!oa.contains("free") || oa["free"].contains("error")) continue;
    const auto& f = oa["free"];
    const ExponentNames nm = exponent_names(*parse_observable(name));
    auto pred = [&](const char* p, const char* k) {
      return f["predictions"].contains(p) && f["predictions"][p].contains(k) ? num(f["predictions"][p][k].get<double>(), 3)
                                                                              : std::string("-");
    };
    const std::string key = name + ".free.";
    h << "<tr><td>" << name << "</td><td>" << cell(key + "phi_J", f["phi_J"], true) << "</td><td>"
      << cell(key + nm.phi, f[nm.phi], true) << "</td><td>" << pred(nm.phi, "mean_field") << "</td><td>"
      << pred(nm.phi, "hatano") << "</td><td>" << cell(key + nm.gamma, f[nm.gamma], true) << "</td><td>"
      << pred(nm.gamma, "mean_field") << "</td><td>" << pred(nm.gamma, "hatano") << "</td><td>"
      << num(f.value("chi2_per_dof", NAN), 3) << "</td></tr>\n";
    m << "| " << name << " | " << text(f["phi_J"]) << " | " << text(f[nm.phi]) << " | " << pred(nm.phi, "mean_field") << " | "
      << pred(nm.phi, "hatano") << " | " << text(f[nm.gamma]) << " | " << pred(nm.gamma, "mean_field") << " | "
      << pred(nm.gamma, "hatano") << " | " << num(f.value("chi2_per_dof", NAN), 3) << " |\n";
  }
  h << "</table>\n";
  // The window test of each free fit: which parameters stay put.
  h << "<h3>Stable across windows of gdot?</h3><ul id='window-test'>\n";
  m << "\n### Stable across windows of gdot?\n\n";
  for (const auto& [name, oa] : obs.items()) {
    if (!oa.contains("window_test")) continue;
    const auto& wt = oa["window_test"];
    std::ostringstream line;
    line << name << " (" << wt["windows"].size() << " windows, the upper limit lowered and the lower raised): ";
    bool first = true;
    for (const auto& [p, v] : wt["parameters"].items()) {
      line << (first ? "" : ", ") << p << " " << (v.value("stable", true) ? "stable" : "moves") << " ("
           << num(v.value("shift_in_combined_errors", NAN), 2) << " combined errors at most)";
      first = false;
    }
    h << "<li>" << line.str() << "</li>\n";
    m << "- " << line.str() << "\n";
  }
  h << "</ul>\n<h3>Mean-field or Hatano, per window</h3><ul id='window-verdicts'>\n";
  m << "\n### Mean-field or Hatano, per window\n\n";
  for (const auto& [name, oa] : obs.items()) {
    if (!oa.contains("verdict")) continue;
    h << "<li><b>" << name << "</b>, all rates: " << oa["verdict"].get<std::string>();
    m << "- **" << name << "**, all rates: " << oa["verdict"].get<std::string>();
    if (oa.contains("window_verdicts"))
      for (const auto& w : oa["window_verdicts"]) {
        h << "; " << w["window"].get<std::string>() << ": " << w["verdict"].get<std::string>();
        m << "; " << w["window"].get<std::string>() << ": " << w["verdict"].get<std::string>();
      }
    h << "</li>\n";
    m << "\n";
  }
  h << "</ul></section>\n";
  m << "\n";
  return {h.str(), m.str()};
}

}  // namespace

std::string write_report(const std::string& dir) {
  const std::string apath = dir + "/analysis.json";
  if (!fs::exists(apath)) throw InvalidValue("report: " + apath + " missing; run jamscale pipeline first");
  return write_report(dir, nlohmann::json::parse(slurp(apath)));
}

std::string write_report(const std::string& dir, const nlohmann::json& an) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
    throw InvalidValue("report: gnuplot not found (Debian: apt-get install gnuplot-nox)");
  if (an.contains("collection")) return write_collection_report(dir, an);
  const std::string table_path = an.at("table").get<std::string>();
  const Table table = load_table(table_path);
  const double delta = an.at("delta").get<double>();
  const std::string fig_dir = dir + "/report";
  fs::create_directories(fig_dir);
  std::vector<Figure> figures;

  for (const auto& [obs_name, oa] : an.at("observables").items()) {
    const Observable obs = *parse_observable(obs_name);
    const ExponentNames nm = exponent_names(obs);
    const CollapseData d = load_observable(table, table_path, obs, 0);
    const nlohmann::json& free = oa.at("free");
    if (free.contains("error")) continue;
    const ExponentPair mf = mean_field(obs, delta);
    const auto ht = hatano(obs, delta);

    // 1. Raw data: X against gdot, one curve per phi.
    {
      const std::string name = "raw_" + obs_name;
      std::ofstream dat(fig_dir + "/" + name + ".dat");
      std::map<double, std::vector<std::size_t>> by_phi;
      for (std::size_t i = 0; i < d.size(); ++i) by_phi[d.phi[i]].push_back(i);
      dat << "# gdot " << obs_name << " " << obs_name << "_err, one block per phi\n";
      std::ostringstream plot;
      int block = 0;
      for (const auto& [phi, idx] : by_phi) {
        dat << "# phi = " << exact(phi) << "\n";
        for (std::size_t i : idx) dat << exact(d.gdot[i]) << " " << exact(d.value[i]) << " " << exact(d.err[i]) << "\n";
        dat << "\n\n";
        plot << (block ? ", \\\n     " : "plot ") << "'" << name << ".dat' index " << block
             << " using 1:2:3 with yerrorlines title 'phi = " << num(phi) << "'";
        ++block;
      }
      dat.close();
      std::ofstream gp(fig_dir + "/" + name + ".gp");
      gp << header(name, "shear rate gdot", obs_name, true, true) << plot.str() << "\n";
      gp.close();
      if (gnuplot(fig_dir, name))
        figures.push_back({name, obs_name + " against gdot for each phi (raw data, one standard error)"});
    }
    // 2. Collapse in the paper's two-branch form: the free fit, and the
    // mean-field exponents with phi_J fitted (Figs. S_Dhalf, S_Dtwo, S_LJ, S:elastic).
    for (const std::string mode : {"free", "mean-field"}) {
      if (!oa.contains(mode) || oa[mode].contains("error")) continue;
      const nlohmann::json& fit = oa[mode];
      auto value = [&](const char* k, double def) {
        return fit.contains(k) && fit[k]["value"].is_number() ? fit[k]["value"].get<double>() : def;
      };
      const double phi_J = value("phi_J", NAN), a = value(nm.phi, NAN), b = value(nm.gamma, NAN);
      if (!(std::isfinite(phi_J) && std::isfinite(a) && std::isfinite(b))) continue;
      const std::string name = (mode == "free" ? "collapse_" : "collapse_mf_") + obs_name;
      std::ofstream dat(fig_dir + "/" + name + ".dat");
      // With a fitted correction to scaling, X = (scaling form) (1 + c (r gdot)^w): the data are divided by
      // that factor, so that they lie on the master curves, which are drawn without it.
      const double corr_c = value("correction", 0.0), corr_w = value("correction_exponent", NAN);
      const double corr_r = value("rate_scale", NAN);
      const bool corrected = corr_c != 0.0 && std::isfinite(corr_w) && std::isfinite(corr_r);
      auto correction = [&](double gdot) { return corrected ? 1.0 + corr_c * std::pow(corr_r * gdot, corr_w) : 1.0; };
      dat << "# gdot/|Phi|^(a/b)  X/|Phi|^a  err" << (corrected ? " (X divided by 1 + c (r gdot)^w)" : "")
          << "; block 0 jammed (Phi > 0), block 1 unjammed (Phi < 0)\n";
      for (int branch : {1, -1}) {
        for (std::size_t i = 0; i < d.size(); ++i) {
          const double Phi = d.phi[i] - phi_J;
          if (Phi * branch <= 0) continue;
          const double s = std::pow(std::abs(Phi), a) * correction(d.gdot[i]);
          dat << exact(d.gdot[i] / std::pow(std::abs(Phi), a / b)) << " " << exact(d.value[i] / s) << " "
              << exact(d.err[i] / s) << "\n";
        }
        dat << "\n\n";
      }
      // The fitted master curve of each branch (blocks 2 jammed, 3 unjammed):
      // with u = Phi / (r gdot)^(b/a), x = gdot / |Phi|^(a/b) = |u|^(-a/b) / r
      // and X / |Phi|^a = A |u|^(-a) H(u) (the correction to scaling, which
      // depends on gdot apart, left out), over the data's range of |u|.
      const double A = value("A", NAN), r = value("rate_scale", NAN);
      const bool curve = fit.contains("master_curve") && fit["master_curve"].contains(obs_name) && std::isfinite(A) &&
                         std::isfinite(r);
      if (curve) {
        const auto& mc = fit["master_curve"][obs_name];
        const ClampedSpline spline(mc["knots_zeta"].get<std::vector<double>>());
        const std::vector<double> y = mc["spline"].get<std::vector<double>>();
        const Asymptotes as = asymptotes(obs);
        const double jp = a * (1 - as.c_jammed / b), jm = a * (1 - as.c_unjammed / b);
        for (int branch : {1, -1}) {
          double lo = INFINITY, hi = 0;
          for (std::size_t i = 0; i < d.size(); ++i) {
            const double Phi = d.phi[i] - phi_J;
            if (Phi * branch <= 0) continue;
            const double u = std::abs(Phi) / std::pow(r * d.gdot[i], b / a);
            lo = std::min(lo, u), hi = std::max(hi, u);
          }
          if (hi > lo)
            for (int k = 0; k <= 200; ++k) {
              const double u = lo * std::pow(hi / lo, k / 200.0);
              const double lnH = log_master_curve(branch * u, jp, jm, spline, y.data());
              dat << exact(std::pow(u, -a / b) / r) << " " << exact(A * std::pow(u, -a) * std::exp(lnH)) << "\n";
            }
          dat << "\n\n";
        }
      }
      // The curves' 16-84 % band over the bootstrap replicas (blocks 4 jammed, 5 unjammed).
      const bool band = curve && fit["master_curve"][obs_name].contains("band_jammed") &&
                        fit["master_curve"][obs_name].contains("band_unjammed");
      if (band)
        for (const char* key : {"band_jammed", "band_unjammed"}) {
          for (const auto& q : fit["master_curve"][obs_name][key])
            dat << exact(q[0].get<double>()) << " " << exact(q[1].get<double>()) << " " << exact(q[2].get<double>()) << "\n";
          dat << "\n\n";
        }
      dat.close();
      // Guides for the zero-shear limits pass through each branch's point of
      // smallest scaled rate. The critical guide takes the fitted amplitude
      // where the fit has one, else passes between the branches where they
      // meet: through the log-midpoint of each branch's point of scaled rate
      // nearest 1.
      double ux = INFINITY, uy = 0, jx = INFINITY, jy = 0;
      double near1[2] = {INFINITY, INFINITY}, log_c[2] = {NAN, NAN};  // [jammed, unjammed]
      for (std::size_t i = 0; i < d.size(); ++i) {
        const double Phi = d.phi[i] - phi_J;
        if (Phi == 0) continue;
        const double x = d.gdot[i] / std::pow(std::abs(Phi), a / b), y = d.value[i] / std::pow(std::abs(Phi), a);
        if (Phi < 0 && x < ux) ux = x, uy = y;
        if (Phi > 0 && x < jx) jx = x, jy = y;
        const int k = Phi > 0 ? 0 : 1;
        if (std::abs(std::log(x)) < near1[k]) near1[k] = std::abs(std::log(x)), log_c[k] = std::log(y) - b * std::log(x);
      }
      double crit_amplitude = value("A", NAN) * std::pow(value("rate_scale", 1.0), b);
      if (!std::isfinite(crit_amplitude)) {
        const bool both = std::isfinite(log_c[0]) && std::isfinite(log_c[1]);
        crit_amplitude = std::exp(both ? 0.5 * (log_c[0] + log_c[1]) : std::isfinite(log_c[0]) ? log_c[0] : log_c[1]);
      }
      const Asymptotes as = asymptotes(obs);
      std::ofstream gp(fig_dir + "/" + name + ".gp");
      gp << header(name, "gdot / |Phi|^{" + num(a / b) + "}", obs_name + " / |Phi|^{" + num(a) + "}", true, true)
         // Two lines: one is wider than the plot beside an outside key.
         << "set title 'phi\\_J = " << num(phi_J, 6) << ", " << esc(nm.phi) << " = " << num(a) << ", " << esc(nm.gamma)
         << " = " << num(b) << "'.\"\\n\".'" << (mode == "free" ? "(free fit)" : "(mean-field exponents, phi\\_J fitted)") << "'\n"
         << "crit(x) = " << exact(crit_amplitude) << " * x**" << exact(b) << "\n"
         << "plot " << (band ? "'" + name + ".dat' index 4 using 1:2:3 with filledcurves fs transparent solid 0.2 noborder "
                                   "lc 'red' title 'master curve, 16-84 % of the bootstrap', '" + name +
                                   ".dat' index 5 using 1:2:3 with filledcurves fs transparent solid 0.2 noborder lc 'blue' "
                                   "notitle, \\\n     "
                             : std::string())
         << "'" << name << ".dat' index 0 using 1:2:3 with yerrorbars pt 7 title 'jammed (phi > phi_J)', \\\n"
         << "     '" << name << ".dat' index 1 using 1:2:3 with yerrorbars pt 6 title 'unjammed (phi < phi_J)', \\\n"
         << "     crit(x) with lines lw 2 lc 'black' title 'gdot^{" << num(b) << "} (critical)'";
      if (curve)
        gp << ", \\\n     '" << name << ".dat' index 2 using 1:2 with lines lw 2 lc 'red' title 'fitted master curve, jammed', \\\n"
           << "     '" << name << ".dat' index 3 using 1:2 with lines lw 2 lc 'blue' title 'fitted master curve, unjammed'";
      if (std::isfinite(ux))
        gp << ", \\\n     " << exact(uy) << " * (x / " << exact(ux) << ")**" << exact(as.c_unjammed)
           << " with lines dt 3 lw 2 title 'gdot^{" << num(as.c_unjammed) << "} (unjammed)'";
      if (as.c_jammed > 0 && std::isfinite(jx))
        gp << ", \\\n     " << exact(jy) << " * (x / " << exact(jx) << ")**" << exact(as.c_jammed)
           << " with lines dt 2 lw 2 title 'gdot (jammed)'";
      gp << "\n";
      gp.close();
      if (gnuplot(fig_dir, name))
        figures.push_back({name, (mode == "free" ? std::string("collapse of ") : "collapse with the mean-field exponents (chi2/dof " + num(fit.value("chi2_per_dof", NAN), 3) + ") of ") + obs_name + ", Eq. (" + obs_name + ":scale) in the paper's two-branch form, "
                                 "with guide lines proportional to gdot^" + nm.gamma + " and the unjammed and jammed limits" +
                                 (band ? "; the fitted master curves with their 16-84 % band over the bootstrap replicas" : "") +
                                 (corrected ? "; the data divided by the fitted correction to scaling 1 + c (r gdot)^w (c = " +
                                                  num(corr_c, 3) + ", w = " + num(corr_w, 3) + ")"
                                            : "")});
    }
    // 3. Residuals of the free fit.
    if (oa.contains("residuals")) {
      const std::string name = "residuals_" + obs_name;
      std::ofstream dat(fig_dir + "/" + name + ".dat");
      dat << "# gdot phi residual (ln X - ln model) / sigma_rel\n";
      for (const auto& row : oa["residuals"]) dat << exact(row[1]) << " " << exact(row[0]) << " " << exact(row[2]) << "\n";
      dat.close();
      std::ofstream gp(fig_dir + "/" + name + ".gp");
      gp << header(name, "shear rate gdot", "normalised residual", true, false)
         << "plot '" << name << ".dat' using 1:3:2 with points pt 7 palette title 'colour: phi', 0 with lines lc 'black' notitle, "
         << "1 with lines dt 2 lc 'gray' notitle, -1 with lines dt 2 lc 'gray' notitle\n";
      gp.close();
      if (gnuplot(fig_dir, name)) figures.push_back({name, "normalised residuals of the free fit of " + obs_name});
    }
    // 4. Window scan.
    if (oa.contains("scan") && !oa["scan"].empty()) {
      const std::string name = "scan_" + obs_name;
      std::ofstream dat(fig_dir + "/" + name + ".dat");
      dat << "# gdot_max " << nm.gamma << " err " << nm.phi << " err\n";
      for (const auto& w : oa["scan"]) {
        if (!w[nm.gamma]["value"].is_number() || !w[nm.phi]["value"].is_number()) continue;
        dat << exact(w["gdot_max"]) << " " << exact(w[nm.gamma]["value"]) << " " << exact(w[nm.gamma]["err"]) << " "
            << exact(w[nm.phi]["value"]) << " " << exact(w[nm.phi]["err"]) << "\n";
      }
      dat.close();
      std::ofstream gp(fig_dir + "/" + name + ".gp");
      gp << header(name, "upper limit of gdot", "fitted exponent", true, false) << "plot '" << name
         << ".dat' using 1:2:3 with yerrorlines pt 7 title '" << esc(nm.gamma) << "', '" << name
         << ".dat' using 1:4:5 with yerrorlines pt 5 title '" << esc(nm.phi) << "', " << mf.b << " with lines dt 2 title '"
         << esc(nm.gamma) << " mean-field', " << mf.a << " with lines dt 2 title '" << esc(nm.phi) << " mean-field'";
      if (ht)
        gp << ", " << ht->b << " with lines dt 3 title '" << esc(nm.gamma) << " Hatano', " << ht->a << " with lines dt 3 title '"
           << esc(nm.phi) << " Hatano'";
      gp << "\n";
      gp.close();
      if (gnuplot(fig_dir, name))
        figures.push_back({name, "free exponents of " + obs_name + " against the upper gdot limit of the fit (Sec. V (i))"});
    }
    // 5. Local exponents, Eqs. (eq20)-(eq21).
    if (oa.contains("local") && oa["local"].contains("values") && !oa["local"]["values"].empty()) {
      const std::string name = "local_" + obs_name;
      std::ofstream dat(fig_dir + "/" + name + ".dat");
      dat << "# sqrt(gdot1 gdot2) local_exponent its_standard_error\n";
      const auto& L = oa["local"];
      const bool with_errors = L.contains("errors") && L["errors"].size() == L["values"].size();
      for (std::size_t k = 0; k < L["values"].size(); ++k)
        dat << exact(std::sqrt(L["pairs"][k][0].get<double>() * L["pairs"][k][1].get<double>())) << " "
            << exact(L["values"][k]) << " " << (with_errors ? exact(L["errors"][k]) : "0") << "\n";
      dat.close();
      std::ofstream gp(fig_dir + "/" + name + ".gp");
      gp << header(name, "sqrt(gdot_1 gdot_2)", "local " + std::string(nm.gamma), true, false)
         << "set title 'phi = " << num(L["phi"].get<double>()) << ": mean " << num(L["mean"].get<double>()) << " +- "
         << num(L["two_sd"].get<double>(), 2)
         << (L.value("two_sd_propagated", false) ? " (2 standard errors of the one pair)'\n" : " (2 sd)'\n")
         << "plot '" << name << ".dat' using 1:2:3 with yerrorbars pt 7 ps 1.5 title 'two-point " << esc(nm.gamma)
         << " (one standard error)', "
         << mf.b << " with lines dt 2 title 'mean-field'";
      if (ht) gp << ", " << ht->b << " with lines dt 3 title 'Hatano'";
      gp << "\n";
      gp.close();
      if (gnuplot(fig_dir, name))
        figures.push_back({name, "two-point local exponent " + std::string(nm.gamma) +
                                     " against gdot at the phi nearest phi_J, Eqs. (eq20)-(eq21): where the exponent changes"});
    }
  }

  // --- the parameter table and the text --------------------------------------
  std::ostringstream md, rows;
  md << "# jamscale report: " << an.value("scene", std::string("scan")) << "\n\n";
  rows << "<table><tr><th>observable</th><th>mode</th><th>parameter</th><th>value</th><th>error</th><th>mean-field</th>"
          "<th>Hatano</th><th>z (mean-field)</th><th>z (Hatano)</th><th>chi2/dof</th></tr>\n";
  md << "| observable | mode | parameter | value | error | mean-field | Hatano | z (MF) | z (Hatano) | chi2/dof |\n"
     << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  auto add_rows = [&](const std::string& obs_name, const std::string& mode, const nlohmann::json& fit) {
    if (fit.contains("error")) {
      md << "| " << obs_name << " | " << mode << " | (fit failed: " << fit["error"].get<std::string>() << ") | | | | | | | |\n";
      return;
    }
    std::vector<std::string> names{"phi_J"};
    if (obs_name != "joint") {
      const ExponentNames nm = exponent_names(*parse_observable(obs_name));
      names.insert(names.end(), {nm.phi, nm.gamma, "A", "rate_scale"});
    } else {
      for (const auto& [k, v] : fit.items())
        if (v.is_object() && v.contains("value") && k != "phi_J") names.push_back(k);
    }
    for (const auto& p : names) {
      if (!fit.contains(p)) continue;
      const auto& v = fit[p];
      const auto& pred = fit["predictions"].contains(p) ? fit["predictions"][p] : nlohmann::json::object();
      const std::string key = obs_name + "." + mode + "." + p;
      const bool id = v["value"].is_number();
      const std::string value = id ? num(v["value"].get<double>(), 6) : "not identifiable";
      const std::string err = id ? (v.contains("fixed") ? "fixed" : num(v["err"].get<double>(), 2)) : "";
      auto cell = [&](const char* k) { return pred.contains(k) ? num(pred[k].get<double>(), 3) : std::string(); };
      md << "| " << obs_name << " | " << mode << " | " << p << " | " << value << " | " << err << " | " << cell("mean_field")
         << " | " << cell("hatano") << " | " << cell("z_mean_field") << " | " << cell("z_hatano") << " | "
         << num(fit["chi2_per_dof"].get<double>(), 3) << " |\n";
      rows << "<tr><td>" << obs_name << "</td><td>" << mode << "</td><td>" << p << "</td><td class='num' data-key='" << key
           << ".value' data-value='" << (id ? exact(v["value"].get<double>()) : "null") << "'>" << value
           << "</td><td class='num' data-key='" << key << ".err' data-value='"
           << (id && !v.contains("fixed") ? exact(v["err"].get<double>()) : "null") << "'>" << err << "</td><td>"
           << cell("mean_field") << "</td><td>" << cell("hatano") << "</td><td>" << cell("z_mean_field") << "</td><td>"
           << cell("z_hatano") << "</td><td>" << num(fit["chi2_per_dof"].get<double>(), 3) << "</td></tr>\n";
    }
  };
  for (const auto& [obs_name, oa] : an.at("observables").items())
    for (const char* mode : {"free", "mean-field", "hatano"})
      if (oa.contains(mode)) add_rows(obs_name, mode, oa[mode]);
  if (an.contains("joint")) add_rows("joint", "free", an["joint"]);
  rows << "</table>\n";
  const Answer answer = the_answer(an);

  {  // the answer first: the parameter table goes after it
    std::string table_md = md.str();
    const std::string title = "# jamscale report: " + an.value("scene", std::string("scan")) + "\n\n";
    md.str("");
    md << title << answer.md << "## Full parameter table\n\n" << table_md.substr(title.size());
  }
  md << "\n## Figures\n\n";
  for (const auto& f : figures) md << "![" << f.caption << "](report/" << f.name << ".png)\n\n*" << f.caption << "*\n\n";
  AnalysesSection extra;
  if (an.contains("analyses")) extra = render_analyses(an["analyses"], fig_dir);
  md << extra.md;
  embed_figures(extra, fig_dir);
  const auto& prov = an["provenance"];
  std::ostringstream provenance_md;
  provenance_md << "- scene: " << an.value("scene", std::string("?")) << " (hash " << an.value("scene_hash", std::string("?"))
                << ")\n- table: " << table_path << " (" << table.rows() << " points)\n- simulation cost: "
                << num(an.value("simulation_cpu_seconds", 0.0), 3) << " CPU seconds\n- jamscale " << prov.value("version", "")
                << ", commit " << prov.value("git_commit", "") << ", host " << prov.value("host", "") << ", " << prov.value("date", "")
                << "\n- command: `" << prov.value("command_line", "") << "`\n";
  md << "## Provenance\n\n" << provenance_md.str()
     << "\nEach figure's gnuplot script (`.gp`) and data (`.dat`) are beside its images (`.png`, `.svg`) in report/.\n";
  write_file_atomically(dir + "/report.md", md.str());

  std::ostringstream html;
  const std::string scene_name = html_escape(an.value("scene", std::string("scan")));
  html << "<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>jamscale report: " << scene_name
       << "</title>\n<style>body{font-family:sans-serif;max-width:1100px;margin:auto}table{border-collapse:collapse}"
          "td,th{border:1px solid #ccc;padding:3px 6px}td.num{text-align:right;font-family:monospace}img{max-width:100%}"
          "</style></head><body>\n<h1>jamscale report: " << scene_name << "</h1>\n"
       << "<p id='figure-check'>figures not checked (JavaScript off)</p>\n" << answer.html
       << "<h2>Figures</h2>\n";
  for (const auto& f : figures)
    html << figure_html(fig_dir, f) << "\n";
  html << extra.html;
  html << "<details id='parameters'><summary><b>Full parameter table</b> (every fit, every parameter)</summary>\n" << rows.str()
       << "</details>\n";
  const std::string prov_html = html_escape(provenance_md.str());
  html << "<h2>Provenance</h2><pre>" << prov_html << "</pre>\n"
       << "<script>window.addEventListener('load',function(){var im=document.images,ok=0;for(var i=0;i<im.length;i++)"
          "if(im[i].complete&&im[i].naturalWidth>0)ok++;document.getElementById('figure-check').textContent="
          "'figures loaded: '+ok+' of '+im.length;});</script>\n</body></html>\n";
  write_file_atomically(dir + "/report.html", html.str());
  return dir + "/report.html";
}

}  // namespace jamscale::cli
