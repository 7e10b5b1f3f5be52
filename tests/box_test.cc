// The Lees-Edwards box: images, wrapping, the velocity jump.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "box.h"

namespace jamscale {
namespace {

// Brute force over images: j shifted by (a, b, c) periods in x, y, z, where a
// period in y also carries the offset in x.
template <int D>
double brute_force_distance(const LeesEdwardsBox<D>& box, const Vec<D>& ri, const Vec<D>& rj) {
  double best = std::numeric_limits<double>::infinity();
  const int R = 4;
  std::array<int, D> k;
  k.fill(-R);
  while (true) {
    Vec<D> img = rj;
    img[1] += k[1] * box.length(1);
    img[0] += k[1] * box.offset() + k[0] * box.length(0);
    for (int d = 2; d < D; ++d) img[d] += k[d] * box.length(d);
    double r2 = 0;
    for (int d = 0; d < D; ++d) r2 += (ri[d] - img[d]) * (ri[d] - img[d]);
    best = std::min(best, std::sqrt(r2));
    int d = 0;
    while (d < D && k[d] == R) k[d++] = -R;
    if (d == D) break;
    ++k[d];
  }
  return best;
}

template <int D>
void check_minimum_image() {
  std::mt19937_64 rng(7 + D);
  std::uniform_real_distribution<double> u(-0.5, 1.5);  // also unwrapped positions
  Vec<D> L;
  for (int d = 0; d < D; ++d) L[d] = 7.0 + d;
  LeesEdwardsBox<D> box(L, 0.01);
  for (int trial = 0; trial < 2000; ++trial) {
    box.set_offset(u(rng) * 50.0);
    Vec<D> ri, rj;
    for (int d = 0; d < D; ++d) {
      ri[d] = u(rng) * L[d];
      rj[d] = u(rng) * L[d];
    }
    const auto s = box.separation(ri, rj);
    double r = 0;
    for (int d = 0; d < D; ++d) r += s.dr[d] * s.dr[d];
    r = std::sqrt(r);
    // The minimum image is unique for pairs closer than half the smallest side.
    const double brute = brute_force_distance<D>(box, ri, rj);
    if (brute < 0.45 * L[0]) ASSERT_NEAR(r, brute, 1e-12) << "trial " << trial;
    else ASSERT_GE(r, brute - 1e-12);
  }
}

TEST(LeesEdwardsBox, MinimumImageMatchesBruteForce2D) { check_minimum_image<2>(); }
TEST(LeesEdwardsBox, MinimumImageMatchesBruteForce3D) { check_minimum_image<3>(); }
TEST(LeesEdwardsBox, MinimumImageMatchesBruteForce4D) { check_minimum_image<4>(); }

TEST(LeesEdwardsBox, CrossingTheTopShiftsXByOffsetAndVxByShearVelocity) {
  LeesEdwardsBox<2> box({10.0, 10.0}, 0.1);
  box.set_offset(3.0);
  Vec<2> r{5.0, 10.1};
  double vx = 0.5;
  box.wrap(r, vx);
  EXPECT_NEAR(r[0], 2.0, 1e-12);
  EXPECT_NEAR(r[1], 0.1, 1e-12);
  EXPECT_NEAR(vx, 0.5 - 0.1 * 10.0, 1e-12);
  // ... and crossing the bottom does the opposite, with x folded into [0, L).
  Vec<2> q{8.0, -0.2};
  double wx = 0.0;
  box.wrap(q, wx);
  EXPECT_NEAR(q[0], 1.0, 1e-12);  // 8 + 3 = 11 -> 1
  EXPECT_NEAR(q[1], 9.8, 1e-12);
  EXPECT_NEAR(wx, 1.0, 1e-12);
}

TEST(LeesEdwardsBox, WrappingKeepsPeculiarVelocity) {
  // The peculiar velocity v_x - gdot y is the same before and after wrapping.
  LeesEdwardsBox<3> box({6.0, 8.0, 5.0}, 0.02);
  box.set_offset(1.234);
  Vec<3> r{2.0, 8.5, 1.0};
  double vx = 0.3;
  const double peculiar = vx - box.streaming_velocity(r[1]);
  box.wrap(r, vx);
  EXPECT_NEAR(vx - box.streaming_velocity(r[1]), peculiar, 1e-14);
}

TEST(LeesEdwardsBox, RelativeVelocityAcrossTheBoundaryIncludesTheImageVelocity) {
  // Two particles at rest relative to the flow, one just below the top and
  // one just above the bottom: their image relative velocity is gdot * dy.
  LeesEdwardsBox<2> box({10.0, 10.0}, 0.05);
  box.set_offset(4.0);
  const Vec<2> ri{1.0, 9.9}, rj{7.0, 0.1};  // image of j at (7 + 4 - 10, 10.1)
  const double vi = box.streaming_velocity(ri[1]), vj = box.streaming_velocity(rj[1]);
  const auto s = box.separation(ri, rj);
  EXPECT_EQ(s.image_y, 1);
  EXPECT_NEAR(s.dr[1], -0.2, 1e-12);
  EXPECT_NEAR(vi - vj - box.image_velocity(s.image_y), 0.05 * s.dr[1], 1e-12);
}

TEST(LeesEdwardsBox, OffsetStaysInRangeAfterManyWraps) {
  LeesEdwardsBox<2> box({9.0, 11.0}, 0.1);
  for (int k = 1; k <= 100000; k += 999) {
    box.set_time(0.7 * k);
    EXPECT_GE(box.offset(), 0.0);
    EXPECT_LT(box.offset(), 9.0);
    EXPECT_NEAR(box.offset(), std::fmod(0.1 * 11.0 * 0.7 * k, 9.0), 1e-9);
  }
}

}  // namespace
}  // namespace jamscale
