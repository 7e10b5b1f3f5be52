// Four doubles as one value: the lane type of the vector pair kernel
// (simd_pair_loop.h); and Simd2, two doubles, a 2D force slot of its pass 2
// (loads and adds only). With AVX2 (chosen at build time: -march=native on a CPU
// that has it) each operation is one instruction on a 256-bit register; the
// portable fallback does the same arithmetic lane by lane, so a build for any
// CPU gives the same numbers up to the contraction of multiply-adds.
//
// The contact laws (contact.h) are templates on their number type, so the one
// law serves the scalar loop (double) and this kernel (Simd4) alike. The
// operations are what the laws need: + - * /, sqrt, fused multiply-add, a
// comparison to a mask and a select; and what the kernel needs: loads,
// stores, rounding to an integer (the minimum image), a 4 x 4 transpose, an
// interleave, unpacks and horizontal sums.
#pragma once

#include <cmath>
#include <cstdint>

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#define JAMSCALE_SIMD_AVX2 1
#else
#define JAMSCALE_SIMD_AVX2 0
#endif

// Everything built on these types sits in an inline namespace named by the
// instruction set, so that code compiled for AVX2 and portable code linked
// into one program (the simulator's library is built for the host's CPU, a
// test or a user's program may not be) never share a mangled name: Simd4 is
// passed in a 256-bit register in one and in memory in the other.
#if JAMSCALE_SIMD_AVX2
#define JAMSCALE_SIMD_NAMESPACE_BEGIN inline namespace simd_avx2 {
#else
#define JAMSCALE_SIMD_NAMESPACE_BEGIN inline namespace simd_portable {
#endif
#define JAMSCALE_SIMD_NAMESPACE_END }

namespace jamscale {
JAMSCALE_SIMD_NAMESPACE_BEGIN

#if JAMSCALE_SIMD_AVX2

struct Simd4 {
  __m256d v;
  Simd4() = default;
  Simd4(double a) : v(_mm256_set1_pd(a)) {}  // NOLINT: a scalar broadcasts, as in the laws' k * xi
  Simd4(double a, double b, double c, double d) : v(_mm256_setr_pd(a, b, c, d)) {}
  explicit Simd4(__m256d a) : v(a) {}
  static Simd4 load(const double* p) { return Simd4(_mm256_loadu_pd(p)); }
  void store(double* p) const { _mm256_storeu_pd(p, v); }
};
// Two doubles: a slot of the kernel's 2D forces (x and y), in pass 2.
struct Simd2 {
  __m128d v;
  Simd2() = default;
  Simd2(double a) : v(_mm_set1_pd(a)) {}  // NOLINT: as above
  explicit Simd2(__m128d a) : v(a) {}
  static Simd2 load(const double* p) { return Simd2(_mm_loadu_pd(p)); }
};
inline Simd2 operator+(Simd2 a, Simd2 b) { return Simd2(_mm_add_pd(a.v, b.v)); }
inline Simd2 operator-(Simd2 a, Simd2 b) { return Simd2(_mm_sub_pd(a.v, b.v)); }
inline double lane(Simd2 a, int l) { return l == 0 ? _mm_cvtsd_f64(a.v) : _mm_cvtsd_f64(_mm_unpackhi_pd(a.v, a.v)); }

// The lanes where a comparison held.
struct Mask4 {
  __m256d m;
  int bits() const { return _mm256_movemask_pd(m); }
};

inline Simd4 operator+(Simd4 a, Simd4 b) { return Simd4(_mm256_add_pd(a.v, b.v)); }
inline Simd4 operator-(Simd4 a, Simd4 b) { return Simd4(_mm256_sub_pd(a.v, b.v)); }
inline Simd4 operator*(Simd4 a, Simd4 b) { return Simd4(_mm256_mul_pd(a.v, b.v)); }
inline Simd4 operator/(Simd4 a, Simd4 b) { return Simd4(_mm256_div_pd(a.v, b.v)); }
inline Simd4 operator-(Simd4 a) { return Simd4(_mm256_xor_pd(a.v, _mm256_set1_pd(-0.0))); }
inline Simd4 sqrt(Simd4 a) { return Simd4(_mm256_sqrt_pd(a.v)); }
inline Simd4 mul_add(Simd4 a, Simd4 b, Simd4 c) { return Simd4(_mm256_fmadd_pd(a.v, b.v, c.v)); }
// std::nearbyint lane by lane (the default rounding: to nearest, ties to even).
inline Simd4 nearbyint(Simd4 a) { return Simd4(_mm256_round_pd(a.v, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC)); }
inline Mask4 operator<(Simd4 a, Simd4 b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ)}; }
inline Mask4 operator>(Simd4 a, Simd4 b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ)}; }
inline Mask4 operator>=(Simd4 a, Simd4 b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_GE_OQ)}; }
// !(a >= b): true where a < b and where either is NaN.
inline Mask4 not_at_least(Simd4 a, Simd4 b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_NGE_UQ)}; }
// a where m holds, else 0 (+0.0: whatever a is there, NaN included).
inline Simd4 select_or_zero(Mask4 m, Simd4 a) { return Simd4(_mm256_and_pd(m.m, a.v)); }
// a where m holds, else b.
inline Simd4 select(Mask4 m, Simd4 a, Simd4 b) { return Simd4(_mm256_blendv_pd(b.v, a.v, m.m)); }
// Makes a value opaque to the compiler, so that the multiply that made it is
// not fused into an add that uses it (contraction): where a value has more
// uses in one caller than in another (a measuring step's sums), the fusing
// would otherwise differ between them, and with it the rounding.
inline void opaque(Simd4& a) { asm("" : "+x"(a.v)); }
inline double lane(Simd4 a, int l) {
  alignas(32) double t[4];
  _mm256_store_pd(t, a.v);
  return t[l];
}
inline double sum_lanes(Simd4 a) {
  const __m128d lo = _mm256_castpd256_pd128(a.v), hi = _mm256_extractf128_pd(a.v, 1);
  const __m128d s = _mm_add_pd(lo, hi);
  return _mm_cvtsd_f64(_mm_add_sd(s, _mm_unpackhi_pd(s, s)));
}
// Rows r[0..3] (four values each) to columns: r[k] becomes lane k of c[0..3].
inline void transpose(const Simd4 (&r)[4], Simd4 (&c)[4]) {
  const __m256d t0 = _mm256_unpacklo_pd(r[0].v, r[1].v), t1 = _mm256_unpackhi_pd(r[0].v, r[1].v);
  const __m256d t2 = _mm256_unpacklo_pd(r[2].v, r[3].v), t3 = _mm256_unpackhi_pd(r[2].v, r[3].v);
  c[0] = Simd4(_mm256_permute2f128_pd(t0, t2, 0x20));
  c[1] = Simd4(_mm256_permute2f128_pd(t1, t3, 0x20));
  c[2] = Simd4(_mm256_permute2f128_pd(t0, t2, 0x31));
  c[3] = Simd4(_mm256_permute2f128_pd(t1, t3, 0x31));
}

// Two vectors' lanes in pairs: lo = a0 b0 a1 b1, hi = a2 b2 a3 b3 (the
// kernel's 2D slots, x and y side by side).
inline void interleave(Simd4 a, Simd4 b, Simd4& lo, Simd4& hi) {
  const __m256d t0 = _mm256_unpacklo_pd(a.v, b.v), t1 = _mm256_unpackhi_pd(a.v, b.v);  // a0 b0 a2 b2, a1 b1 a3 b3
  lo = Simd4(_mm256_permute2f128_pd(t0, t1, 0x20));
  hi = Simd4(_mm256_permute2f128_pd(t0, t1, 0x31));
}

// Two slots of two doubles in one vector: lo0 lo1 hi0 hi1 (pass 2 sums two
// 2D grains at once).
inline Simd4 load_halves(const double* lo, const double* hi) {
  return Simd4(_mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(lo)), _mm_loadu_pd(hi), 1));
}
// The even lanes of a and b in pairs, and the odd ones: a0 b0 a2 b2, a1 b1 a3 b3.
inline Simd4 unpack_even(Simd4 a, Simd4 b) { return Simd4(_mm256_unpacklo_pd(a.v, b.v)); }
inline Simd4 unpack_odd(Simd4 a, Simd4 b) { return Simd4(_mm256_unpackhi_pd(a.v, b.v)); }

#else  // the portable fallback: the same operations lane by lane

struct Simd4 {
  double v[4];
  Simd4() = default;
  Simd4(double a) : v{a, a, a, a} {}  // NOLINT: as above
  Simd4(double a, double b, double c, double d) : v{a, b, c, d} {}
  static Simd4 load(const double* p) { return {p[0], p[1], p[2], p[3]}; }
  void store(double* p) const {
    for (int l = 0; l < 4; ++l) p[l] = v[l];
  }
  template <class F>
  static Simd4 map(F f) {
    return {f(0), f(1), f(2), f(3)};
  }
};
struct Simd2 {
  double v[2];
  Simd2() = default;
  Simd2(double a) : v{a, a} {}  // NOLINT: as above
  Simd2(double a, double b) : v{a, b} {}
  static Simd2 load(const double* p) { return {p[0], p[1]}; }
};
inline Simd2 operator+(Simd2 a, Simd2 b) { return {a.v[0] + b.v[0], a.v[1] + b.v[1]}; }
inline Simd2 operator-(Simd2 a, Simd2 b) { return {a.v[0] - b.v[0], a.v[1] - b.v[1]}; }
inline double lane(Simd2 a, int l) { return a.v[l]; }
struct Mask4 {
  bool m[4];
  int bits() const { return m[0] | m[1] << 1 | m[2] << 2 | m[3] << 3; }
};
inline Simd4 operator+(Simd4 a, Simd4 b) { return Simd4::map([&](int l) { return a.v[l] + b.v[l]; }); }
inline Simd4 operator-(Simd4 a, Simd4 b) { return Simd4::map([&](int l) { return a.v[l] - b.v[l]; }); }
inline Simd4 operator*(Simd4 a, Simd4 b) { return Simd4::map([&](int l) { return a.v[l] * b.v[l]; }); }
inline Simd4 operator/(Simd4 a, Simd4 b) { return Simd4::map([&](int l) { return a.v[l] / b.v[l]; }); }
inline Simd4 operator-(Simd4 a) { return Simd4::map([&](int l) { return -a.v[l]; }); }
inline Simd4 sqrt(Simd4 a) { return Simd4::map([&](int l) { return std::sqrt(a.v[l]); }); }
// Unfused without FMA hardware, where std::fma would be a slow library call.
inline Simd4 mul_add(Simd4 a, Simd4 b, Simd4 c) {
  return Simd4::map([&](int l) { return a.v[l] * b.v[l] + c.v[l]; });
}
inline Simd4 nearbyint(Simd4 a) { return Simd4::map([&](int l) { return std::nearbyint(a.v[l]); }); }
inline Mask4 operator<(Simd4 a, Simd4 b) { return {{a.v[0] < b.v[0], a.v[1] < b.v[1], a.v[2] < b.v[2], a.v[3] < b.v[3]}}; }
inline Mask4 operator>(Simd4 a, Simd4 b) { return b < a; }
inline Mask4 operator>=(Simd4 a, Simd4 b) {
  return {{a.v[0] >= b.v[0], a.v[1] >= b.v[1], a.v[2] >= b.v[2], a.v[3] >= b.v[3]}};
}
inline Mask4 not_at_least(Simd4 a, Simd4 b) {
  return {{!(a.v[0] >= b.v[0]), !(a.v[1] >= b.v[1]), !(a.v[2] >= b.v[2]), !(a.v[3] >= b.v[3])}};
}
inline Simd4 select_or_zero(Mask4 m, Simd4 a) { return Simd4::map([&](int l) { return m.m[l] ? a.v[l] : 0.0; }); }
inline Simd4 select(Mask4 m, Simd4 a, Simd4 b) { return Simd4::map([&](int l) { return m.m[l] ? a.v[l] : b.v[l]; }); }
inline void opaque(Simd4& a) { asm("" : "+m"(a.v)); }  // through memory: any GNU target
inline double lane(Simd4 a, int l) { return a.v[l]; }
inline double sum_lanes(Simd4 a) { return (a.v[0] + a.v[2]) + (a.v[1] + a.v[3]); }
inline void transpose(const Simd4 (&r)[4], Simd4 (&c)[4]) {
  for (int k = 0; k < 4; ++k) c[k] = Simd4::map([&](int l) { return r[l].v[k]; });
}
inline void interleave(Simd4 a, Simd4 b, Simd4& lo, Simd4& hi) {
  lo = {a.v[0], b.v[0], a.v[1], b.v[1]};
  hi = {a.v[2], b.v[2], a.v[3], b.v[3]};
}
inline Simd4 load_halves(const double* lo, const double* hi) { return {lo[0], lo[1], hi[0], hi[1]}; }
inline Simd4 unpack_even(Simd4 a, Simd4 b) { return {a.v[0], b.v[0], a.v[2], b.v[2]}; }
inline Simd4 unpack_odd(Simd4 a, Simd4 b) { return {a.v[1], b.v[1], a.v[3], b.v[3]}; }

#endif

// The scalar twin of mul_add: fused where the CPU fuses (as the compiler
// contracts a * b + c there), so that a scalar tail rounds as the lanes do.
inline double mul_add_scalar(double a, double b, double c) {
#if defined(__FMA__) || defined(__ARM_FEATURE_FMA)
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

JAMSCALE_SIMD_NAMESPACE_END
}  // namespace jamscale
