// The collapse fit's residual with written-out spline derivatives
// (CollapseCost) against its autodiff twin (CollapseResidual), and the
// spline's weights against the spline itself.
#include "collapse_residual.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

namespace jamscale {
namespace {

// Knots from -2.5 to 3.5 with one at zeta = 0, as the fit places them.
ClampedSpline spline_of(int K, int* zero) {
  std::vector<double> x(K);
  for (int k = 0; k < K; ++k) x[k] = -2.5 + 6.0 * k / (K - 1);
  int iz = 1;
  for (int k = 1; k < K - 1; ++k)
    if (std::abs(x[k]) < std::abs(x[iz])) iz = k;
  x[iz] = 0.0;
  *zero = iz;
  return ClampedSpline(x);
}

TEST(ClampedSpline, WeightsReproduceTheSplineInsideAndBeyondItsEnds) {
  int zero = 0;
  const ClampedSpline s = spline_of(9, &zero);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<double> y(9), w(9);
  for (int trial = 0; trial < 50; ++trial) {
    for (double& v : y) v = U(rng);
    const double zeta = 4.5 * U(rng) + 0.5;  // -4 to 5: both flat ends too
    s.weights(zeta, w.data());
    double sum = 0;
    for (int k = 0; k < 9; ++k) sum += w[k] * y[k];
    EXPECT_NEAR(sum, s(zeta, y.data()), 1e-13) << "zeta " << zeta;
  }
  // The weights interpolate: B_k(x_j) = delta_kj.
  for (int j = 0; j < 9; ++j) {
    s.weights(s.knots()[j], w.data());
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(w[k], k == j ? 1.0 : 0.0, 1e-13) << "knot " << j << ", weight " << k;
  }
}

// Residual and every Jacobian of the two twins at random states, points on
// both sides of phi_J and beyond the knots, with and without the shared ratio.
TEST(CollapseCost, EqualsItsAutodiffTwinInValueAndEveryDerivative) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0, 1);
  int checked = 0, below = 0, above = 0, inside = 0;
  for (int K : {5, 12, 28, 40})
    for (bool shared : {false, true})
      for (Observable obs : {Observable::S, Observable::T}) {
        int zero = 0;
        const ClampedSpline s = spline_of(K, &zero);
        for (int trial = 0; trial < 20; ++trial) {
          const CollapsePoint pt{0.80 + 0.08 * U(rng), std::log(1e-7) + 9.0 * U(rng), std::log(0.01 + U(rng)),
                                 1.0 / (0.01 + 0.05 * U(rng)), asymptotes(obs), &s, zero, shared};
          std::vector<double> scal{0.82 + 0.04 * U(rng), 0.8 + 1.5 * U(rng), shared ? 0.3 + 0.4 * U(rng) : 0.3 + 0.6 * U(rng),
                                   U(rng) - 0.5, U(rng) - 0.5, 2.0 * U(rng) - 1.0, 0.2 + 1.5 * U(rng)};
          std::vector<double> free(K - 2);
          for (double& v : free) v = 2.0 * U(rng) - 1.0;
          double phi_J = scal[0], a = scal[1], p2 = scal[2], lnA = scal[3], lnr = scal[4], c = scal[5], w = scal[6];
          const double* p[8] = {&phi_J, &a, &p2, &lnA, &lnr, free.data(), &c, &w};

          ceres::DynamicAutoDiffCostFunction<CollapseResidual, 8> twin(new CollapseResidual{pt});
          for (int k = 0; k < 5; ++k) twin.AddParameterBlock(1);
          twin.AddParameterBlock(K - 2);
          twin.AddParameterBlock(1);
          twin.AddParameterBlock(1);
          twin.SetNumResiduals(1);
          const CollapseCost fast(pt);
          ASSERT_EQ(fast.parameter_block_sizes(), twin.parameter_block_sizes());

          std::vector<std::vector<double>> jt(8), jf(8);
          double* jtp[8];
          double* jfp[8];
          for (int b = 0; b < 8; ++b) {
            const int n = b == 5 ? K - 2 : 1;
            jt[b].assign(n, NAN), jf[b].assign(n, NAN);
            jtp[b] = jt[b].data(), jfp[b] = jf[b].data();
          }
          double rt = NAN, rf = NAN;
          const bool ok_t = twin.Evaluate(p, &rt, jtp), ok_f = fast.Evaluate(p, &rf, jfp);
          ASSERT_EQ(ok_t, ok_f);
          if (!ok_t) continue;
          const double tol = 1e-11 * (1.0 + std::abs(rt));
          EXPECT_NEAR(rf, rt, tol) << "K " << K << ", trial " << trial;
          for (int b = 0; b < 8; ++b)
            for (std::size_t j = 0; j < jt[b].size(); ++j)
              EXPECT_NEAR(jf[b][j], jt[b][j], 1e-10 * (1.0 + std::abs(jt[b][j])))
                  << "K " << K << ", shared " << shared << ", block " << b << ", entry " << j;
          // The residual alone, and Jacobians left out (constant blocks:
          // c, and the spline values): the others as before.
          double r_only = NAN;
          ASSERT_TRUE(fast.Evaluate(p, &r_only, nullptr));
          EXPECT_EQ(r_only, rf);
          std::vector<std::vector<double>> jp(8);
          double* jpp[8];
          for (int b = 0; b < 8; ++b) {
            jp[b].assign(jf[b].size(), NAN);
            jpp[b] = (b == 5 || b == 6) ? nullptr : jp[b].data();
          }
          ASSERT_TRUE(fast.Evaluate(p, &r_only, jpp));
          for (int b = 0; b < 8; ++b)
            if (jpp[b]) EXPECT_EQ(jp[b], jf[b]) << "block " << b;
          // Where the point lies on the spline: beyond either end (flat) or inside.
          const double b_val = shared ? a * p2 : p2;
          const double zeta = std::asinh(0.5 * (pt.phi - phi_J) * std::exp(-(b_val / a) * (lnr + pt.ln_gdot)));
          (zeta <= s.knots().front() ? below : zeta >= s.knots().back() ? above : inside) += 1;
          ++checked;
        }
      }
  EXPECT_EQ(checked, 320);
  EXPECT_GT(below, 10);
  EXPECT_GT(above, 10);
  EXPECT_GT(inside, 50);
}

// Far from the data the scaled rate overflows: both twins reject the step.
TEST(CollapseCost, RejectsAnOverflowingStateAsItsTwinDoes) {
  int zero = 0;
  const ClampedSpline s = spline_of(8, &zero);
  const CollapsePoint pt{0.85, std::log(1e-6), std::log(0.1), 50.0, asymptotes(Observable::S), &s, zero, false};
  double phi_J = 0.84, a = 1.0, b = 0.4, lnA = 0.0, lnr = 0.0, c = 1.0, w = 800.0;  // (r gdot)^w: 1e-4800 -> 0
  std::vector<double> free(6, 0.1);
  const double* p[8] = {&phi_J, &a, &b, &lnA, &lnr, free.data(), &c, &w};
  const CollapseCost fast(pt);
  double r = 0;
  EXPECT_TRUE(fast.Evaluate(p, &r, nullptr));
  w = -800.0;  // (r gdot)^w overflows
  EXPECT_FALSE(fast.Evaluate(p, &r, nullptr));
  EXPECT_FALSE(CollapseResidual{pt}(p, &r));
}

}  // namespace
}  // namespace jamscale
