// The master curve of a collapse, as templated functions: the fit's residual
// (collapse_residual.h) differentiates them with respect to the scalars, its
// autodiff twin also with respect to the spline values (ceres::CubicInterpolator
// cannot differentiate with respect to its grid values).
//
// In the single-variable form X = A (r gdot)^b H(u), u = Phi / (r gdot)^(b/a)
// (smooth through phi_J), with Phi = phi - phi_J, the curve is
//   ln H(u) = j+ L+(u) + j- L-(u) + s(zeta(u)),
// where L+ -> ln u (u -> +inf), L- -> ln|u| (u -> -inf), both vanish at u = 0
// and on the other side; zeta = asinh(u/2). The exponents of the asymptotes
// follow from the scaling theory (Eqs. (jammed:scaling), (unjammed:scaling)):
//   j+ = a (1 - c_jam / b),  j- = a (1 - c_unj / b).
// s is a clamped cubic spline with s(0) = 0 (then X = A (r gdot)^b at phi_J,
// Eq. (critical:scaling), which defines r) and s = 0 at its jammed end (then
// X -> A |Phi|^a, or A r gdot |Phi|^(a - a/b) for T, Eq. (jammed:scaling),
// which defines A): the amplitudes are built into the representation and the
// spline cannot trade against them. Its unjammed end is free (the Bagnold
// coefficient).
#pragma once

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

#include "exponents.h"

namespace jamscale {

inline double value_of(double x) { return x; }
template <class J>
auto value_of(const J& x) -> decltype(x.a) {
  return x.a;
}

// Clamped cubic spline (zero slope at both ends, flat outside) through
// (x_k, y_k): second derivatives M = C y, C fixed by the knots.
class ClampedSpline {
 public:
  explicit ClampedSpline(std::vector<double> knots) : x_(std::move(knots)) {
    const int n = static_cast<int>(x_.size());
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n), B = Eigen::MatrixXd::Zero(n, n);
    for (int k = 0; k < n; ++k) {
      if (k == 0) {
        const double h = x_[1] - x_[0];
        A(0, 0) = 2 * h;
        A(0, 1) = h;
        B(0, 0) = -6 / h;
        B(0, 1) = 6 / h;
      } else if (k == n - 1) {
        const double h = x_[n - 1] - x_[n - 2];
        A(k, k - 1) = h;
        A(k, k) = 2 * h;
        B(k, k - 1) = 6 / h;
        B(k, k) = -6 / h;
      } else {
        const double h0 = x_[k] - x_[k - 1], h1 = x_[k + 1] - x_[k];
        A(k, k - 1) = h0;
        A(k, k) = 2 * (h0 + h1);
        A(k, k + 1) = h1;
        B(k, k - 1) = 6 / h0;
        B(k, k) = -6 / h0 - 6 / h1;
        B(k, k + 1) = 6 / h1;
      }
    }
    C_ = A.partialPivLu().solve(B);
  }

  const std::vector<double>& knots() const { return x_; }
  int size() const { return static_cast<int>(x_.size()); }

  // s(zeta) for the values y at the knots (y may be plain numbers while zeta
  // carries derivatives).
  template <class T, class Y>
  T operator()(const T& zeta, const Y* y) const {
    const int n = size();
    const double z = value_of(zeta);
    if (z <= x_.front()) return T(y[0]);
    if (z >= x_.back()) return T(y[n - 1]);
    const int k = interval(z);
    Y Mk = Y(0.0), Mk1 = Y(0.0);
    for (int j = 0; j < n; ++j) {
      Mk += C_(k, j) * y[j];
      Mk1 += C_(k + 1, j) * y[j];
    }
    const double h = x_[k + 1] - x_[k];
    const T t = (zeta - x_[k]) / h;
    const T u = 1.0 - t;
    return u * y[k] + t * y[k + 1] + (h * h / 6.0) * ((u * u * u - u) * Mk + (t * t * t - t) * Mk1);
  }

  // The weights B_k(zeta) of s(zeta) = sum_k B_k(zeta) y_k (s is linear in
  // y), into w[0 .. size()): d s / d y_k, the same terms as operator().
  void weights(double zeta, double* w) const {
    const int n = size();
    std::fill(w, w + n, 0.0);
    if (zeta <= x_.front()) {
      w[0] = 1.0;
      return;
    }
    if (zeta >= x_.back()) {
      w[n - 1] = 1.0;
      return;
    }
    const int k = interval(zeta);
    const double h = x_[k + 1] - x_[k];
    const double t = (zeta - x_[k]) / h, u = 1.0 - t;
    const double ck = (h * h / 6.0) * (u * u * u - u), ck1 = (h * h / 6.0) * (t * t * t - t);
    for (int j = 0; j < n; ++j) w[j] = ck * C_(k, j) + ck1 * C_(k + 1, j);
    w[k] += u;
    w[k + 1] += t;
  }

 private:
  // The k with x_k <= z < x_(k+1), for x_0 < z < x_(n-1).
  int interval(double z) const {
    const int k = static_cast<int>(std::upper_bound(x_.begin(), x_.end(), z) - x_.begin()) - 1;
    return std::min(std::max(k, 0), size() - 2);
  }

  std::vector<double> x_;
  Eigen::MatrixXd C_;
};

// asinh without cancellation for negative arguments; differentiable.
template <class T>
T asinh_t(const T& y) {
  using std::log;
  using std::sqrt;
  if (value_of(y) < 0) return -log(-y + sqrt(y * y + 1.0));
  return log(y + sqrt(y * y + 1.0));
}

// ln H(u) of the header, given the spline values y (size = knots); zeta,
// if given, receives the spline's argument zeta(u).
template <class T, class Y>
T log_master_curve(const T& u, const T& j_plus, const T& j_minus, const ClampedSpline& s, const Y* y,
                   T* zeta = nullptr) {
  using std::log;
  const T p = 0.5 * log(1.0 + u * u);
  const T q = asinh_t(0.5 * u);
  if (zeta) *zeta = q;
  const T L_plus = 0.5 * (p + q), L_minus = 0.5 * (p - q);
  return j_plus * L_plus + j_minus * L_minus + s(q, y);
}

// ln X of the collapse, the one formula the residual, the evaluation and the
// report share (Eqs. (T:scale)-(w:scale) in the single-variable form above):
//   ln X = ln A + b ln(r gdot) + ln H(u) + c (r gdot)^w,
//   u = (phi - phi_J) (r gdot)^(-b/a),
// with the asymptotes' exponents j+ and j- from the observable's c_jam, c_unj.
// The last term is the leading correction to scaling (c = 0: none): an
// irrelevant variable adds gdot^(omega / z nu) h(x) to the scaling function
// (Olsson and Teitel, PRE 83, 030302 (2011); Vagberg, Olsson and Teitel, PRE
// 93, 052902 (2016)), here with h proportional to the leading one, so that
// X = A (r gdot)^b H(u) (1 + c (r gdot)^w) to first order in c; w = omega / z nu.
template <class T, class Y>
T log_collapse_model(const T& phi_J, const T& a, const T& b, const T& lnA, const T& lnr, const T& c, const T& w,
                     double phi, double ln_gdot, const Asymptotes& as, const ClampedSpline& s, const Y* y,
                     T* zeta = nullptr) {
  using std::exp;
  const T ln_rg = lnr + ln_gdot;
  const T u = (phi - phi_J) * exp(-(b / a) * ln_rg);
  const T j_plus = a * (1.0 - as.c_jammed / b), j_minus = a * (1.0 - as.c_unjammed / b);
  return lnA + b * ln_rg + log_master_curve(u, j_plus, j_minus, s, y, zeta) + c * exp(w * ln_rg);
}

}  // namespace jamscale
