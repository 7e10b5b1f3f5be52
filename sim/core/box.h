// Lees-Edwards periodic box: the one place that knows about periodic images.
//
// Flow is along x (axis 0), the velocity gradient along y (axis 1); every other
// axis is plainly periodic. The streaming velocity is c_x(r) = gdot * y (the
// paper's c_alpha(r) = gdot y delta_{alpha,x}, below Eq. (P:ex)), so the image
// of the box one period up in y is displaced by `offset` = gdot * L_y * t (mod
// L_x) in x and moves faster by gdot * L_y in x.
#pragma once

#include <array>
#include <cassert>
#include <cmath>
#include <type_traits>

namespace jamscale {

template <int D>
using Vec = std::array<double, D>;

// Separation of a pair under the sheared minimum image convention.
template <int D>
struct PairSeparation {
  Vec<D> dr;   // r_i - (image of r_j) nearest to r_i
  int image_y; // how many periods up in y the image of j lies (ny)
};

// Whether s, the separation of r_i and r_j, is r_i - r_j as it stands: no
// period folded, so the nearest image of j is j itself. The pair loop takes
// such pairs without the minimum-image arithmetic (neighbour_list.h).
template <int D>
bool is_unfolded(const PairSeparation<D>& s, const std::type_identity_t<Vec<D>>& ri,
                 const std::type_identity_t<Vec<D>>& rj) {
  for (int d = 0; d < D; ++d)
    if (s.dr[d] != ri[d] - rj[d]) return false;
  return true;
}

template <int D>
class LeesEdwardsBox {
  static_assert(D >= 2, "Lees-Edwards needs a gradient axis");

 public:
  LeesEdwardsBox() = default;
  LeesEdwardsBox(const Vec<D>& length, double gdot) : L_(length), gdot_(gdot) {
    for (int d = 0; d < D; ++d) inv_L_[d] = 1.0 / L_[d];
  }

  const Vec<D>& length() const { return L_; }
  double length(int d) const { return L_[d]; }
  double volume() const {
    double v = 1.0;
    for (int d = 0; d < D; ++d) v *= L_[d];
    return v;
  }
  double gdot() const { return gdot_; }
  double offset() const { return offset_; }
  // Velocity of the image one period up in y relative to the primary box.
  double image_velocity() const { return gdot_ * L_[1]; }

  void set_offset(double offset) {
    offset_ = offset - L_[0] * std::floor(offset * inv_L_[0]);
    assert(offset_ >= 0.0 && offset_ < L_[0] + 1e-12);
  }
  // The boundary at time t since the start of the shear: offset gdot L_y t.
  // The one expression used everywhere, so that a restored run is identical.
  void set_time(double t) { set_offset(gdot_ * L_[1] * t); }

  // Sheared minimum image of r_i - r_j. Positions need not be wrapped: any
  // number of periods is folded back.
  PairSeparation<D> separation(const Vec<D>& ri, const Vec<D>& rj) const {
    PairSeparation<D> s;
    for (int d = 0; d < D; ++d) s.dr[d] = ri[d] - rj[d];
    const double ny = std::nearbyint(s.dr[1] * inv_L_[1]);
    s.dr[1] -= ny * L_[1];
    s.dr[0] -= ny * offset_;
    s.image_y = static_cast<int>(ny);
    s.dr[0] -= std::nearbyint(s.dr[0] * inv_L_[0]) * L_[0];
    for (int d = 2; d < D; ++d) s.dr[d] -= std::nearbyint(s.dr[d] * inv_L_[d]) * L_[d];
    return s;
  }

  // How far in x the image of the box image_y periods up in y is displaced:
  // the cell stencil (neighbour_list.h) shifts its rows across the y boundary
  // by it.
  double image_shift(int image_y) const { return image_y * offset_; }

  // How much faster in x the image of j that is image_y periods up moves than
  // j itself: the pair loop subtracts it from v_i - v_j.
  double image_velocity(int image_y) const { return image_y * image_velocity(); }

  // Bring a particle back into the primary box [0, L)^D. Crossing y shifts x
  // by the offset and v_x by gdot * L_y, so that the particle stays on the
  // same trajectory of the infinite sheared system.
  void wrap(Vec<D>& r, double& vx) const {
    const double ny = std::floor(r[1] * inv_L_[1]);
    if (ny != 0.0) {
      r[1] -= ny * L_[1];
      r[0] -= ny * offset_;
      vx -= ny * image_velocity();
    }
    for (int d = 0; d < D; ++d) {
      if (d == 1) continue;
      r[d] -= std::floor(r[d] * inv_L_[d]) * L_[d];
    }
    // Round-off can leave r[d] == L[d]; fold that onto 0.
    for (int d = 0; d < D; ++d)
      if (r[d] >= L_[d]) r[d] -= L_[d];
  }

  // Streaming velocity c_x(y) = gdot * y of the imposed shear profile.
  double streaming_velocity(double y) const { return gdot_ * y; }

 private:
  Vec<D> L_{};
  Vec<D> inv_L_{};
  double gdot_ = 0.0;
  double offset_ = 0.0;
};

}  // namespace jamscale
