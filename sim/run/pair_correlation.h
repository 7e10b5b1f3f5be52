// The isotropic pair correlation function g(r), Eq. (barg:def),
//   g(r) = < (1/N) sum_i sum_{j != i} delta(r - r_ij) > / (S_D r^(D-1) n),
// accumulated over configurations, and what the paper derives from it: the
// structure factor S(k) (the Hankel transform below it), the first peak g0 and its
// half-height width h0, Z from Eq. (Z:eq) and the pressure from Eq. (P:eq).
//
// Histogram in bins of width dr from r_min (default 0) to r_max, each bin
// normalised by its exact shell volume S_D (r_hi^D - r_lo^D) / D. Error bars: the histograms of
// consecutive chunks of configurations are kept, and each bin's mean gets the
// blocking error of its chunk series (statistics.h), as every other average
// in jamscale does. Memory stays bounded for fine bins and long runs: when
// max_chunks chunks are complete, neighbours are added in pairs and the chunk
// length doubles (one blocking step, which the error analysis would do anyway).
#pragma once

#include <cmath>
#include <stdexcept>
#include <vector>

#include "box.h"
#include "neighbour_list.h"
#include "particles.h"
#include "statistics.h"

namespace jamscale {

// Surface area of the unit sphere in D dimensions, S_D = 2 pi^(D/2) / Gamma(D/2).
inline double unit_sphere_surface(int D) { return 2.0 * std::pow(M_PI, 0.5 * D) / std::tgamma(0.5 * D); }

struct PairCorrelationResult {
  std::vector<double> r;        // bin centres
  std::vector<Estimate> g;      // g(r) with one standard error
  double dr = 0, r_max = 0;
  double r_min = 0;             // first bin's lower edge; pairs closer are not counted
  double number_density = 0;    // n = N / V
  int dim = 0;
  long configurations = 0;
};

// What a checkpoint keeps of a g(r) accumulator (PairCorrelation<D>::state()).
struct PairCorrelationState {
  std::vector<double> chunks;  // complete chunks, bin-major within each
  std::vector<double> current;
  long in_current = 0, configurations = 0;
  double n = 0, density = 0;
  long chunk = 0;  // configurations per chunk now
};

template <int D>
class PairCorrelation {
 public:
  // r_max must leave the minimum image unique: r_max < L/2 - sigma_max
  // (checked when the first configuration is added).
  // What a checkpoint keeps of the accumulator.
  using State = PairCorrelationState;
  State state() const {
    State s{{}, current_, in_current_, configurations_, n_, density_, chunk_};
    for (const auto& c : chunks_) s.chunks.insert(s.chunks.end(), c.begin(), c.end());
    return s;
  }
  void restore(const State& s) {
    if (s.current.size() != bins_ || s.chunks.size() % bins_ != 0)
      throw std::invalid_argument("pair correlation: checkpoint has other bins");
    chunks_.clear();
    for (std::size_t c = 0; c < s.chunks.size() / bins_; ++c)
      chunks_.emplace_back(s.chunks.begin() + c * bins_, s.chunks.begin() + (c + 1) * bins_);
    if (s.chunk < 1 || s.in_current >= s.chunk) throw std::invalid_argument("pair correlation: checkpoint has a bad chunk length");
    current_ = s.current;
    chunk_ = s.chunk;
    in_current_ = s.in_current;
    configurations_ = s.configurations;
    n_ = s.n;
    density_ = s.density;
  }

  // r_min > 0 keeps only the bins from r_min on: the first peak of a
  // monodisperse system at bins far finer than the overlaps (g0 of grazing
  // contacts) without r_max / dr bins of empty core. Z and P from g(r) then
  // assume no pair closer than r_min; S(k) needs r_min = 0.
  PairCorrelation(double r_max, double dr, long chunk = 10, std::size_t max_chunks = 64, double r_min = 0.0)
      : r_min_(r_min), r_max_(r_max), dr_(dr), chunk_(chunk), max_chunks_(max_chunks) {
    if (!(dr > 0.0) || !(r_min >= 0.0) || !(r_max > r_min + dr) || chunk < 1 || max_chunks < 8 || max_chunks % 2)
      throw std::invalid_argument("pair correlation: bad bins");
    bins_ = static_cast<std::size_t>(std::ceil((r_max - r_min) / dr - 1e-9));
    current_.assign(bins_, 0.0);
  }

  // Adds one configuration (positions need not be wrapped).
  void add(const Particles<D>& p, const LeesEdwardsBox<D>& box) {
    const double sigma_max = *std::max_element(p.sigma.begin(), p.sigma.end());
    for (int d = 0; d < D; ++d)
      if (!(r_max_ < 0.5 * box.length(d) - sigma_max))
        throw std::invalid_argument("pair correlation: r_max must be below half the box side minus sigma_max");
    Particles<D> q = p;  // the cell builder wants wrapped positions
    for (std::size_t i = 0; i < q.size(); ++i) {
      Vec<D> r = q.position(i);
      double vx = 0.0;
      box.wrap(r, vx);
      q.set_position(i, r);
    }
    // Every pair within r_max is listed: sigma_ij + skin >= sigma_min + skin =
    // r_max. (A skin of r_max, as before, listed pairs out to sigma_ij + r_max
    // and cost 1.5 (2D) to 1.8 (3D) times as much at r_max = 4.)
    const double sigma_min = *std::min_element(p.sigma.begin(), p.sigma.end());
    const NeighbourList nl = build_cell_list(q, box, std::max(0.0, r_max_ - sigma_min));
    nl.for_each_pair([&](std::uint32_t i, std::uint32_t j) {
      const auto s = box.separation(q.position(i), q.position(j));
      double r2 = 0.0;
      for (int d = 0; d < D; ++d) r2 += s.dr[d] * s.dr[d];
      const double r = std::sqrt(r2);
      if (r < r_max_ && r >= r_min_)  // (i, j) and (j, i)
        current_[std::min(bins_ - 1, static_cast<std::size_t>((r - r_min_) / dr_))] += 2.0;
    });
    n_ = static_cast<double>(q.size());
    density_ = n_ / box.volume();
    ++in_current_;
    ++configurations_;
    if (in_current_ == chunk_) {
      chunks_.push_back(current_);
      if (chunks_.size() == max_chunks_) {  // pairs of chunks into one, twice as long
        for (std::size_t c = 0; c < max_chunks_ / 2; ++c) {
          chunks_[c] = chunks_[2 * c];
          for (std::size_t b = 0; b < bins_; ++b) chunks_[c][b] += chunks_[2 * c + 1][b];
        }
        chunks_.resize(max_chunks_ / 2);
        chunk_ *= 2;
      }
      current_.assign(bins_, 0.0);
      in_current_ = 0;
    }
  }

  long configurations() const { return configurations_; }
  std::size_t complete_chunks() const { return chunks_.size(); }

  // g(r) from the complete chunks (a partial last chunk is left out so that
  // every chunk weighs the same).
  PairCorrelationResult result() const {
    if (chunks_.empty()) throw std::logic_error("pair correlation: fewer configurations than one chunk");
    PairCorrelationResult res;
    res.dr = dr_;
    res.r_max = r_max_;
    res.r_min = r_min_;
    res.dim = D;
    res.number_density = density_;
    res.configurations = static_cast<long>(chunks_.size()) * chunk_;
    const double SD = unit_sphere_surface(D);
    std::vector<double> series(chunks_.size());
    for (std::size_t b = 0; b < bins_; ++b) {
      const double lo = r_min_ + b * dr_, hi = std::min(r_max_, r_min_ + (b + 1) * dr_);
      const double shell = SD * (std::pow(hi, D) - std::pow(lo, D)) / D;
      const double norm = 1.0 / (static_cast<double>(chunk_) * n_ * density_ * shell);
      for (std::size_t c = 0; c < chunks_.size(); ++c) series[c] = chunks_[c][b] * norm;
      res.r.push_back(0.5 * (lo + hi));
      res.g.push_back(blocking_mean(series));
    }
    return res;
  }

 private:
  double r_min_, r_max_, dr_;
  long chunk_;
  std::size_t max_chunks_;
  std::size_t bins_ = 0;
  std::vector<double> current_;
  std::vector<std::vector<double>> chunks_;
  long in_current_ = 0, configurations_ = 0;
  double n_ = 0, density_ = 0;
};

// Whether the histogram may have missed pairs below r_min: r_min > 0 and
// pairs in the first bin (overlaps beyond sigma_0 - r_min). The first peak
// is unknown then, and Z and P from g(r) are low.
inline bool misses_pairs_below_r_min(const PairCorrelationResult& g) {
  return g.r_min > 0.0 && !g.g.empty() && g.g[0].value > 0.0;
}

// The first peak: its height g0 (the largest bin) and h0, the width of the
// region around it where g exceeds g0 / 2 (edges by linear interpolation).
// Errors: g0's is its bin's; h0's propagates the errors of the bins either
// side of each half-height crossing (and of g0 / 2) through the linear
// interpolation, delta r = sigma(g - g0/2) / |dg/dr|, the two edges
// independent. Note that g0 depends on the bin width dr where the peak is
// sharper than a bin (jammed states): compare g0 at one dr. With r_min > 0
// and pairs in the first bin the peak may extend below r_min: every field is
// NaN then (not a number that looks measured).
struct FirstPeak {
  double r0 = 0, g0 = 0, h0 = 0;
  double g0_err = 0, h0_err = 0;
};
FirstPeak first_peak(const PairCorrelationResult& g);

// Z from Eq. (Z:eq) as S_D n int_0^sigma0 r^(D-1) g(r) dr, i.e. contacts per
// particle 2 N_c / N, our Z (the paper prints a factor 1/2 more, which counts
// each contact once). Exact when sigma0 is a bin edge.
double contact_number_from_g(const PairCorrelationResult& g, double sigma0);

// The elastic pressure from g(r), Eq. (P:eq), in its exact form
//   P_el = S_D n^2 / (2 D) int_0^sigma0 r^D f_el(sigma0 - r) g(r) dr
// (the paper writes it up to the factor 1/D) for f_el = k xi^Delta;
// bins evaluated at their centres.
double pressure_from_g(const PairCorrelationResult& g, double sigma0, double k, double delta);

// S(k) = 1 + (2 pi)^(D/2) n int_0^r_max r^(D-1) (g(r) - 1) J_{D/2-1}(kr) / (kr)^(D/2-1) dr,
// the Hankel transform below Eq. (barg:def) with g - 1 (the 1 gives only the
// forward delta at k = 0), Bessel functions from GSL, bins at their centres.
// Errors are propagated from the bins' as if the bins were independent. The
// transform is cut at r_max without a window, so it rings for k below about
// 2 pi / r_max in a dense system (it can even go negative there): choose
// r_max several correlation lengths long for small k. Needs r_min = 0
// (std::invalid_argument otherwise).
std::vector<Estimate> structure_factor(const PairCorrelationResult& g, const std::vector<double>& k);

}  // namespace jamscale
