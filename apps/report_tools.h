// Pieces the report's figures share: number formats, gnuplot's escaping, a
// figure's script header and running gnuplot on it.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

#include "cli_common.h"

namespace jamscale::cli {

// Text from input files (scene names, descriptions, command lines) in HTML:
// control bytes (terminal escapes) shown as \xNN, markup characters escaped.
inline std::string html_escape(const std::string& s) {
  std::string o;
  for (const char c : cli::printable(s, true)) o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return o;
}

inline std::string num(double x, int digits = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}
inline std::string exact(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// gnuplot's enhanced text reads '_' as a subscript: escape it in names; and
// a quote inside gnuplot's single-quoted strings is written twice (y'_gamma).
inline std::string esc(const std::string& s) {
  std::string out;
  out.reserve(s.size() + 8);
  for (char ch : s) {
    if (ch == '_') out += '\\';
    if (ch == '\'') out += '\'';
    out += ch;
  }
  return out;
}

struct Figure {
  std::string name, caption;
};

// Runs gnuplot on dir/name.gp, which writes name.png (for report.md), then
// draws the same plot again as name.svg (report.html embeds it: it scales
// without blur); true when both are written.
inline bool gnuplot(const std::string& dir, const std::string& name) {
  const std::string svg = "set terminal svg size 900,620 enhanced font 'DejaVu Sans,12' background '#ffffff'; "
                          "set output '" + name + ".svg'; replot";
  const std::string cmd =
      "cd '" + dir + "' && gnuplot -e \"load '" + name + ".gp'; " + svg + "\" > " + name + ".log 2>&1";
  const auto written = [&](const std::string& ext) {
    const std::string f = dir + "/" + name + ext;
    return std::filesystem::exists(f) && std::filesystem::file_size(f) > 0;
  };
  return std::system(cmd.c_str()) == 0 && written(".png") && written(".svg");
}

inline std::string header(const std::string& name, const std::string& xlabel, const std::string& ylabel, bool logx, bool logy) {
  std::ostringstream gp;
  gp << "# " << name << ": restyle and rerun with gnuplot " << name << ".gp (the PNG; report.html embeds " << name
     << ".svg, which jamscale report redraws)\n"
     << "set terminal pngcairo size 900,620 enhanced font 'DejaVu Sans,12'\nset output '" << name << ".png'\n"
     << "set xlabel '" << esc(xlabel) << "'\nset ylabel '" << esc(ylabel) << "'\nset key outside right\nset grid\n";
  if (logx) gp << "set logscale x\nset format x '10^{%L}'\n";
  if (logy) gp << "set logscale y\nset format y '10^{%L}'\n";
  return gp.str();
}


}  // namespace jamscale::cli
