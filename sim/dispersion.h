// Size distributions of the paper's Sec. III A and the packing fraction.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace jamscale {

enum class Dispersion { poly, bi, mono };

std::string to_string(Dispersion d);
std::optional<Dispersion> parse_dispersion(const std::string& name);

// Diameters in units of sigma_0: poly 0.7, 0.8, 0.9, 1.0; bi 5/7 and 1; mono 1.
const std::vector<double>& species_diameters(Dispersion d);

// Volume of a D-ball of diameter sigma: pi^(D/2) / Gamma(D/2 + 1) (sigma/2)^D.
double ball_volume(int dim, double sigma);

// N diameters, N / (number of species) of each, in species order.
// Precondition: n is divisible by the number of species (checked at the edge).
std::vector<double> make_diameters(Dispersion d, int n);

// Side of the cubic box that holds the grains at packing fraction phi
// (phi = sum of D-ball volumes / box volume).
double box_side(int dim, const std::vector<double>& diameters, double phi);

}  // namespace jamscale
