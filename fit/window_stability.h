// The window test: do phi_J and the exponents stay put when the window of
// shear rates shrinks? A collapse that holds (or whose correction to scaling
// is fitted) gives the same parameters, within their errors, in every window;
// one that does not drifts as the window moves (Vagberg, Olsson and Teitel,
// PRE 93, 052902 (2016)). The upper gdot limit is lowered, and the lower one
// raised, one rate at a time while at least four rates remain.
#pragma once

#include <string>
#include <vector>

#include "collapse.h"

namespace jamscale {

struct WindowFit {
  double gdot_min = 0, gdot_max = 0;
  bool upper = true;  // the upper limit lowered (else the lower raised)
  FitResult fit;
};

struct WindowShift {
  std::string name;     // phi_J or an exponent's name
  double full = 0, err = 0;  // the full fit's value and error
  double spread = 0;    // largest |p_window - p_full| over the windows
  double shift = 0;     // that spread in units of the combined error of the pair
  bool stable = true;   // every window within 3 combined standard errors (window_stability.cc)
};

struct WindowTest {
  std::vector<WindowFit> windows;
  std::vector<WindowShift> shifts;  // none where no window was fitted
  bool stable = true;               // meaningful only where tested()
  std::vector<std::string> notes;
  // False where no narrower window could be fitted (too few rates, or too
  // few points for the fit's parameters): then nothing was tested, and
  // nothing may be called stable.
  bool tested() const { return !windows.empty(); }
};

// The windows of the data's rates, each fitted with the full fit's knots and
// correction (bootstrap and nested windows off: the covariance errors).
WindowTest window_test(const std::vector<CollapseData>& data, const FitSpec& spec, const FitResult& full);

// A parameter that moves beyond its error bar across windows gets that spread
// as an error part: err_window = spread where spread > err, and err becomes
// the larger of the two (the +- then covers every window's value).
void include_window_spread(FitResult& full, const WindowTest& test);

}  // namespace jamscale
