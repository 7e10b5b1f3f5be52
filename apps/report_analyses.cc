#include "report_analyses.h"
#include "figure.h"
#include "report_tools.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace jamscale::cli {

namespace {

nlohmann::json finite(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
double number(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : NAN; }
// JSON has no NaN (nlohmann writes null): read it back as NaN.
std::vector<double> numbers(const nlohmann::json& j) {
  std::vector<double> v;
  for (const auto& x : j) v.push_back(number(x));
  return v;
}
nlohmann::json finite_array(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr));
  return a;
}

// A markdown table cell: '|' would end it.
std::string md_cell(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '|' ? std::string("\\|") : std::string(1, c);
  return o;
}

// An analysis' figure as a Plot (figure.h): each curve with error bars as
// points (joined unless the figure says not), each curve without as a line,
// each guide A |x - x0|^e as a function.
bool draw(const AnalysisFigure& f, const std::string& dir) {
  Plot p = make_plot(f.name, f.caption, f.xlabel, f.ylabel, f.logx, f.logy);
  p.data_comment = "x y err, one block per curve";
  p.xrange_from_data = true;
  for (const auto& c : f.curves) {
    const Layer::Kind kind = c.err.empty() ? Layer::Kind::line : f.join ? Layer::Kind::error_lines : Layer::Kind::error_bars;
    Layer l;
    l.kind = kind;
    l.title = c.label;
    l.style = c.err.empty() ? "lw 2 lc 'black'" : "pt 7";
    for (std::size_t i = 0; i < c.x.size() && i < c.y.size(); ++i) {
      if (!std::isfinite(c.x[i]) || !std::isfinite(c.y[i])) continue;  // nothing to draw
      // A point without an error bar is drawn with none (gnuplot would drop a NaN).
      l.rows.push_back({c.x[i], c.y[i], i < c.err.size() && std::isfinite(c.err[i]) ? c.err[i] : 0.0});
    }
    p.layers.push_back(std::move(l));
  }
  if (p.layers.empty()) return false;
  int k = 0;
  for (const auto& g : f.guides) {
    // A |x - x0|^e; with x0 != 0 only on the side x < x0 (a divergence at x0).
    const std::string fn = "g" + std::to_string(k++);
    if (g.x0 == 0)
      p.definitions.push_back(fn + "(x) = " + exact(g.amplitude) + " * x**" + exact(g.exponent));
    else
      p.definitions.push_back(fn + "(x) = (x < " + exact(g.x0) + " ? " + exact(g.amplitude) + " * (" + exact(g.x0) +
                              " - x)**" + exact(g.exponent) + " : 1/0)");
    p.layers.push_back(function_layer(fn + "(x)", g.label, g.dashed ? "lw 2 dt 2" : "lw 2"));
  }
  return render(p, dir);
}

}  // namespace

nlohmann::json analysis_json(const Analysis& a) {
  nlohmann::json j{{"kind", a.kind}, {"title", a.title}, {"findings", a.findings}, {"skipped", a.skipped}};
  j["figures"] = nlohmann::json::array();
  for (const auto& f : a.figures) {
    nlohmann::json fj{{"name", f.name}, {"caption", f.caption}, {"xlabel", f.xlabel}, {"ylabel", f.ylabel},
                      {"logx", f.logx}, {"logy", f.logy}, {"join", f.join}};
    fj["curves"] = nlohmann::json::array();
    fj["guides"] = nlohmann::json::array();
    for (const auto& c : f.curves)
      fj["curves"].push_back({{"label", c.label}, {"x", finite_array(c.x)}, {"y", finite_array(c.y)}, {"err", finite_array(c.err)}});
    for (const auto& g : f.guides)
      fj["guides"].push_back({{"label", g.label}, {"amplitude", finite(g.amplitude)}, {"exponent", g.exponent}, {"x0", g.x0},
                              {"dashed", g.dashed}});
    j["figures"].push_back(fj);
  }
  j["checks"] = nlohmann::json::array();
  for (const auto& c : a.checks)
    j["checks"].push_back({{"what", c.what}, {"exponent", finite(c.fit.exponent)}, {"err", finite(c.fit.exponent_err)},
                           {"chi2_per_dof", finite(c.fit.chi2_per_dof)}, {"n", c.fit.n}, {"predicted", finite(c.predicted)},
                           {"equation", c.equation}, {"z", finite(c.z())}});
  j["values"] = nlohmann::json::object();
  for (const auto& [k, v] : a.values) j["values"][k] = finite(v);
  return j;
}

Analysis analysis_from_json(const nlohmann::json& j) {
  Analysis a;
  a.kind = j.value("kind", "");
  a.title = j.value("title", "");
  for (const auto& s : j.value("findings", nlohmann::json::array())) a.findings.push_back(s.get<std::string>());
  for (const auto& s : j.value("skipped", nlohmann::json::array())) a.skipped.push_back(s.get<std::string>());
  for (const auto& fj : j.value("figures", nlohmann::json::array())) {
    AnalysisFigure f(fj["name"], fj["caption"], fj["xlabel"], fj["ylabel"], fj["logx"], fj["logy"]);
    f.join = fj.value("join", true);
    for (const auto& c : fj["curves"])
      f.curves.emplace_back(c["label"].get<std::string>(), numbers(c["x"]), numbers(c["y"]), numbers(c["err"]));
    for (const auto& g : fj["guides"])
      if (g["amplitude"].is_number())
        f.guides.emplace_back(g["label"].get<std::string>(), g["amplitude"].get<double>(), g["exponent"].get<double>(),
                              g["x0"].get<double>(), g["dashed"].get<bool>());
    a.figures.push_back(f);
  }
  for (const auto& cj : j.value("checks", nlohmann::json::array())) {
    ExponentCheck c;
    c.what = cj["what"];
    c.fit.exponent = number(cj["exponent"]);
    c.fit.exponent_err = number(cj["err"]);
    c.fit.chi2_per_dof = number(cj["chi2_per_dof"]);
    c.fit.n = cj["n"].get<std::size_t>();
    c.predicted = number(cj["predicted"]);
    c.equation = cj["equation"];
    a.checks.push_back(c);
  }
  const nlohmann::json values = j.value("values", nlohmann::json::object());
  for (const auto& [k, v] : values.items()) a.values[k] = number(v);
  return a;
}

AnalysesSection render_analyses(const nlohmann::json& analyses, const std::string& fig_dir) {
  AnalysesSection out;
  std::ostringstream md, html;
  for (const auto& [kind, j] : analyses.items()) {
    const Analysis a = analysis_from_json(j);
    md << "\n## " << a.title << "\n\n";
    html << "<h2>" << html_escape(a.title) << "</h2>\n";
    if (!a.checks.empty()) {
      md << "| fitted | exponent | error | points | chi2/dof | predicted | equation | z |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n";
      html << "<table><tr><th>fitted</th><th>exponent</th><th>error</th><th>points</th><th>chi2/dof</th><th>predicted</th>"
              "<th>equation</th><th>z</th></tr>\n";
      for (const auto& c : a.checks) {
        const std::string cells[] = {c.what, num(c.fit.exponent), num(c.fit.exponent_err, 2), std::to_string(c.fit.n),
                                     num(c.fit.chi2_per_dof, 3), num(c.predicted), "(" + c.equation + ")", num(c.z(), 2)};
        md << "|";
        html << "<tr>";
        for (const auto& cell : cells) md << " " << md_cell(cell) << " |", html << "<td>" << html_escape(cell) << "</td>";
        md << "\n";
        html << "</tr>\n";
      }
      html << "</table>\n";
      md << "\n";
    }
    html << "<ul>";
    for (const auto& f : a.findings) md << "- " << f << "\n", html << "<li>" << html_escape(f) << "</li>";
    for (const auto& s : a.skipped) md << "- not done: " << s << "\n", html << "<li>not done: " << html_escape(s) << "</li>";
    html << "</ul>\n";
    md << "\n";
    for (const auto& f : a.figures)
      if (draw(f, fig_dir)) {
        out.figures.push_back({f.name, f.caption});
        md << "![" << f.caption << "](report/" << f.name << ".png)\n\n*" << f.caption << "*\n\n";
        html << "<figure data-figure='" << f.name << "'></figure>\n";
      }
  }
  out.md = md.str();
  out.html = html.str();
  return out;
}

}  // namespace jamscale::cli
