// Weighted straight-line fits, the workhorse of the paper's Sec. IV C-E
// analyses: a power law y = A x^e fitted as ln y = ln A + e ln x (GSL's
// gsl_fit_wlinear), and a plain line y = c0 + c1 x.
#pragma once

#include <cstddef>
#include <vector>

namespace jamscale {

struct LineFit {
  double c0 = 0, c1 = 0;                   // y = c0 + c1 x
  double cov00 = 0, cov01 = 0, cov11 = 0;  // from the error bars alone
  double chi2 = 0;
  std::size_t n = 0;
  double chi2_per_dof() const { return n > 2 ? chi2 / static_cast<double>(n - 2) : 0.0; }
  // Error bars scaled by sqrt(chi2/dof) when that exceeds 1 (the scatter is
  // larger than the error bars say), otherwise as the error bars give them.
  double inflation() const;
  double err_c0() const;
  double err_c1() const;
};

// Weighted least squares with one standard error err[i] per point (all > 0).
// Throws std::invalid_argument for fewer than 2 points or bad errors.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& err);

struct PowerLawFit {
  double exponent = 0, exponent_err = 0;
  double amplitude = 0;  // A
  double chi2_per_dof = 0;
  std::size_t n = 0;
};

// y = A x^e through points with y > 0 and one standard error y_err; the
// error of ln y is y_err / y. With two points the exponent's error comes
// from the error bars alone.
PowerLawFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& y_err);

// The amplitude alone, the exponent fixed: chi2/dof of y = A x^e (dof = n - 1)
// and A, for comparing a prediction with the data.
struct FixedPowerLaw {
  double amplitude = 0, chi2_per_dof = 0;
  std::size_t n = 0;
};
FixedPowerLaw fit_fixed_power_law(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& y_err,
                                  double exponent);

}  // namespace jamscale
