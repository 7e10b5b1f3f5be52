#include "figure.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "report_tools.h"

namespace jamscale::cli {

namespace {

std::string using_and_with(Layer::Kind k) {
  switch (k) {
    case Layer::Kind::error_bars: return "using 1:2:3 with yerrorbars";
    case Layer::Kind::error_lines: return "using 1:2:3 with yerrorlines";
    case Layer::Kind::line: return "using 1:2 with lines";
    case Layer::Kind::band: return "using 1:2:3 with filledcurves fs transparent solid 0.2 noborder";
    case Layer::Kind::coloured_points: return "using 1:2:3 with points palette";
    case Layer::Kind::function: return "with lines";
  }
  return "";
}

}  // namespace

Layer data_layer(Layer::Kind kind, std::string title, const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<double>& z, std::string style) {
  Layer l;
  l.kind = kind;
  l.title = std::move(title);
  l.style = std::move(style);
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) l.rows.push_back({x[i], y[i], i < z.size() ? z[i] : 0.0});
  return l;
}

Layer function_layer(std::string function, std::string title, std::string style) {
  Layer l;
  l.kind = Layer::Kind::function;
  l.function = std::move(function);
  l.title = std::move(title);
  l.style = std::move(style);
  return l;
}

bool render(const Plot& p, const std::string& dir) {
  std::ofstream dat(dir + "/" + p.name + ".dat");
  dat << "# " << p.name << (p.data_comment.empty() ? ": one block per data layer" : ": " + p.data_comment) << "\n";
  std::ostringstream plot;
  int block = 0;
  double lo = INFINITY, hi = -INFINITY;
  bool first = true;
  for (const Layer& l : p.layers) {
    plot << (first ? "plot " : ", \\\n     ");
    first = false;
    if (l.kind == Layer::Kind::function) {
      plot << l.function;
    } else {
      dat << "# " << (l.comment.empty() ? l.title : l.comment) << "\n";
      // Every row as it is: gnuplot leaves out a point with a NaN (and breaks
      // a joined line there).
      for (const auto& r : l.rows) {
        dat << exact(r[0]) << " " << exact(r[1]) << " " << exact(r[2]) << "\n";
        if ((l.kind == Layer::Kind::error_bars || l.kind == Layer::Kind::error_lines) && std::isfinite(r[0]))
          lo = std::min(lo, r[0]), hi = std::max(hi, r[0]);
      }
      // An empty block would merge with the next one (gnuplot skips comment
      // lines and extra blank lines), shifting every later index.
      if (l.rows.empty()) dat << "nan nan nan\n";
      dat << "\n\n";
      plot << "'" << p.name << ".dat' index " << block++;
    }
    plot << " " << using_and_with(l.kind) << (l.style.empty() ? "" : " " + l.style)
         << (l.title.empty() ? std::string(" notitle") : " title '" + esc(l.title) + "'");
  }
  dat.close();
  if (block == 0) return false;
  std::ofstream gp(dir + "/" + p.name + ".gp");
  gp << header(p.name, p.xlabel, p.ylabel, p.logx, p.logy);
  if (!p.title.empty()) gp << "set title " << p.title << "\n";
  if (p.xrange_from_data && std::isfinite(lo) && hi > lo) {
    if (p.logx) gp << "set xrange [" << exact(lo / 1.3) << ":" << exact(hi * 1.3) << "]\n";
    else gp << "set xrange [" << exact(lo - 0.05 * (hi - lo)) << ":" << exact(hi + 0.05 * (hi - lo)) << "]\n";
  }
  for (const auto& d : p.definitions) gp << d << "\n";
  gp << "set samples 400\n" << plot.str() << "\n";
  gp.close();
  return gnuplot(dir, p.name);
}

}  // namespace jamscale::cli
