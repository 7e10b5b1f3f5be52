// One way to draw: every report figure (the headline ones of apps/report.cc
// and the analyses' of apps/report_analyses.cc) is described as a Plot, and
// render() alone writes its data (.dat), its gnuplot script (.gp) and its
// images (.png for report.md, .svg for report.html).
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace jamscale::cli {

// One thing drawn: a data layer (one block of NAME.dat) or a function of x.
struct Layer {
  enum class Kind {
    error_bars,       // x y err, points with error bars
    error_lines,      // x y err, joined
    line,             // x y
    band,             // x lo hi, filled between (transparent)
    coloured_points,  // x y c, points coloured by c on the palette
    function,         // `function`, a gnuplot expression in x
  };
  Kind kind = Kind::error_bars;
  std::string title;                       // empty: no key entry
  std::vector<std::array<double, 3>> rows;  // data layers, written as they are (gnuplot leaves out NaN points)
  std::string function;                    // Kind::function
  std::string style;                       // more gnuplot style, e.g. "pt 6", "lc 'red'", "dt 2"
  std::string comment;                     // the block's heading in the .dat file
};

struct Plot {
  std::string name, caption;
  std::string xlabel, ylabel;  // gnuplot enhanced text, '_' escaped by render()
  bool logx = true, logy = true;
  std::string title;           // a gnuplot string expression, quoted: 'a' or 'a'."\n".'b'; empty: none
  std::string data_comment;    // first line of the .dat file
  std::vector<std::string> definitions;  // gnuplot lines before the plot, e.g. "crit(x) = 2 * x**0.4"
  std::vector<Layer> layers;   // drawn in this order, the data layers as blocks 0, 1, ... of NAME.dat
  // x range from the layers with error bars, widened a little (else gnuplot's own).
  bool xrange_from_data = false;
};

// A plot with its name, caption, axes and scales; the rest filled in after.
inline Plot make_plot(std::string name, std::string caption, std::string xlabel, std::string ylabel, bool logx,
                      bool logy) {
  Plot p;
  p.name = std::move(name);
  p.caption = std::move(caption);
  p.xlabel = std::move(xlabel);
  p.ylabel = std::move(ylabel);
  p.logx = logx;
  p.logy = logy;
  return p;
}

// Writes dir/NAME.dat, dir/NAME.gp, and runs gnuplot for dir/NAME.png and
// dir/NAME.svg; true when both images are written (false also for a plot
// with no data layer).
bool render(const Plot& p, const std::string& dir);

// Layer helpers.
Layer data_layer(Layer::Kind kind, std::string title, const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<double>& z = {}, std::string style = {});
Layer function_layer(std::string function, std::string title, std::string style = {});

}  // namespace jamscale::cli
