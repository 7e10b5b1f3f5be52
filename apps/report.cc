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
#include "figure.h"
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

// The one page both reports use (a scan's and a collection's): its title,
// the style, a line that says how many figures the browser loaded, the body.
std::string page_html(const std::string& title, const std::string& body) {
  const std::string t = html_escape(title);
  return "<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>jamscale report: " + t +
         "</title>\n<style>body{font-family:sans-serif;max-width:1100px;margin:auto}table{border-collapse:collapse}"
         "td,th{border:1px solid #ccc;padding:3px 6px}td.num{text-align:right;font-family:monospace}img{max-width:100%}"
         "</style></head><body>\n<h1>jamscale report: " + t + "</h1>\n"
         "<p id='figure-check'>figures not checked (JavaScript off)</p>\n" + body +
         "<script>window.addEventListener('load',function(){var im=document.images,ok=0;for(var i=0;i<im.length;i++)"
         "if(im[i].complete&&im[i].naturalWidth>0)ok++;document.getElementById('figure-check').textContent="
         "'figures loaded: '+ok+' of '+im.length;});</script>\n</body></html>\n";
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
  html << "<h2>Parts</h2><pre>" << html_escape(parts.str()) << "</pre>\n" << sec.html << "<h2>Provenance</h2><pre>"
       << html_escape(provenance.str()) << "</pre>\n";
  write_file_atomically(dir + "/report.html", page_html(name, html.str()));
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
      const double before = c.contains("joint_err_before") && c["joint_err_before"].is_number()
                                ? c["joint_err_before"].get<double>()
                                : NAN;
      const std::string widened = !tension                    ? std::string()
                                  : c.value("widened", true) ? "; the joint error bar includes the tension (it was +- " +
                                                                   num(before, 2) + ")"
                                                             : "; the joint phi_J is not identifiable";
      h << "<p id='consistency'>" << (tension ? "<b>The observables disagree on phi_J</b>" : "The observables agree on phi_J")
        << ": chi2 = " << num(c.value("chi2", NAN), 3) << " for " << c.value("dof", 0) << " dof (p = "
        << num(c.value("p_value", NAN), 2) << ", Birge ratio " << num(c.value("birge_ratio", NAN), 3) << ")" << widened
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
    if (!wt.value("tested", true)) {
      const std::string why = wt["notes"].empty() ? "no window" : wt["notes"].back().get<std::string>();
      h << "<li>" << html_escape(name + ": untested: " + why) << "</li>\n";
      m << "- " << name << ": untested: " << why << "\n";
      continue;
    }
    line << name << " (" << wt["windows"].size() << " windows, the upper limit lowered and the lower raised): ";
    bool first = true;
    const nlohmann::json params = wt.value("parameters", nlohmann::json::object());  // none where nothing was identifiable
    for (const auto& [p, v] : params.items()) {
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

std::string write_report(const std::string& dir, const nlohmann::json& analysis) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
    throw InvalidValue("report: gnuplot not found (Debian: apt-get install gnuplot-nox)");
  // The analysis as analysis.json holds it (JSON has no NaN: null), whether
  // it comes from the pipeline's memory or from the file, so that both draw
  // the same report.
  const nlohmann::json an = nlohmann::json::parse(analysis.dump());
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
      Plot p = make_plot("raw_" + obs_name, obs_name + " against gdot for each phi (raw data, one standard error)",
             "shear rate gdot", obs_name, true, true);
      p.data_comment = "gdot " + obs_name + " " + obs_name + "_err, one block per phi";
      std::map<double, std::vector<std::size_t>> by_phi;
      for (std::size_t i = 0; i < d.size(); ++i) by_phi[d.phi[i]].push_back(i);
      for (const auto& [phi, idx] : by_phi) {
        std::vector<double> x, y, e;
        for (std::size_t i : idx) x.push_back(d.gdot[i]), y.push_back(d.value[i]), e.push_back(d.err[i]);
        Layer l = data_layer(Layer::Kind::error_lines, "phi = " + num(phi), x, y, e);
        l.comment = "phi = " + exact(phi);
        p.layers.push_back(std::move(l));
      }
      if (render(p, fig_dir)) figures.push_back({p.name, p.caption});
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
      // With a fitted correction to scaling, X = (scaling form) (1 + c (r gdot)^w): the data are divided by
      // that factor, so that they lie on the master curves, which are drawn without it.
      const double corr_c = value("correction", 0.0), corr_w = value("correction_exponent", NAN);
      const double corr_r = value("rate_scale", NAN);
      const bool corrected = corr_c != 0.0 && std::isfinite(corr_w) && std::isfinite(corr_r);
      auto correction = [&](double gdot) { return corrected ? 1.0 + corr_c * std::pow(corr_r * gdot, corr_w) : 1.0; };
      // The data of each branch: x = gdot / |Phi|^(a/b), y = X / |Phi|^a.
      std::vector<double> bx[2], by[2], be[2];  // [jammed, unjammed]
      for (std::size_t i = 0; i < d.size(); ++i) {
        const double Phi = d.phi[i] - phi_J;
        if (Phi == 0) continue;
        const int k = Phi > 0 ? 0 : 1;
        const double s = std::pow(std::abs(Phi), a) * correction(d.gdot[i]);
        bx[k].push_back(d.gdot[i] / std::pow(std::abs(Phi), a / b));
        by[k].push_back(d.value[i] / s);
        be[k].push_back(d.err[i] / s);
      }
      // The fitted master curve of each branch: with u = Phi / (r gdot)^(b/a),
      // x = gdot / |Phi|^(a/b) = |u|^(-a/b) / r and X / |Phi|^a = A |u|^(-a) H(u)
      // (the correction to scaling, which depends on gdot apart, left out),
      // over the data's range of |u|.
      const double A = value("A", NAN), r = value("rate_scale", NAN);
      const bool curve = fit.contains("master_curve") && fit["master_curve"].contains(obs_name) && std::isfinite(A) &&
                         std::isfinite(r);
      std::vector<double> cx[2], cy[2];
      if (curve) {
        const auto& mc = fit["master_curve"][obs_name];
        const ClampedSpline spline(mc["knots_zeta"].get<std::vector<double>>());
        const std::vector<double> y = mc["spline"].get<std::vector<double>>();
        const Asymptotes as = asymptotes(obs);
        const double jp = a * (1 - as.c_jammed / b), jm = a * (1 - as.c_unjammed / b);
        for (int k : {0, 1}) {
          const int branch = k == 0 ? 1 : -1;
          double lo = INFINITY, hi = 0;
          for (std::size_t i = 0; i < d.size(); ++i) {
            const double Phi = d.phi[i] - phi_J;
            if (Phi * branch <= 0) continue;
            const double u = std::abs(Phi) / std::pow(r * d.gdot[i], b / a);
            lo = std::min(lo, u), hi = std::max(hi, u);
          }
          if (hi > lo)
            for (int q = 0; q <= 200; ++q) {
              const double u = lo * std::pow(hi / lo, q / 200.0);
              cx[k].push_back(std::pow(u, -a / b) / r);
              cy[k].push_back(A * std::pow(u, -a) * std::exp(log_master_curve(branch * u, jp, jm, spline, y.data())));
            }
        }
      }
      // The curves' 16-84 % band over the bootstrap replicas.
      const bool band = curve && fit["master_curve"][obs_name].contains("band_jammed") &&
                        fit["master_curve"][obs_name].contains("band_unjammed");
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
      Plot p = make_plot((mode == "free" ? "collapse_" : "collapse_mf_") + obs_name, "",
             "gdot / |Phi|^{" + num(a / b) + "}", obs_name + " / |Phi|^{" + num(a) + "}", true, true);
      p.caption = (mode == "free" ? std::string("collapse of ")
                                  : "collapse with the mean-field exponents (chi2/dof " + num(fit.value("chi2_per_dof", NAN), 3) +
                                        ") of ") +
                  obs_name + ", Eq. (" + obs_name +
                  ":scale) in the paper's two-branch form, with guide lines proportional to gdot^" + nm.gamma +
                  " and the unjammed and jammed limits" +
                  (band ? "; the fitted master curves with their 16-84 % band over the bootstrap replicas" : "") +
                  (corrected ? "; the data divided by the fitted correction to scaling 1 + c (r gdot)^w (c = " +
                                   num(corr_c, 3) + ", w = " + num(corr_w, 3) + ")"
                             : "");
      p.data_comment = std::string("x = gdot/|Phi|^(a/b), y = X/|Phi|^a") +
                       (corrected ? " (X divided by 1 + c (r gdot)^w)" : "") +
                       ": the bands (x lo hi), the jammed and unjammed data (x y err), the master curves (x y)";
      // Two lines: one is wider than the plot beside an outside key.
      p.title = "'phi\\_J = " + num(phi_J, 6) + ", " + esc(nm.phi) + " = " + num(a) + ", " + esc(nm.gamma) + " = " +
                num(b) + "'.\"\\n\".'" + (mode == "free" ? "(free fit)" : "(mean-field exponents, phi\\_J fitted)") + "'";
      p.definitions.push_back("crit(x) = " + exact(crit_amplitude) + " * x**" + exact(b));
      if (band) {
        const char* keys[2] = {"band_jammed", "band_unjammed"};
        const char* colours[2] = {"lc 'red'", "lc 'blue'"};
        for (int k : {0, 1}) {
          Layer l;
          l.kind = Layer::Kind::band;
          l.title = k == 0 ? "master curve, 16-84 % of the bootstrap" : "";
          l.comment = keys[k];
          l.style = colours[k];
          for (const auto& q : fit["master_curve"][obs_name][keys[k]])
            l.rows.push_back({q[0].get<double>(), q[1].get<double>(), q[2].get<double>()});
          p.layers.push_back(std::move(l));
        }
      }
      p.layers.push_back(data_layer(Layer::Kind::error_bars, "jammed (phi > phi_J)", bx[0], by[0], be[0], "pt 7"));
      p.layers.push_back(data_layer(Layer::Kind::error_bars, "unjammed (phi < phi_J)", bx[1], by[1], be[1], "pt 6"));
      p.layers.push_back(function_layer("crit(x)", "gdot^{" + num(b) + "} (critical)", "lw 2 lc 'black'"));
      if (curve) {
        p.layers.push_back(data_layer(Layer::Kind::line, "fitted master curve, jammed", cx[0], cy[0], {}, "lw 2 lc 'red'"));
        p.layers.push_back(data_layer(Layer::Kind::line, "fitted master curve, unjammed", cx[1], cy[1], {}, "lw 2 lc 'blue'"));
      }
      if (std::isfinite(ux))
        p.layers.push_back(function_layer(exact(uy) + " * (x / " + exact(ux) + ")**" + exact(as.c_unjammed),
                                          "gdot^{" + num(as.c_unjammed) + "} (unjammed)", "dt 3 lw 2"));
      if (as.c_jammed > 0 && std::isfinite(jx))
        p.layers.push_back(function_layer(exact(jy) + " * (x / " + exact(jx) + ")**" + exact(as.c_jammed), "gdot (jammed)",
                                          "dt 2 lw 2"));
      if (render(p, fig_dir)) figures.push_back({p.name, p.caption});
    }
    // 3. Residuals of the free fit, coloured by phi.
    if (oa.contains("residuals")) {
      Plot p = make_plot("residuals_" + obs_name, "normalised residuals of the free fit of " + obs_name, "shear rate gdot",
             "normalised residual", true, false);
      p.data_comment = "gdot residual phi; residual = (ln X - ln model) / sigma_rel";
      Layer l;
      l.kind = Layer::Kind::coloured_points;
      l.title = "colour: phi";
      l.style = "pt 7";
      for (const auto& row : oa["residuals"]) l.rows.push_back({row[1].get<double>(), row[2].get<double>(), row[0].get<double>()});
      p.layers.push_back(std::move(l));
      p.layers.push_back(function_layer("0", "", "lc 'black'"));
      p.layers.push_back(function_layer("1", "", "dt 2 lc 'gray'"));
      p.layers.push_back(function_layer("-1", "", "dt 2 lc 'gray'"));
      if (render(p, fig_dir)) figures.push_back({p.name, p.caption});
    }
    // 4. Window scan.
    if (oa.contains("scan") && !oa["scan"].empty()) {
      Plot p = make_plot("scan_" + obs_name, "free exponents of " + obs_name + " against the upper gdot limit of the fit (Sec. V (i))",
             "upper limit of gdot", "fitted exponent", true, false);
      p.data_comment = "gdot_max exponent err, one block per exponent";
      std::vector<double> x, g, ge, f, fe;
      for (const auto& w : oa["scan"]) {
        if (!w[nm.gamma]["value"].is_number() || !w[nm.phi]["value"].is_number()) continue;
        x.push_back(w["gdot_max"].get<double>());
        g.push_back(w[nm.gamma]["value"].get<double>()), ge.push_back(w[nm.gamma]["err"].get<double>());
        f.push_back(w[nm.phi]["value"].get<double>()), fe.push_back(w[nm.phi]["err"].get<double>());
      }
      p.layers.push_back(data_layer(Layer::Kind::error_lines, nm.gamma, x, g, ge, "pt 7"));
      p.layers.push_back(data_layer(Layer::Kind::error_lines, nm.phi, x, f, fe, "pt 5"));
      p.layers.push_back(function_layer(exact(mf.b), std::string(nm.gamma) + " mean-field", "dt 2"));
      p.layers.push_back(function_layer(exact(mf.a), std::string(nm.phi) + " mean-field", "dt 2"));
      if (ht) {
        p.layers.push_back(function_layer(exact(ht->b), std::string(nm.gamma) + " Hatano", "dt 3"));
        p.layers.push_back(function_layer(exact(ht->a), std::string(nm.phi) + " Hatano", "dt 3"));
      }
      if (render(p, fig_dir)) figures.push_back({p.name, p.caption});
    }
    // 5. Local exponents, Eqs. (eq20)-(eq21).
    if (oa.contains("local") && oa["local"].contains("values") && !oa["local"]["values"].empty()) {
      const auto& L = oa["local"];
      Plot p = make_plot("local_" + obs_name,
             "two-point local exponent " + std::string(nm.gamma) +
                 " against gdot at the phi nearest phi_J, Eqs. (eq20)-(eq21): where the exponent changes",
             "sqrt(gdot_1 gdot_2)", "local " + std::string(nm.gamma), true, false);
      p.data_comment = "sqrt(gdot1 gdot2) local_exponent its_standard_error";
      p.title = "'phi = " + num(L["phi"].get<double>()) + ": mean " + num(L["mean"].get<double>()) + " +- " +
                num(L["two_sd"].get<double>(), 2) +
                (L.value("two_sd_propagated", false) ? " (2 standard errors of the one pair)'" : " (2 sd)'");
      const bool with_errors = L.contains("errors") && L["errors"].size() == L["values"].size();
      std::vector<double> x, y, e;
      for (std::size_t k = 0; k < L["values"].size(); ++k) {
        x.push_back(std::sqrt(L["pairs"][k][0].get<double>() * L["pairs"][k][1].get<double>()));
        y.push_back(L["values"][k].get<double>());
        e.push_back(with_errors ? L["errors"][k].get<double>() : 0.0);
      }
      p.layers.push_back(data_layer(Layer::Kind::error_bars, "two-point " + std::string(nm.gamma) + " (one standard error)",
                                    x, y, e, "pt 7 ps 1.5"));
      p.layers.push_back(function_layer(exact(mf.b), "mean-field", "dt 2"));
      if (ht) p.layers.push_back(function_layer(exact(ht->b), "Hatano", "dt 3"));
      if (render(p, fig_dir)) figures.push_back({p.name, p.caption});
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
  html << answer.html << "<h2>Figures</h2>\n";
  for (const auto& f : figures)
    html << figure_html(fig_dir, f) << "\n";
  html << extra.html;
  html << "<details id='parameters'><summary><b>Full parameter table</b> (every fit, every parameter)</summary>\n" << rows.str()
       << "</details>\n";
  const std::string prov_html = html_escape(provenance_md.str());
  html << "<h2>Provenance</h2><pre>" << prov_html << "</pre>\n";
  write_file_atomically(dir + "/report.html", page_html(an.value("scene", std::string("scan")), html.str()));
  return dir + "/report.html";
}

}  // namespace jamscale::cli
