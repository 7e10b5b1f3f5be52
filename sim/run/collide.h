// Head-on collision of two equal grains: the restitution coefficient the
// integrator realises for a contact law.
#pragma once

#include "contact.h"

namespace jamscale {

struct CollisionParams {
  LawParams law;
  double dt = 0.2;
  double v0 = 0.1;   // approach speed (relative normal velocity before contact)
  int phases = 32;   // contact onsets spread over one time step
};

struct CollisionResult {
  double e_measured = 0;   // mean over onset phases
  double e_min = 0, e_max = 0;  // spread over onset phases (the dt artefact)
  double e_analytic = 0;   // exp(-pi gamma / omega) for the linear model; NaN otherwise
  bool analytic_known = false;
  double contact_steps = 0;  // mean steps in contact
};

// Analytic restitution of the linear spring-dashpot (Delta = 1, Eq. (dis:lin))
// for reduced mass m/2: gamma = eta / m, omega = sqrt(2 k / m - gamma^2),
// e = exp(-pi gamma / omega) (0 when overdamped).
double restitution_linear(double k, double eta, double mass = 1.0);

CollisionResult collide(const CollisionParams& p);

}  // namespace jamscale
