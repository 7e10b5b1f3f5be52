// Data collapse by Ceres: phi_J, exponents, amplitudes and master curves
// fitted jointly (Eqs. (T:scale)-(w:scale)), with error bars from the
// covariance, a parametric bootstrap and the spread over fitting windows.
#pragma once

#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "exponents.h"

namespace jamscale {

struct FitError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One observable on the (phi, gdot) grid; err is one standard error.
struct CollapseData {
  Observable observable = Observable::S;
  std::vector<double> phi, gdot, value, err;
  std::size_t size() const { return phi.size(); }
};

enum class FitMode { free, mean_field, hatano };

// The leading correction to scaling (master_curve.h, log_collapse_model):
// off; on; or automatic, kept where it lowers AICc by more than 2.
enum class Corrections { off, on, automatic };
std::string to_string(Corrections c);
std::string to_string(FitMode m);

struct FitSpec {
  FitMode mode = FitMode::free;
  double delta = 1.0;  // Delta of the contact law (mean-field and Hatano values)
  // Fixed values by name: "phi_J", the exponents' names ("y_phi", ...),
  // "A", "rate_scale" (in joint fits an exponent name names its observable).
  std::map<std::string, double> fixed;
  double gdot_min = 0.0, gdot_max = std::numeric_limits<double>::infinity();
  double dphi_max = std::numeric_limits<double>::infinity();  // |phi - phi_J| window
  int knots = 0;         // spline knots per master curve; 0: chosen by AICc among 5 to 28
  int bootstrap = 200;   // parametric bootstrap replicas (0: none)
  bool windows = true;   // systematic spread over fitting windows
  int threads = 1;
  unsigned seed = 1;
  // Joint fits: one ratio alpha = a/b for every observable, Eq. (alpha).
  bool shared_alpha = false;
  // Joint fits: fit each observable alone too and include their tension on
  // phi_J in the joint error bar (PhiJConsistency).
  bool consistency = true;
  Corrections corrections = Corrections::automatic;
  // With knots = 0: how many of the multi-start's next-best optima the knot
  // scan also starts from (each knot count keeps its best fit).
  int search = 2;
};

// Whether a rate lies in the spec's window [gdot_min, gdot_max], to a
// rounding: the fit, its window test and the local exponents all ask this.
inline bool in_gdot_window(double gdot, const FitSpec& spec) {
  return gdot >= spec.gdot_min * (1 - 1e-12) && gdot <= spec.gdot_max * (1 + 1e-12);
}

struct FitParam {
  std::string name;
  // err: the total, sqrt(stat^2 + err_sys^2 + err_model^2 + err_tension^2).
  double value = 0, err = 0, err_cov = 0, err_boot = 0, err_sys = 0;
  double err_model = 0;    // the spread over the candidate master curves, Akaike-weighted (model_choice.h)
  double err_tension = 0;  // joint phi_J: the disagreement of the observables (PhiJConsistency)
  double err_window = 0;   // the spread over the window test's windows, where beyond err (window_stability.h)
  bool fixed = false;
  bool identifiable = true;
};

struct CurveSample {  // the fitted master curve, for plots
  double u, log_H;
};

// The master curve's uncertainty at one point of the collapse plot: x =
// gdot / |Phi|^(a/b), and the 16th and 84th percentiles of X / |Phi|^a over
// the bootstrap replicas, each curve in its own replica's exponents (the
// correction to scaling left out, as in the plot).
struct BandPoint {
  double x, lo, hi;
};

struct ObservableFit {
  Observable observable;
  std::vector<FitParam> params;  // a, b (paper names), A, rate_scale; with a correction, its amplitude "correction"
  std::vector<double> knots, spline;  // master-curve spline
  // The band of each branch over the data's range of x (empty without a bootstrap).
  std::vector<BandPoint> band_jammed, band_unjammed;
  double chi2 = 0;
  std::size_t n_points = 0;
  std::vector<double> residuals;  // normalised, per used point
  std::vector<std::size_t> used;   // indices into the data
};

struct FitResult;

// Whether the observables of a joint fit agree on phi_J. Each is fitted
// alone; their phi_J scatter about the weighted mean with
//   chi2 = sum_o (phi_J,o - mean)^2 / err_o^2,  m - 1 degrees of freedom,
// and Birge ratio R = sqrt(chi2 / (m - 1)) (1 when they agree within their
// errors). The joint phi_J's error then includes the tension: the total
// becomes err R where R > 1 (Birge's scaling: the errors were R times too
// small if the observables share phi_J) and, where they disagree (p < 0.01),
// at least the largest distance from the joint phi_J to an observable's own,
// so that the +- covers every one of them.
struct PhiJConsistency {
  struct Single {
    Observable observable;
    double phi_J = 0, err = 0;
    bool identifiable = true;
    std::string failure;  // why the single fit failed, if it did
  };
  std::vector<Single> single;
  double weighted_mean = 0, weighted_err = 0;
  double chi2 = 0, birge = 1, p_value = 1;
  int dof = 0;
  bool checked = false;       // at least two observables' phi_J were determined
  bool tension = false;       // p_value < 0.01
  bool widened = false;       // the joint error bar was widened for it (not where the joint phi_J is undetermined)
  double err_before = 0;      // the joint phi_J's error before the tension
  // The two observables farthest apart, in combined standard errors; beyond 2
  // the joint error bar covers each observable's phi_J even when chi2 does not
  // call it a tension.
  double max_pair_z = 0;
  std::string max_pair;       // "T-S"
};

// The check above from the single fits; widens joint.phi_J in place.
PhiJConsistency include_tension(FitResult& joint, const std::vector<PhiJConsistency::Single>& single);

struct FitResult {
  FitMode mode;
  FitParam phi_J;
  std::optional<FitParam> alpha;  // with FitSpec::shared_alpha
  // With a correction to scaling: its exponent w (shared by the observables).
  std::optional<FitParam> correction_exponent;
  // AICc without and with the correction (NAN where it was not tried).
  double aicc_without_correction = std::numeric_limits<double>::quiet_NaN();
  double aicc_with_correction = std::numeric_limits<double>::quiet_NaN();
  std::vector<ObservableFit> fits;
  double chi2 = 0, chi2_per_dof = 0, aic = 0;
  std::size_t n_points = 0, n_params = 0;
  bool identifiable = true;
  bool converged = true;
  std::vector<std::string> notes;
  int knots = 0;  // spline knots per master curve used
  // With FitSpec::knots = 0: each candidate number of knots tried, with the
  // AICc of its fit without and with the correction to scaling (NaN where
  // the correction was off or its fit did not converge). With it: the
  // smallest of the count's screens and full refits; only the three best
  // screens get a full refit, so for the others it is a screen's (one solve,
  // an upper bound of the refit's) (fitting.md).
  struct KnotCandidate {
    int knots = 0;
    double aicc = NAN;
    double aicc_corrected = NAN;
  };
  std::vector<KnotCandidate> knot_scan;
  std::optional<PhiJConsistency> consistency;  // joint fits (FitSpec::consistency)
  const FitParam* find(const std::string& name) const;  // "phi_J", "y_gamma", ...
};

// Fits one observable, or several jointly sharing phi_J. Throws FitError
// for data that cannot be fitted at all (too few points, no points in the
// window); reports parameters the data do not determine as not identifiable.
FitResult fit_collapse(const std::vector<CollapseData>& data, const FitSpec& spec);

// ln X of the fitted model at (phi, gdot) for observable fit k.
double model_log_value(const FitResult& r, std::size_t k, double phi, double gdot);

// Two-point local exponents, Eqs. (eq20)-(eq21): at the table's phi nearest
// phi_J, d ln X / d ln gdot over the paper's six gdot pairs (those present;
// fewer than two: the table's neighbouring rates instead); mean and twice
// the standard deviation, as the paper plots them. A spread needs two
// values: from one pair, two_sd is twice its error propagated from the two
// points' error bars (two_sd_propagated).
struct LocalExponent {
  double phi = 0;
  std::vector<std::pair<double, double>> pairs;  // (gdot1, gdot2)
  std::vector<double> values;
  std::vector<double> errors;  // one standard error of each value, from the two points' error bars
  double mean = 0, two_sd = 0;
  bool two_sd_propagated = false;
};
LocalExponent local_exponent(const CollapseData& d, double phi_J);

// Free exponents as a function of the upper gdot limit (Sec. V (i)); windows
// with fewer than two points per fitted parameter are left out.
struct WindowPoint {
  double gdot_max;
  FitResult fit;
};
std::vector<WindowPoint> window_scan(const CollapseData& d, const FitSpec& spec);

}  // namespace jamscale
