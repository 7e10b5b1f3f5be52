// The residual of one point of a collapse fit, (ln X - ln model) / sigma_rel
// with the model of master_curve.h, in two twins:
//   CollapseResidual, for ceres::DynamicAutoDiffCostFunction: every parameter
//     a Jet, the spline values included; obviously right, and the reference.
//   CollapseCost, the one the fit uses: the model is linear in the spline
//     values y, ln X = ... + sum_k B_k(zeta) y_k (ClampedSpline::weights), so
//     their derivatives are the weights B_k, written out, and only the seven
//     scalars (phi_J, a, b, ln A, ln r, c, w) are carried as Jets. The
//     autodiff twin carries all K + 5 of them through the spline's O(K) sums
//     in passes of 8, which made the fit cost O(K^2) per point.
// tests/collapse_residual_test.cc holds the two together.
//
// Parameter blocks, in this order: phi_J, a, b (or the shared ratio 1/alpha
// with b = a / alpha, Eq. (alpha)), ln A, ln r, the free spline values (all
// knots but the one at zeta = 0 and the jammed end, both 0), c, w.
#pragma once

#include <ceres/ceres.h>
#include <ceres/jet.h>

#include <array>
#include <cassert>
#include <cmath>

#include "exponents.h"
#include "master_curve.h"

namespace jamscale {

// Whether knot k of K carries a free spline value: all but the one at
// zeta = 0 and the jammed end (the last), both 0.
inline bool is_free_knot(int k, int K, int zero_knot) { return k != zero_knot && k < K - 1; }

// y at each of the K knots from the free values, in order.
template <class T>
void spread_free_values(const T* free, int K, int zero_knot, T* y) {
  for (int k = 0, j = 0; k < K; ++k) y[k] = is_free_knot(k, K, zero_knot) ? free[j++] : T(0.0);
}

struct CollapsePoint {
  double phi, ln_gdot, ln_x, inv_sigma;
  Asymptotes asymptotes;
  const ClampedSpline* spline;
  int zero_knot;              // the knot at zeta = 0
  bool shared_ratio = false;  // block 2 is 1/alpha: b = a / alpha

  int free_values() const { return spline->size() - 2; }
  // y at every knot from the free values (0 at the zero knot and the jammed end).
  template <class T>
  void knot_values(const T* free, T* y) const {
    spread_free_values(free, spline->size(), zero_knot, y);
  }
};

// Knot counts the fit accepts (FitSpec::knots, 4 to 40) fit these buffers.
inline constexpr int kMaxKnots = 40;

struct CollapseResidual {
  CollapsePoint pt;

  template <class T>
  bool operator()(T const* const* p, T* r) const {
    const T b = pt.shared_ratio ? p[1][0] * p[2][0] : p[2][0];
    std::array<T, kMaxKnots> y;
    pt.knot_values(p[5], y.data());
    const T model = log_collapse_model(p[0][0], p[1][0], b, p[3][0], p[4][0], p[6][0], p[7][0], pt.phi, pt.ln_gdot,
                                       pt.asymptotes, *pt.spline, y.data());
    r[0] = (pt.ln_x - model) * pt.inv_sigma;
    // Far from the data the scaled rate can overflow: reject that step.
    return std::isfinite(value_of(r[0]));
  }
};

class CollapseCost final : public ceres::CostFunction {
 public:
  explicit CollapseCost(const CollapsePoint& pt) : pt_(pt) {
    assert(pt.spline->size() <= kMaxKnots);
    set_num_residuals(1);
    auto* sizes = mutable_parameter_block_sizes();
    *sizes = {1, 1, 1, 1, 1, pt.free_values(), 1, 1};
  }

  bool Evaluate(double const* const* p, double* r, double** jac) const override {
    using J = ceres::Jet<double, 7>;
    // The scalar blocks, in Jet order: 0..4 are blocks 0..4, 5 is c (block
    // 6), 6 is w (block 7).
    const J phi_J(p[0][0], 0), a(p[1][0], 1), p2(p[2][0], 2), lnA(p[3][0], 3), lnr(p[4][0], 4), c(p[6][0], 5),
        w(p[7][0], 6);
    const J b = pt_.shared_ratio ? a * p2 : p2;
    std::array<double, kMaxKnots> y;
    pt_.knot_values(p[5], y.data());
    J zeta;
    const J model = log_collapse_model(phi_J, a, b, lnA, lnr, c, w, pt_.phi, pt_.ln_gdot, pt_.asymptotes, *pt_.spline,
                                       y.data(), &zeta);
    const J res = (pt_.ln_x - model) * pt_.inv_sigma;
    r[0] = res.a;
    if (!std::isfinite(r[0])) return false;
    if (!jac) return true;
    static constexpr int kBlockOfJet[7] = {0, 1, 2, 3, 4, 6, 7};
    for (int k = 0; k < 7; ++k)
      if (jac[kBlockOfJet[k]]) jac[kBlockOfJet[k]][0] = res.v[k];
    if (jac[5]) {
      // d r / d y_k = -inv_sigma B_k(zeta), for the free values.
      std::array<double, kMaxKnots> weight;
      pt_.spline->weights(zeta.a, weight.data());
      const int K = pt_.spline->size();
      for (int k = 0, j = 0; k < K; ++k)
        if (is_free_knot(k, K, pt_.zero_knot)) jac[5][j++] = -pt_.inv_sigma * weight[k];
    }
    return true;
  }

 private:
  CollapsePoint pt_;
};

}  // namespace jamscale
