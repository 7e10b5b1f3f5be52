// The cross-observable check of a joint fit on phi_J (collapse.h,
// PhiJConsistency): chi2 of the single fits' phi_J about their weighted
// mean, Birge ratio, and the joint error widened to include the tension.
#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "collapse.h"

namespace jamscale {

PhiJConsistency include_tension(FitResult& joint, const std::vector<PhiJConsistency::Single>& single) {
  PhiJConsistency c;
  c.single = single;
  c.err_before = joint.phi_J.err;
  double w_sum = 0, wx = 0;
  int m = 0;
  for (const auto& s : single) {
    if (!s.identifiable || !(s.err > 0)) continue;
    const double w = 1.0 / (s.err * s.err);
    w_sum += w;
    wx += w * s.phi_J;
    ++m;
  }
  if (joint.phi_J.fixed) return c;  // nothing to check against
  if (m < 2) {
    joint.notes.push_back("phi_J of the observables not cross-checked: fewer than two single fits determine it");
    return c;
  }
  c.checked = true;
  c.weighted_mean = wx / w_sum;
  c.weighted_err = 1.0 / std::sqrt(w_sum);
  double far = 0;
  for (const auto& s : single) {
    if (!s.identifiable || !(s.err > 0)) continue;
    c.chi2 += std::pow((s.phi_J - c.weighted_mean) / s.err, 2);
    far = std::max(far, std::abs(s.phi_J - joint.phi_J.value));
  }
  c.dof = m - 1;
  c.birge = std::sqrt(c.chi2 / c.dof);
  c.p_value = gsl_cdf_chisq_Q(c.chi2, c.dof);
  c.tension = c.p_value < 0.01;
  for (std::size_t a = 0; a < single.size(); ++a)
    for (std::size_t b = a + 1; b < single.size(); ++b) {
      const auto &x = single[a], &y = single[b];
      if (!x.identifiable || !y.identifiable || !(x.err > 0) || !(y.err > 0)) continue;
      const double z = std::abs(x.phi_J - y.phi_J) / std::hypot(x.err, y.err);
      if (z > c.max_pair_z) c.max_pair_z = z, c.max_pair = to_string(x.observable) + "-" + to_string(y.observable);
    }
  // Two observables more than 2 combined errors apart: the joint +- covers
  // each, tension or not (a chi2 over three observables can pass while two
  // of them disagree).
  const bool apart = c.max_pair_z > 2;
  char buf[320];
  if (!joint.phi_J.identifiable) {
    // Nothing to widen, but the disagreement is still said: a joint fit that
    // cannot determine phi_J may be failing because the observables differ.
    std::snprintf(buf, sizeof buf,
                  "the observables %s on phi_J: chi2 = %.3g for %d dof (p = %.2g) about their weighted mean %.6g (the "
                  "joint phi_J is not identifiable)",
                  c.tension ? "disagree" : "agree", c.chi2, c.dof, c.p_value, c.weighted_mean);
    joint.notes.push_back(buf);
    return c;
  }
  FitParam& p = joint.phi_J;
  const double widened = std::max({p.err, p.err * c.birge, c.tension || apart ? far : 0.0});
  p.err_tension = std::sqrt(std::max(0.0, widened * widened - p.err * p.err));
  c.widened = true;
  p.err = widened;
  if (c.tension)
    std::snprintf(buf, sizeof buf,
                  "the observables disagree on phi_J: chi2 = %.3g for %d dof (p = %.2g, Birge ratio %.3g) about "
                  "their weighted mean %.6g; the joint error bar includes the tension (%.2g, was %.2g)",
                  c.chi2, c.dof, c.p_value, c.birge, c.weighted_mean, p.err, c.err_before);
  else if (apart)
    std::snprintf(buf, sizeof buf,
                  "the observables agree on phi_J as a whole (chi2 = %.3g for %d dof, p = %.2g, about their weighted "
                  "mean %.6g), but %s are %.2g combined standard errors apart: the joint error bar covers each (%.2g, "
                  "was %.2g)",
                  c.chi2, c.dof, c.p_value, c.weighted_mean, c.max_pair.c_str(), c.max_pair_z, p.err, c.err_before);
  else
    std::snprintf(buf, sizeof buf,
                  "the observables agree on phi_J: chi2 = %.3g for %d dof (p = %.2g) about their weighted mean %.6g",
                  c.chi2, c.dof, c.p_value, c.weighted_mean);
  joint.notes.push_back(buf);
  return c;
}

}  // namespace jamscale
