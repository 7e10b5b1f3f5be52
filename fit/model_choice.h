// The uncertainty of the model choice itself: the fit picks one master curve
// (a number of knots, with or without the correction to scaling) by AICc
// among candidates that often score within a few units of each other, and
// which of two nearly equal optima it ends in can hang on round-off. A
// parameter's error bar from the chosen model alone then says nothing about
// what the other, almost as good, models give.
//
// The remedy is multimodel inference (Burnham and Anderson, "Model Selection
// and Multimodel Inference", 2nd ed., 2002): each candidate i gets its
// Akaike weight
//   w_i = exp(-Delta_i / 2) / sum_j exp(-Delta_j / 2),
//   Delta_i = QAICc_i - min_j QAICc_j,
//   QAICc = chi2 / c_hat + 2 K + 2 K (K + 1) / (n - K - 1)      (their Ch. 2),
// where c_hat is the overdispersion: residuals larger than their error bars
// make chi2 differences, and so AICc differences, larger than they mean.
// They estimate it from the global model, chi2/dof of the most general one,
// and count it as a parameter (K = k + 1 where c_hat > 1). Here the most
// general candidate (28 knots and the correction) can have a handful of
// degrees of freedom, so c_hat = max(1, the smallest chi2/dof of the
// candidates): the candidate that fits best per degree of freedom stands in
// for the global model (and a smaller c_hat gives sharper weights, not an
// inflated spread). A parameter's model-choice variance is
// the weighted spread of its values about the chosen model's,
//   var_model = sum_i w_i (theta_i - theta_chosen)^2,
// the between-model part of their unconditional variance (their Ch. 4,
// about the chosen value instead of the averaged one: never smaller).
#pragma once

#include <algorithm>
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

inline double qaicc(double chi2, double k, std::size_t n, double c_hat) {
  const double nd = static_cast<double>(n);
  if (c_hat > 1) k += 1;  // c_hat is estimated too
  return nd - k - 1 > 0 ? chi2 / c_hat + 2 * k + 2 * k * (k + 1) / (nd - k - 1) : INFINITY;
}

// c_hat = max(1, min_i chi2_i / (n - k_i)) over the candidates with degrees
// of freedom left.
inline double overdispersion(const std::vector<ScoredModel>& models, std::size_t n) {
  double best = INFINITY;
  for (const auto& m : models) {
    const double dof = static_cast<double>(n) - m.k;
    if (dof > 0 && std::isfinite(m.chi2)) best = std::min(best, m.chi2 / dof);
  }
  return std::isfinite(best) ? std::max(1.0, best) : 1.0;
}

// The Akaike weights of the candidates (zero for one with no finite QAICc).
inline std::vector<double> akaike_weights(const std::vector<ScoredModel>& models, std::size_t n, double c_hat) {
  std::vector<double> q(models.size()), w(models.size(), 0.0);
  double q_min = INFINITY;
  for (std::size_t i = 0; i < models.size(); ++i) {
    q[i] = qaicc(models[i].chi2, models[i].k, n, c_hat);
    if (q[i] < q_min) q_min = q[i];
  }
  if (!std::isfinite(q_min)) return w;
  double sum = 0;
  for (std::size_t i = 0; i < models.size(); ++i)
    if (std::isfinite(q[i])) sum += w[i] = std::exp(-0.5 * (q[i] - q_min));
  for (double& x : w) x /= sum;
  return w;
}

// Per slot, sum_i w_i (theta_i - chosen)^2. A slot marked corrected_only
// (the correction's amplitude and exponent) means something only in the
// candidates with the correction: its spread is over those, their weights
// renormalised; it is zero when the chosen model has no correction.
inline std::vector<double> model_choice_variance(const std::vector<ScoredModel>& models,
                                                 const std::vector<double>& chosen, bool chosen_corrected,
                                                 const std::vector<bool>& corrected_only, std::size_t n,
                                                 double c_hat) {
  const std::vector<double> w = akaike_weights(models, n, c_hat);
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
