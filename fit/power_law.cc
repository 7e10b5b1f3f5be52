#include "power_law.h"

#include <gsl/gsl_fit.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jamscale {

double LineFit::inflation() const { return std::max(1.0, std::sqrt(chi2_per_dof())); }
double LineFit::err_c0() const { return std::sqrt(cov00) * inflation(); }
double LineFit::err_c1() const { return std::sqrt(cov11) * inflation(); }

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& err) {
  if (x.size() != y.size() || x.size() != err.size()) throw std::invalid_argument("fit_line: sizes differ");
  if (x.size() < 2) throw std::invalid_argument("fit_line: fewer than 2 points");
  std::vector<double> w(err.size());
  for (std::size_t i = 0; i < err.size(); ++i) {
    if (!(err[i] > 0) || !std::isfinite(err[i]) || !std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw std::invalid_argument("fit_line: a point without a finite value and positive error bar");
    w[i] = 1.0 / (err[i] * err[i]);
  }
  LineFit f;
  f.n = x.size();
  gsl_fit_wlinear(x.data(), 1, w.data(), 1, y.data(), 1, x.size(), &f.c0, &f.c1, &f.cov00, &f.cov01, &f.cov11, &f.chi2);
  return f;
}

namespace {
void logs(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& y_err, std::vector<double>& lx,
          std::vector<double>& ly, std::vector<double>& le) {
  if (x.size() != y.size() || x.size() != y_err.size()) throw std::invalid_argument("power law: sizes differ");
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > 0) || !(y[i] > 0)) throw std::invalid_argument("power law: x and y must be positive");
    lx.push_back(std::log(x[i]));
    ly.push_back(std::log(y[i]));
    le.push_back(y_err[i] / y[i]);
  }
}
}  // namespace

PowerLawFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& y_err) {
  std::vector<double> lx, ly, le;
  logs(x, y, y_err, lx, ly, le);
  const LineFit f = fit_line(lx, ly, le);
  PowerLawFit p;
  p.exponent = f.c1;
  p.exponent_err = f.err_c1();
  p.amplitude = std::exp(f.c0);
  p.chi2_per_dof = f.chi2_per_dof();
  p.n = f.n;
  return p;
}

FixedPowerLaw fit_fixed_power_law(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& y_err,
                                  double exponent) {
  std::vector<double> lx, ly, le;
  logs(x, y, y_err, lx, ly, le);
  if (lx.empty()) throw std::invalid_argument("power law: no points");
  // ln A is the weighted mean of ln y - e ln x.
  double sw = 0, swr = 0;
  for (std::size_t i = 0; i < lx.size(); ++i) {
    const double w = 1.0 / (le[i] * le[i]);
    sw += w;
    swr += w * (ly[i] - exponent * lx[i]);
  }
  const double lnA = swr / sw;
  double chi2 = 0;
  for (std::size_t i = 0; i < lx.size(); ++i) chi2 += std::pow((ly[i] - exponent * lx[i] - lnA) / le[i], 2);
  FixedPowerLaw r;
  r.amplitude = std::exp(lnA);
  r.n = lx.size();
  r.chi2_per_dof = r.n > 1 ? chi2 / static_cast<double>(r.n - 1) : 0.0;
  return r;
}

}  // namespace jamscale
