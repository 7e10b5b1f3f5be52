// Contact laws as small value types. A law maps the overlap
// xi = sigma_ij - r_ij >= 0 of a pair and its normal relative velocity
// v_n = (v_i - v_j) . r_ij / r_ij to the normal force magnitudes; a positive
// force pushes the pair apart. One generic pair loop (pair_loop.h) applies it.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <string_view>

namespace jamscale {

// The normal force magnitudes of a contact, in double or, for the vector pair
// kernel, four contacts at once (simd.h): every law below is a template on
// its number type T, with the same expressions for both.
template <class T>
struct ContactForceOf {
  T elastic;  // f_el
  T viscous;  // f_vis
  T total() const { return elastic + viscous; }
};
using ContactForce = ContactForceOf<double>;

// --- traits --------------------------------------------------------------
// Each law also carries what the run needs to know of it:
//   reference_stiffness(): d f_el / d xi at a typical overlap, for the time-step
//     bound (stability.h) and the soft start's step;
//   soft_start_overlap(): the largest overlap, as a fraction of the smaller
//     diameter, that the soft start leaves, so that the first steps stay resolved;
//   reference_damping(): the dashpot's coefficient at that overlap;
//   name: the part's name as scenes spell it (law = "power" or "lj",
//     damping = "linear" or "hertz").

// Overlap at which nonlinear laws are linearised, in units of sigma_0: a
// typical upper end of overlaps in the dense sheared states of the paper.
inline constexpr double kReferenceOverlap = 0.1;
// For Delta < 1 the stiffness diverges at contact; take a smaller overlap.
inline double reference_overlap(double delta) { return delta >= 1.0 ? kReferenceOverlap : 0.1 * kReferenceOverlap; }
// The power laws' soft-start overlap.
inline constexpr double kSoftStartOverlap = 0.25;

// --- elastic parts -------------------------------------------------------

// f_el = k xi^Delta, Eq. (elastic:force), for any Delta > 0.
struct PowerLaw {
  static constexpr std::string_view name = "power";
  double k = 1.0;
  double delta = 1.0;
  double force(double xi, double /*sigma*/) const { return k * std::pow(xi, delta); }
  double energy(double xi, double /*sigma*/) const {
    return k * std::pow(xi, delta + 1.0) / (delta + 1.0);
  }
  // d f_el / d xi, the contact stiffness.
  double stiffness(double xi) const { return k * delta * std::pow(xi, delta - 1.0); }
  double reference_stiffness() const { return stiffness(reference_overlap(delta)); }
  static double soft_start_overlap() { return kSoftStartOverlap; }
};

// Delta = 1 of Eq. (elastic:force) without pow(); the fast twin of PowerLaw.
struct LinearSpring {
  static constexpr std::string_view name = "power";
  double k = 1.0;
  template <class T>
  T force(T xi, T /*sigma*/) const { return k * xi; }
  template <class T>
  T energy(T xi, T /*sigma*/) const { return 0.5 * k * xi * xi; }
  double stiffness(double /*xi*/) const { return k; }
  double reference_stiffness() const { return k; }
  static double soft_start_overlap() { return kSoftStartOverlap; }
};

// Delta = 3/2 of Eq. (elastic:force) (Hertz) with one sqrt instead of pow();
// the fast twin of PowerLaw for Delta = 3/2.
struct HertzSpring {
  static constexpr std::string_view name = "power";
  double k = 1.0;
  template <class T>
  T force(T xi, T /*sigma*/) const {
    using std::sqrt;
    return k * xi * sqrt(xi);
  }
  template <class T>
  T energy(T xi, T /*sigma*/) const {
    using std::sqrt;
    return 0.4 * k * xi * xi * sqrt(xi);
  }
  double stiffness(double xi) const { return 1.5 * k * std::sqrt(xi); }
  double reference_stiffness() const { return stiffness(kReferenceOverlap); }
  static double soft_start_overlap() { return kSoftStartOverlap; }
};

// Delta = n/2 of Eq. (elastic:force) for any whole n (the paper's 0.5, 2 and
// 2.5 among them) with products and at most one sqrt instead of pow(), which
// made those runs 2.3-2.8 times slower (docs/benchmarks.md). The fast twin of PowerLaw;
// two_delta is constant during a run, so its loop and test cost no
// mispredictions.
struct HalfIntegerPowerLaw {
  static constexpr std::string_view name = "power";
  double k = 1.0;
  int two_delta = 2;
  double delta() const { return 0.5 * two_delta; }
  template <class T>
  T force(T xi, T /*sigma*/) const {
    using std::sqrt;
    T f = k;
    for (int i = 0; i < two_delta / 2; ++i) f = f * xi;
    if (two_delta % 2) f = f * sqrt(xi);
    return f;
  }
  template <class T>
  T energy(T xi, T sigma) const { return force(xi, sigma) * xi / (delta() + 1.0); }
  double stiffness(double xi) const {  // k Delta xi^(Delta - 1), also at contact
    if (xi == 0.0) return delta() > 1.0 ? 0.0 : (two_delta == 2 ? k : INFINITY);
    return delta() * force(xi, 1.0) / xi;
  }
  double reference_stiffness() const { return stiffness(reference_overlap(delta())); }
  static double soft_start_overlap() { return kSoftStartOverlap; }
};

// The n of Delta = n/2 when Delta is such a value (up to n = 16), else 0.
inline int half_integer_delta(double delta) {
  const double n = 2.0 * delta;
  return n >= 1.0 && n <= 16.0 && n == std::floor(n) ? static_cast<int>(n) : 0;
}

// Repulsive Lennard-Jones, Eqs. (general:force) and (repLJ), cut at sigma_ij
// where it vanishes: F = 12 eps / sigma [ (sigma/r)^13 - (sigma/r)^7 ].
// Its potential is U = eps [ (sigma/r)^12 - 2 (sigma/r)^6 + 1 ], U(sigma) = 0.
struct RepulsiveLJ {
  static constexpr std::string_view name = "lj";
  double epsilon = 1.0;
  template <class T>
  T force(T xi, T sigma) const {
    const T s = sigma / (sigma - xi);
    const T s6 = s * s * s * s * s * s;
    return 12.0 * epsilon / sigma * (s6 * s6 * s - s6 * s);
  }
  template <class T>
  T energy(T xi, T sigma) const {
    const T s = sigma / (sigma - xi);
    const T s6 = s * s * s * s * s * s;
    return epsilon * (s6 * s6 - 2.0 * s6 + 1.0);
  }
  // At contact: dF/dxi = F'(sigma) expansion coefficient = 72 eps / sigma^2,
  // which is why Delta = 1 for this law (text after Eq. (repLJ)).
  double stiffness_at_contact(double sigma) const { return 72.0 * epsilon / (sigma * sigma); }
  double reference_stiffness() const { return stiffness_at_contact(1.0); }
  // The LJ force grows as (sigma/r)^13: the soft start leaves it far less overlap.
  static double soft_start_overlap() { return 0.02; }
};

// --- dissipative parts ---------------------------------------------------

// f_vis = -eta v_n, Eq. (dis:lin).
struct LinearDashpot {
  static constexpr std::string_view name = "linear";
  double eta = 1.0;
  template <class T>
  T force(T /*xi*/, T v_n) const { return -eta * v_n; }
  double reference_damping() const { return eta; }
};

// f_vis = -eta sqrt(xi) v_n, Eq. (dis:her).
struct HertzDashpot {
  static constexpr std::string_view name = "hertz";
  double eta = 1.0;
  template <class T>
  T force(T xi, T v_n) const {
    using std::sqrt;
    return -eta * sqrt(xi) * v_n;
  }
  double reference_damping() const { return eta * std::sqrt(kReferenceOverlap); }
};

// No dissipation: used by the energy-minimising soft start.
struct NoDashpot {
  static constexpr std::string_view name = "none";
  template <class T>
  T force(T /*xi*/, T /*v_n*/) const { return T(0.0); }
  double reference_damping() const { return 0.0; }
};

// A contact law: an elastic part and a dissipative part acting along the
// normal only (frictionless grains).
template <class Elastic, class Dashpot>
struct Contact {
  using elastic_type = Elastic;
  Elastic elastic;
  Dashpot dashpot;
  // For the number types both parts take (the general power law's pow() takes
  // only double), so that SimdLaw (simd_pair_loop.h) asks the parts.
  template <class T>
    requires requires(const Elastic& e, const Dashpot& d, T a) {
      e.force(a, a);
      d.force(a, a);
    }
  ContactForceOf<T> operator()(T xi, T sigma, T v_n) const {
    return {elastic.force(xi, sigma), dashpot.force(xi, v_n)};
  }
  template <class T>
    requires requires(const Elastic& e, T a) { e.energy(a, a); }
  T energy(T xi, T sigma) const { return elastic.energy(xi, sigma); }
};

// --- runtime description, validated at the edge --------------------------

enum class ElasticLaw { power, lj };
enum class Damping { linear, hertz };

struct LawParams {
  ElasticLaw law = ElasticLaw::power;
  double delta = 1.0;    // Delta of Eq. (elastic:force)
  Damping damping = Damping::linear;
  double k = 1.0;        // spring constant (power law)
  double eta = 1.0;      // viscous constant of Eqs. (dis:lin), (dis:her)
  double epsilon = 1.0;  // LJ energy (lj law)
};

// The names scenes, the command line and point files use.
inline std::string to_string(ElasticLaw law) { return law == ElasticLaw::lj ? "lj" : "power"; }
inline std::string to_string(Damping damping) { return damping == Damping::hertz ? "hertz" : "linear"; }
// The inverse of to_string; nothing for an unknown name.
inline std::optional<ElasticLaw> parse_law(const std::string& name) {
  if (name == "power") return ElasticLaw::power;
  if (name == "lj") return ElasticLaw::lj;
  return std::nullopt;
}
inline std::optional<Damping> parse_damping(const std::string& name) {
  if (name == "linear") return Damping::linear;
  if (name == "hertz") return Damping::hertz;
  return std::nullopt;
}

// Calls f(elastic) with the concrete elastic law the parameters name: the
// fast twins of PowerLaw where Delta allows one.
template <class F>
decltype(auto) with_elastic_law(const LawParams& p, F&& f) {
  if (p.law == ElasticLaw::lj) return f(RepulsiveLJ{p.epsilon});
  if (p.delta == 1.0) return f(LinearSpring{p.k});
  if (p.delta == 1.5) return f(HertzSpring{p.k});
  if (const int n = half_integer_delta(p.delta)) return f(HalfIntegerPowerLaw{p.k, n});
  return f(PowerLaw{p.k, p.delta});
}

// Calls f(dashpot) with the concrete dissipative law the parameters name.
// The paper uses Eq. (dis:lin) with the LJ law (Fig. S_LJ); hertz damping is
// also allowed with it.
template <class F>
decltype(auto) with_dashpot(const LawParams& p, F&& f) {
  if (p.damping == Damping::hertz) return f(HertzDashpot{p.eta});
  return f(LinearDashpot{p.eta});
}

// Calls f(contact) with the concrete contact law the parameters name, elastic
// part then dissipative part, so that the pair loop is compiled once per law
// and never branches on it.
template <class F>
decltype(auto) with_contact_law(const LawParams& p, F&& f) {
  return with_elastic_law(p, [&](auto elastic) -> decltype(auto) {
    return with_dashpot(p, [&](auto dashpot) -> decltype(auto) {
      return f(Contact<decltype(elastic), decltype(dashpot)>{elastic, dashpot});
    });
  });
}

}  // namespace jamscale
