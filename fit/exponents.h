// The critical exponents of the paper, by observable, in its names.
#pragma once

#include <optional>
#include <string>

namespace jamscale {

enum class Observable { T, S, P, omega };

std::optional<Observable> parse_observable(const std::string& s);
std::string to_string(Observable o);

// Names of (a, b) in X = A |Phi|^a F(r gdot / |Phi|^(a/b)), Eqs. (T:scale)-(w:scale).
struct ExponentNames {
  const char* phi;    // x_phi, y_phi, yp_phi, z_phi
  const char* gamma;  // x_gamma, y_gamma, yp_gamma, z_gamma
};
ExponentNames exponent_names(Observable o);

struct ExponentPair {
  double a, b;
};

// Mean-field exponents, Eq. (exponents), for contact exponent Delta.
ExponentPair mean_field(Observable o, double delta);

// Hatano's values, Eqs. (exponents_Hatano_L) (Delta = 1) and
// (exponents_Hatano_H) (Delta = 3/2); none for omega or other Delta.
std::optional<ExponentPair> hatano(Observable o, double delta);

// The asymptotic behaviour the scaling functions must have (Eqs.
// (unjammed:scaling), (jammed:scaling), (critical:scaling)): X ~ gdot^c_jam
// in the jammed zero-shear limit and X ~ gdot^c_unj in the unjammed one.
struct Asymptotes {
  double c_jammed;    // 0 for S, P, omega (yield values); 1 for T
  double c_unjammed;  // 2 for T, S, P (Bagnold); 1 for omega
};
Asymptotes asymptotes(Observable o);

}  // namespace jamscale
