// Figs. gr_all, sk_all and gr_ga: g(r) and S(k) of a scan's points (those
// with g(r), i.e. scenes with [structure]), as an Analysis for the report.
#pragma once

#include <string>

#include "analysis.h"
#include "scene.h"

namespace jamscale::cli {

// g(r) at phi nearest phi_J for every gdot (Fig. gr_ga); g(r) and S(k) at
// the phi nearest phi_J - 0.01, phi_J and phi_J + 0.01 for the largest and
// the smallest gdot (Figs. gr_all, sk_all); Z from g(r), Eq. (Z:eq), against
// the counted Z for every point.
Analysis structure_analysis(const std::string& dir, const Scene& scene, double phi_J);

}  // namespace jamscale::cli
