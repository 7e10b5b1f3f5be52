// The laws' names, as scenes, the command line and point files spell them.
#include "contact.h"

namespace jamscale {

std::string to_string(ElasticLaw law) { return law == ElasticLaw::lj ? "lj" : "power"; }
std::string to_string(Damping damping) { return damping == Damping::hertz ? "hertz" : "linear"; }
std::optional<ElasticLaw> parse_law(const std::string& name) {
  if (name == "power") return ElasticLaw::power;
  if (name == "lj") return ElasticLaw::lj;
  return std::nullopt;
}
std::optional<Damping> parse_damping(const std::string& name) {
  if (name == "linear") return Damping::linear;
  if (name == "hertz") return Damping::hertz;
  return std::nullopt;
}

}  // namespace jamscale
