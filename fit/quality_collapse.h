// Baseline collapse method: the Houdayer-Hartmann quality function
// (Phys. Rev. B 70, 014418 (2004)) minimised by Nelder-Mead, as pyfssa and
// autoScale do; the benchmark suite sets it beside our spline collapse
// (collapse.h). No master curve is fitted: each scaled point is compared with
// a local straight line through the neighbouring points of the other curves.
//
// Scaling form as in collapse.h, X = A gdot^b H((phi - phi_J) / gdot^(b/a)):
// the curves are the table's gdot values, the scaled variables
//   x = (phi - phi_J) gdot^(-b/a),   y = ln X - b ln gdot,   dy = err / X.
#pragma once

#include <cstddef>

#include "collapse.h"

namespace jamscale {

// S = (1/N') sum over points (y - Y)^2 / (dy^2 + dY^2), Y and dY from the
// weighted straight line through the points of every other curve that
// bracket x; N' counts the points that have such neighbours (*used). S ~ 1
// for a collapse within errors; +inf when fewer than 3 points overlap.
double quality_function(const CollapseData& d, double phi_J, double a, double b, std::size_t* used = nullptr);

struct QualitySpec {
  double phi_J0 = 0.84, a0 = 1.0, b0 = 0.4;  // start of the simplex
  double step_phi_J = 0.005, step_a = 0.1, step_b = 0.05;
  int max_iterations = 2000;
  double size_tolerance = 1e-6;  // simplex size at convergence
};

struct QualityFit {
  double phi_J = 0, a = 0, b = 0;
  // The conventional error bars of this method (autoScale, pyfssa): the
  // half-width of the interval over which S stays below S_min + 1, each
  // parameter varied alone.
  double err_phi_J = 0, err_a = 0, err_b = 0;
  double S_min = 0;
  std::size_t used = 0;
  int iterations = 0;
  bool converged = false;
};

QualityFit fit_quality(const CollapseData& d, const QualitySpec& spec);

}  // namespace jamscale
