// The uncertainty of the model choice itself: the fit picks one master curve
// (a number of knots, with or without the correction to scaling) by AICc
// among candidates that often score within a few units of each other, and
// which of two nearly equal optima it ends in can hang on round-off. A
// parameter's error bar from the chosen model alone then says nothing about
// what the other, almost as good, models give.
//
// The remedy is multimodel inference (Burnham and Anderson, "Model Selection
// and Multimodel Inference", 2nd ed., 2002, Ch. 2 and 4): each candidate i
// gets its Akaike weight
//   w_i = exp(-Delta_i / 2) / sum_j exp(-Delta_j / 2),
//   Delta_i = AICc_i - min_j AICc_j,
//   AICc = chi2 + 2 k + 2 k (k + 1) / (n - k - 1),
// the criterion the fit chooses by. A parameter's model-choice variance is
// the weighted spread of its values about the chosen model's,
//   var_model = sum_i w_i (theta_i - theta_chosen)^2,
// the between-model part of their unconditional variance (about the chosen
// value instead of the averaged one: never smaller).
//
// Why not their QAICc (chi2 / c_hat in place of chi2, c_hat the
// overdispersion, here chi2/dof = 3 to 5): the weights must rank the
// candidates as the choice does. With c_hat from the fits' chi2/dof, the
// model the AICc chooses got a weight near zero on the decisive table (its
// extra parameters no longer paid for themselves), and the spread then
// measured the distance to another model's fit, not the choice's
// uncertainty. Choosing by QAICc as well is a different, more conservative
// model choice (docs/fitting.md says what it would change).
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace jamscale {

// One candidate of the model choice: its parameter values (the fit's headline
// slots), chi2, number of free parameters k, and whether it has the
// correction to scaling.
struct ScoredModel {
  std::vector<double> values;
  double chi2 = INFINITY;
  double k = 0;
  bool corrected = false;
};

inline double aicc(double chi2, double k, std::size_t n) {
  const double nd = static_cast<double>(n);
  return nd - k - 1 > 0 ? chi2 + 2 * k + 2 * k * (k + 1) / (nd - k - 1) : INFINITY;
}

// The Akaike weights of the candidates (zero for one with no finite AICc).
inline std::vector<double> akaike_weights(const std::vector<ScoredModel>& models, std::size_t n) {
  std::vector<double> a(models.size()), w(models.size(), 0.0);
  double a_min = INFINITY;
  for (std::size_t i = 0; i < models.size(); ++i) {
    a[i] = aicc(models[i].chi2, models[i].k, n);
    if (a[i] < a_min) a_min = a[i];
  }
  if (!std::isfinite(a_min)) return w;
  double sum = 0;
  for (std::size_t i = 0; i < models.size(); ++i)
    if (std::isfinite(a[i])) sum += w[i] = std::exp(-0.5 * (a[i] - a_min));
  for (double& x : w) x /= sum;
  return w;
}

// Per slot, sum_i w_i (theta_i - chosen)^2. A slot marked corrected_only
// (the correction's amplitude and exponent) means something only in the
// candidates with the correction: its spread is over those, their weights
// renormalised; it is zero when the chosen model has no correction.
inline std::vector<double> model_choice_variance(const std::vector<ScoredModel>& models,
                                                 const std::vector<double>& chosen, bool chosen_corrected,
                                                 const std::vector<bool>& corrected_only, std::size_t n) {
  const std::vector<double> w = akaike_weights(models, n);
  std::vector<double> var(chosen.size(), 0.0);
  for (std::size_t s = 0; s < chosen.size(); ++s) {
    const bool restricted = s < corrected_only.size() && corrected_only[s];
    if (restricted && !chosen_corrected) continue;
    double sum = 0, sum_w = 0;
    for (std::size_t i = 0; i < models.size(); ++i) {
      if (w[i] == 0 || (restricted && !models[i].corrected) || s >= models[i].values.size()) continue;
      const double d = models[i].values[s] - chosen[s];
      if (!std::isfinite(d)) continue;
      sum += w[i] * d * d;
      sum_w += w[i];
    }
    var[s] = sum_w > 0 ? sum / sum_w : 0.0;
  }
  return var;
}

}  // namespace jamscale
