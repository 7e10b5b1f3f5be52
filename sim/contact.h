// Contact laws as small value types. A law maps the overlap
// xi = sigma_ij - r_ij >= 0 of a pair and its normal relative velocity
// v_n = (v_i - v_j) . r_ij / r_ij to the normal force magnitudes; a positive
// force pushes the pair apart. One generic pair loop (pair_loop.h) applies it.
#pragma once

#include <cmath>
#include <optional>
#include <string>

namespace jamscale {

struct ContactForce {
  double elastic;  // f_el
  double viscous;  // f_vis
  double total() const { return elastic + viscous; }
};

// --- elastic parts -------------------------------------------------------

// f_el = k xi^Delta, Eq. (elastic:force), for any Delta > 0.
struct PowerLaw {
  double k = 1.0;
  double delta = 1.0;
  double force(double xi, double /*sigma*/) const { return k * std::pow(xi, delta); }
  double energy(double xi, double /*sigma*/) const {
    return k * std::pow(xi, delta + 1.0) / (delta + 1.0);
  }
  // d f_el / d xi, the contact stiffness.
  double stiffness(double xi) const { return k * delta * std::pow(xi, delta - 1.0); }
};

// Delta = 1 of Eq. (elastic:force) without pow(); the fast twin of PowerLaw.
struct LinearSpring {
  double k = 1.0;
  double force(double xi, double /*sigma*/) const { return k * xi; }
  double energy(double xi, double /*sigma*/) const { return 0.5 * k * xi * xi; }
  double stiffness(double /*xi*/) const { return k; }
};

// Delta = 3/2 of Eq. (elastic:force) (Hertz) with one sqrt instead of pow();
// the fast twin of PowerLaw for Delta = 3/2.
struct HertzSpring {
  double k = 1.0;
  double force(double xi, double /*sigma*/) const { return k * xi * std::sqrt(xi); }
  double energy(double xi, double /*sigma*/) const { return 0.4 * k * xi * xi * std::sqrt(xi); }
  double stiffness(double xi) const { return 1.5 * k * std::sqrt(xi); }
};

// Delta = n/2 of Eq. (elastic:force) for any whole n (the paper's 0.5, 2 and
// 2.5 among them) with products and at most one sqrt instead of pow(), which
// made those runs 2.3-2.8 times slower (docs/benchmarks.md). The fast twin of PowerLaw;
// two_delta is constant during a run, so its loop and test cost no
// mispredictions.
struct HalfIntegerPowerLaw {
  double k = 1.0;
  int two_delta = 2;
  double delta() const { return 0.5 * two_delta; }
  double force(double xi, double /*sigma*/) const {
    double f = k;
    for (int i = 0; i < two_delta / 2; ++i) f *= xi;
    if (two_delta % 2) f *= std::sqrt(xi);
    return f;
  }
  double energy(double xi, double sigma) const { return force(xi, sigma) * xi / (delta() + 1.0); }
  double stiffness(double xi) const {  // k Delta xi^(Delta - 1), also at contact
    if (xi == 0.0) return delta() > 1.0 ? 0.0 : (two_delta == 2 ? k : INFINITY);
    return delta() * force(xi, 1.0) / xi;
  }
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
  double epsilon = 1.0;
  double force(double xi, double sigma) const {
    const double s = sigma / (sigma - xi);
    const double s6 = s * s * s * s * s * s;
    return 12.0 * epsilon / sigma * (s6 * s6 * s - s6 * s);
  }
  double energy(double xi, double sigma) const {
    const double s = sigma / (sigma - xi);
    const double s6 = s * s * s * s * s * s;
    return epsilon * (s6 * s6 - 2.0 * s6 + 1.0);
  }
  // At contact: dF/dxi = F'(sigma) expansion coefficient = 72 eps / sigma^2,
  // which is why Delta = 1 for this law (text after Eq. (repLJ)).
  double stiffness_at_contact(double sigma) const { return 72.0 * epsilon / (sigma * sigma); }
};

// --- dissipative parts ---------------------------------------------------

// f_vis = -eta v_n, Eq. (dis:lin).
struct LinearDashpot {
  double eta = 1.0;
  double force(double /*xi*/, double v_n) const { return -eta * v_n; }
};

// f_vis = -eta sqrt(xi) v_n, Eq. (dis:her).
struct HertzDashpot {
  double eta = 1.0;
  double force(double xi, double v_n) const { return -eta * std::sqrt(xi) * v_n; }
};

// No dissipation: used by the energy-minimising soft start.
struct NoDashpot {
  double force(double /*xi*/, double /*v_n*/) const { return 0.0; }
};

// A contact law: an elastic part and a dissipative part acting along the
// normal only (frictionless grains).
template <class Elastic, class Dashpot>
struct Contact {
  using elastic_type = Elastic;
  Elastic elastic;
  Dashpot dashpot;
  ContactForce operator()(double xi, double sigma, double v_n) const {
    return {elastic.force(xi, sigma), dashpot.force(xi, v_n)};
  }
  double energy(double xi, double sigma) const { return elastic.energy(xi, sigma); }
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

std::string to_string(ElasticLaw law);
std::string to_string(Damping damping);
// The inverse of to_string; nothing for an unknown name.
std::optional<ElasticLaw> parse_law(const std::string& name);
std::optional<Damping> parse_damping(const std::string& name);

// Calls f(contact) with the concrete contact law type the parameters name, so
// that the pair loop is compiled once per law and never branches on it.
template <class F>
decltype(auto) with_contact_law(const LawParams& p, F&& f) {
  if (p.law == ElasticLaw::lj) {
    // The paper uses Eq. (dis:lin) with the LJ law (Fig. S_LJ); hertz damping
    // is also allowed.
    if (p.damping == Damping::hertz)
      return f(Contact<RepulsiveLJ, HertzDashpot>{{p.epsilon}, {p.eta}});
    return f(Contact<RepulsiveLJ, LinearDashpot>{{p.epsilon}, {p.eta}});
  }
  if (p.delta == 1.0) {
    if (p.damping == Damping::hertz)
      return f(Contact<LinearSpring, HertzDashpot>{{p.k}, {p.eta}});
    return f(Contact<LinearSpring, LinearDashpot>{{p.k}, {p.eta}});
  }
  if (p.delta == 1.5) {
    if (p.damping == Damping::hertz)
      return f(Contact<HertzSpring, HertzDashpot>{{p.k}, {p.eta}});
    return f(Contact<HertzSpring, LinearDashpot>{{p.k}, {p.eta}});
  }
  if (const int n = half_integer_delta(p.delta)) {
    if (p.damping == Damping::hertz)
      return f(Contact<HalfIntegerPowerLaw, HertzDashpot>{{p.k, n}, {p.eta}});
    return f(Contact<HalfIntegerPowerLaw, LinearDashpot>{{p.k, n}, {p.eta}});
  }
  if (p.damping == Damping::hertz)
    return f(Contact<PowerLaw, HertzDashpot>{{p.k, p.delta}, {p.eta}});
  return f(Contact<PowerLaw, LinearDashpot>{{p.k, p.delta}, {p.eta}});
}

}  // namespace jamscale
