#pragma once

#include <stdexcept>

namespace jamscale {

// A run that went wrong: a NaN, an overlap beyond the smaller diameter, or a
// grain jumping a quarter diameter per step. The message names the step.
struct BlowUp : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace jamscale
