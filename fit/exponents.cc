#include "exponents.h"

#include <cmath>

namespace jamscale {

std::optional<Observable> parse_observable(const std::string& s) {
  if (s == "T") return Observable::T;
  if (s == "S") return Observable::S;
  if (s == "P") return Observable::P;
  if (s == "omega") return Observable::omega;
  return std::nullopt;
}

std::string to_string(Observable o) {
  switch (o) {
    case Observable::T: return "T";
    case Observable::S: return "S";
    case Observable::P: return "P";
    case Observable::omega: return "omega";
  }
  return "?";
}

ExponentNames exponent_names(Observable o) {
  switch (o) {
    case Observable::T: return {"x_phi", "x_gamma"};
    case Observable::S: return {"y_phi", "y_gamma"};
    case Observable::P: return {"yp_phi", "yp_gamma"};
    case Observable::omega: return {"z_phi", "z_gamma"};
  }
  return {"?", "?"};
}

ExponentPair mean_field(Observable o, double d) {
  switch (o) {
    case Observable::T: return {2.0 + d, (2.0 * d + 4.0) / (d + 4.0)};
    case Observable::S: return {d, 2.0 * d / (d + 4.0)};
    case Observable::P: return {d, 2.0 * d / (d + 4.0)};
    case Observable::omega: return {d / 2.0, d / (d + 4.0)};
  }
  return {NAN, NAN};
}

std::optional<ExponentPair> hatano(Observable o, double d) {
  const bool lin = std::abs(d - 1.0) < 1e-12, hertz = std::abs(d - 1.5) < 1e-12;
  if (!lin && !hertz) return std::nullopt;
  switch (o) {
    case Observable::T: return lin ? ExponentPair{2.5, 1.3} : ExponentPair{3.2, 1.3};
    case Observable::S: return lin ? ExponentPair{1.2, 0.63} : ExponentPair{1.8, 0.75};
    case Observable::P: return lin ? ExponentPair{1.2, 0.57} : ExponentPair{1.8, 0.72};
    case Observable::omega: return std::nullopt;
  }
  return std::nullopt;
}

Asymptotes asymptotes(Observable o) {
  switch (o) {
    case Observable::T: return {1.0, 2.0};
    case Observable::S: return {0.0, 2.0};
    case Observable::P: return {0.0, 2.0};
    case Observable::omega: return {0.0, 1.0};
  }
  return {0.0, 2.0};
}

}  // namespace jamscale
