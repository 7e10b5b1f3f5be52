// Size distributions of the paper's Sec. III A and the packing fraction.
#pragma once

#include <cassert>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace jamscale {

enum class Dispersion { poly, bi, mono };

inline std::string to_string(Dispersion d) {
  switch (d) {
    case Dispersion::poly: return "poly";
    case Dispersion::bi: return "bi";
    case Dispersion::mono: return "mono";
  }
  return "?";
}

inline std::optional<Dispersion> parse_dispersion(const std::string& name) {
  if (name == "poly") return Dispersion::poly;
  if (name == "bi") return Dispersion::bi;
  if (name == "mono") return Dispersion::mono;
  return std::nullopt;
}

// Diameters in units of sigma_0: poly 0.7, 0.8, 0.9, 1.0; bi 5/7 and 1; mono 1.
inline const std::vector<double>& species_diameters(Dispersion d) {
  static const std::vector<double> poly{0.7, 0.8, 0.9, 1.0};
  static const std::vector<double> bi{5.0 / 7.0, 1.0};
  static const std::vector<double> mono{1.0};
  switch (d) {
    case Dispersion::poly: return poly;
    case Dispersion::bi: return bi;
    case Dispersion::mono: return mono;
  }
  return mono;
}

// Volume of a D-ball of diameter sigma: pi^(D/2) / Gamma(D/2 + 1) (sigma/2)^D.
inline double ball_volume(int dim, double sigma) {
  const double r = 0.5 * sigma;
  return std::pow(M_PI, 0.5 * dim) / std::tgamma(0.5 * dim + 1.0) * std::pow(r, dim);
}

// N diameters, N / (number of species) of each, in species order.
// Precondition: n is divisible by the number of species (checked at the edge).
inline std::vector<double> make_diameters(Dispersion d, int n) {
  const auto& species = species_diameters(d);
  const int per = n / static_cast<int>(species.size());
  assert(per * static_cast<int>(species.size()) == n);
  std::vector<double> sigma;
  sigma.reserve(n);
  for (double s : species) sigma.insert(sigma.end(), per, s);
  return sigma;
}

// Side of the cubic box that holds the grains at packing fraction phi
// (phi = sum of D-ball volumes / box volume).
inline double box_side(int dim, const std::vector<double>& diameters, double phi) {
  double v = 0.0;
  for (double s : diameters) v += ball_volume(dim, s);
  return std::pow(v / phi, 1.0 / dim);
}

}  // namespace jamscale
