// Neighbour search under Lees-Edwards shear.
//
// A half Verlet list: the pairs (i, j), j > i, whose separation was below
// sigma_ij + skin when the list was built. The fast
// builder bins particles into cells; its slow, obviously correct twin checks
// all N(N-1)/2 pairs. Both use the box's sheared minimum image.
//
// It keeps apart the pairs whose nearest image at the build was j itself
// (interior pairs, 97 % of them in 2D at N = 2000), in compressed rows, and
// those across a boundary, as a plain list of (i, j). The pair loop takes
// r_i - r_j of an interior pair as it stands, which is exact
// while the list is valid: positions are not wrapped between builds, an
// interior pair's y separation stays far below L_y / 2, so the moving offset
// never enters, and only one image of j can lie within sigma_ij + skin of i
// (every side exceeds 2 (sigma_max + skin)). Skipping the image arithmetic
// made the pair loop about a third faster, and a loop of their own for the
// boundary pairs a further fifth (docs/benchmarks.md). Boundary pairs get the
// full sheared minimum image at every step, so they never go stale because
// the offset moved.
#pragma once

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "box.h"
#include "particles.h"
#include "simd.h"
#include "state.h"

namespace jamscale {

struct NeighbourList {
  // Interior pairs of i: nbr[start[i] .. start[i+1]), ascending j.
  std::vector<std::uint32_t> start;
  std::vector<std::uint32_t> nbr;
  // Pairs across a boundary: (across_i[q], across_j[q]), ascending in (i, j).
  std::vector<std::uint32_t> across_i, across_j;
  // Ascending orders: the list does not depend on the cell layout.

  std::size_t pairs() const { return nbr.size() + across_i.size(); }
  std::size_t rows() const { return start.empty() ? 0 : start.size() - 1; }

  // The pairs across a boundary whose i lies in [i_begin, i_end): [q_begin, q_end).
  std::pair<std::size_t, std::size_t> across_of(std::size_t i_begin, std::size_t i_end) const {
    const auto lo = std::lower_bound(across_i.begin(), across_i.end(), i_begin);
    const auto hi = std::lower_bound(lo, across_i.end(), i_end);
    return {static_cast<std::size_t>(lo - across_i.begin()), static_cast<std::size_t>(hi - across_i.begin())};
  }
  // f(i, j) for every pair, interior and across.
  template <class F>
  void for_each_pair(F&& f) const {
    for (std::size_t i = 0; i < rows(); ++i)
      for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) f(static_cast<std::uint32_t>(i), nbr[k]);
    for (std::size_t q = 0; q < across_i.size(); ++q) f(across_i[q], across_j[q]);
  }

  // Appends the row of i, the next one, from its neighbours j, interior and
  // across a boundary (both reordered).
  void append_row(std::uint32_t i, std::uint32_t* interior, std::size_t n_interior, std::uint32_t* across,
                  std::size_t n_across) {
    std::sort(interior, interior + n_interior);
    std::sort(across, across + n_across);
    start.push_back(static_cast<std::uint32_t>(nbr.size()));
    nbr.insert(nbr.end(), interior, interior + n_interior);
    across_i.insert(across_i.end(), n_across, i);
    across_j.insert(across_j.end(), across, across + n_across);
  }
  void append_row(std::uint32_t i, std::vector<std::uint32_t>& interior, std::vector<std::uint32_t>& across) {
    append_row(i, interior.data(), interior.size(), across.data(), across.size());
  }
  // Closes the list after the last row.
  void finish() { start.push_back(static_cast<std::uint32_t>(nbr.size())); }
};

// The list of rows [0, n) made by make(lo, hi, part) on `threads` contiguous
// slices [lo, hi), each appending its rows (unfinished) to its own part, and
// joined in order: the same list for any number of threads.
template <class Make>
NeighbourList build_in_slices(std::size_t n, int threads, Make&& make) {
  const int T = std::max(1, threads);
  std::vector<NeighbourList> parts(T);
#pragma omp parallel for num_threads(T) schedule(static, 1) if (T > 1)
  for (int t = 0; t < T; ++t) make(n * t / T, n * (t + 1) / T, parts[t]);
  NeighbourList nl = std::move(parts[0]);
  for (int t = 1; t < T; ++t) {
    const auto offset = static_cast<std::uint32_t>(nl.nbr.size());
    for (const std::uint32_t s : parts[t].start) nl.start.push_back(s + offset);
    nl.nbr.insert(nl.nbr.end(), parts[t].nbr.begin(), parts[t].nbr.end());
    nl.across_i.insert(nl.across_i.end(), parts[t].across_i.begin(), parts[t].across_i.end());
    nl.across_j.insert(nl.across_j.end(), parts[t].across_j.begin(), parts[t].across_j.end());
  }
  nl.finish();
  return nl;
}

// Reference: every pair j > i within sigma_ij + skin, by brute force.
template <int D>
NeighbourList build_all_pairs(const Particles<D>& p, const LeesEdwardsBox<D>& box, double skin) {
  const std::size_t n = p.size();
  NeighbourList nl;
  std::vector<std::uint32_t> interior, across;
  for (std::size_t i = 0; i < n; ++i) {
    interior.clear();
    across.clear();
    for (std::size_t j = i + 1; j < n; ++j) {
      const auto s = box.separation(p.position(i), p.position(j));
      double r2 = 0.0;
      for (int d = 0; d < D; ++d) r2 += s.dr[d] * s.dr[d];
      const double rc = 0.5 * (p.sigma[i] + p.sigma[j]) + skin;
      if (r2 < rc * rc)
        (is_unfolded(s, p.position(i), p.position(j)) ? interior : across).push_back(static_cast<std::uint32_t>(j));
    }
    nl.append_row(static_cast<std::uint32_t>(i), interior, across);
  }
  nl.finish();
  return nl;
}

// Cells of side >= rc covering the primary box, numbered with x fastest.
template <int D>
struct CellGrid {
  std::array<int, D> nc;
  Vec<D> side;
  std::size_t ncells = 1;

  CellGrid(const LeesEdwardsBox<D>& box, double rc) {
    for (int d = 0; d < D; ++d) {
      nc[d] = std::max(1, static_cast<int>(std::floor(box.length(d) / rc)));
      side[d] = box.length(d) / nc[d];
      ncells *= nc[d];
    }
  }
  std::size_t flat(const std::array<int, D>& c) const {
    std::size_t k = 0;
    for (int d = D - 1; d >= 0; --d) k = k * nc[d] + c[d];
    return k;
  }
  std::uint32_t cell_of(const Particles<D>& p, std::size_t i) const {
    std::array<int, D> c;
    for (int d = 0; d < D; ++d) {
      // Clamped: round-off in wrapping can leave x a hair outside [0, L).
      const double cd = std::floor(p.x[d][i] / side[d]);
      c[d] = cd < 0.0 ? 0 : (cd >= nc[d] ? nc[d] - 1 : static_cast<int>(cd));
    }
    return static_cast<std::uint32_t>(flat(c));
  }
};

// Particles sorted by cell (counting sort, stable): cell_start[c] ..
// cell_start[c+1] index members of cell c.
struct CellSort {
  std::vector<std::uint32_t> cell_of, cell_start, members;
  // The same sort after Particles::permute(members): particle k is old
  // particle members[k], and every cell's members are now consecutive.
  CellSort after_permutation() const {
    CellSort s{std::vector<std::uint32_t>(members.size()), cell_start, std::vector<std::uint32_t>(members.size())};
    for (std::size_t k = 0; k < members.size(); ++k) {
      s.cell_of[k] = cell_of[members[k]];
      s.members[k] = static_cast<std::uint32_t>(k);
    }
    return s;
  }
};
template <int D>
CellSort sort_into_cells(const Particles<D>& p, const CellGrid<D>& g) {
  const std::size_t n = p.size();
  CellSort s;
  s.cell_of.resize(n);
  s.cell_start.assign(g.ncells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    s.cell_of[i] = g.cell_of(p, i);
    ++s.cell_start[s.cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < g.ncells; ++c) s.cell_start[c + 1] += s.cell_start[c];
  s.members.resize(n);
  std::vector<std::uint32_t> fill(s.cell_start.begin(), s.cell_start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) s.members[fill[s.cell_of[i]]++] = static_cast<std::uint32_t>(i);
  return s;
}


// The grid of the fast builder: cells of side >= sigma_max + skin.
template <int D>
CellGrid<D> list_grid(const Particles<D>& p, const LeesEdwardsBox<D>& box, double skin) {
  return CellGrid<D>(box, *std::max_element(p.sigma.begin(), p.sigma.end()) + skin);
}

// Fast builder on list_grid. Rows of cells that meet across the y boundary
// are shifted in x by the current offset. cells: the particles sorted into
// list_grid's cells, if the caller has them (VerletList::build does). The
// rows are searched on `threads` threads, with the same result.
// Precondition: positions wrapped into the primary box; every box side
// exceeds 2 (sigma_max + skin) (checked at the edge).
template <int D>
NeighbourList build_cell_list(const Particles<D>& p, const LeesEdwardsBox<D>& box, double skin,
                              const CellSort* sorted = nullptr, int threads = 1) {
  const std::size_t n = p.size();
  const CellGrid<D> grid = list_grid(p, box, skin);
  const auto& nc = grid.nc;
  const auto& cell_side = grid.side;
  const std::size_t ncells = grid.ncells;
  auto flat = [&](const std::array<int, D>& c) { return grid.flat(c); };
  auto wrap_index = [](int c, int m) { return ((c % m) + m) % m; };
  const CellSort own = sorted ? CellSort{} : sort_into_cells(p, grid);
  const CellSort& cells = sorted ? *sorted : own;
  const auto& cell_of = cells.cell_of;
  const auto& cell_start = cells.cell_start;
  const auto& members = cells.members;

  // Neighbour cells of every cell, deduplicated (small boxes wrap onto
  // themselves).
  std::vector<std::uint32_t> stencil_start(ncells + 1, 0);
  std::vector<std::uint32_t> stencil;
  std::vector<std::uint32_t> local;
  // Whether a cell's stencil reaches across a boundary. If not, and every
  // axis has 4 cells or more, any two of its grains are less than half a box
  // apart along every axis, so r_i - r_j is their separation as it stands.
  const bool roomy = *std::min_element(nc.begin(), nc.end()) >= 4;
  std::vector<char> folds(ncells, 1);
  for (std::size_t cflat = 0; cflat < ncells; ++cflat) {
    std::array<int, D> c;
    std::size_t rest = cflat;
    for (int d = 0; d < D; ++d) {
      c[d] = static_cast<int>(rest % nc[d]);
      rest /= nc[d];
    }
    local.clear();
    bool fold = !roomy;
    // Iterate over the cells of the other axes (y and beyond) in {-1,0,1}.
    std::array<int, D> o;
    o.fill(-1);
    while (true) {
      std::array<int, D> cc;
      for (int d = 1; d < D; ++d) fold |= c[d] + o[d] < 0 || c[d] + o[d] >= nc[d];
      int x_lo = c[0] - 1, x_hi = c[0] + 1;
      const int cy = c[1] + o[1];
      // A row across the y boundary is a row of the image one period down
      // (cy < 0) or up, displaced in x by the box's image shift: the cells
      // of the row itself under c[0] - 1 .. c[0] + 1 of the image.
      if (const int image_y = cy < 0 ? -1 : cy >= nc[1] ? 1 : 0) {
        const double shift = box.image_shift(image_y) / cell_side[0];
        x_lo = static_cast<int>(std::floor(c[0] - 1 - shift));
        x_hi = static_cast<int>(std::floor(c[0] + 2 - shift));
      }
      for (int d = 1; d < D; ++d) cc[d] = wrap_index(c[d] + o[d], nc[d]);
      fold |= x_lo < 0 || x_hi >= nc[0];
      for (int cx = x_lo; cx <= x_hi; ++cx) {
        cc[0] = wrap_index(cx, nc[0]);
        local.push_back(static_cast<std::uint32_t>(flat(cc)));
      }
      int d = 1;
      while (d < D && o[d] == 1) o[d++] = -1;
      if (d == D) break;
      ++o[d];
    }
    std::sort(local.begin(), local.end());
    local.erase(std::unique(local.begin(), local.end()), local.end());
    stencil.insert(stencil.end(), local.begin(), local.end());
    stencil_start[cflat + 1] = static_cast<std::uint32_t>(stencil.size());
    folds[cflat] = fold;
  }

  // Whether the grains are in cell order (particle m is member m, as after
  // the spatial sort of every production build): then every j > i lies in
  // i's own cell past i or in a cell numbered above i's, and the cells below
  // are skipped, about half of the stencil. The list is the same (those cells
  // hold only j < i); the build's share of a 3D run fell from 14 to 9 %
  // (docs/benchmarks.md, fourteenth session).
  bool in_cell_order = true;
  for (std::size_t m = 0; m < n; ++m) in_cell_order &= members[m] == m;
  // The first of each cell's stencil (ascending) at or above the cell itself.
  std::vector<std::uint32_t> stencil_from(ncells);
  for (std::size_t c = 0; c < ncells; ++c)
    stencil_from[c] = in_cell_order ? static_cast<std::uint32_t>(std::lower_bound(stencil.begin() + stencil_start[c],
                                                                                 stencil.begin() + stencil_start[c + 1], c) -
                                                                stencil.begin())
                                    : stencil_start[c];

  // The most grains in any cell's stencil: room enough for one row.
  std::size_t most = 0;
  for (std::size_t c = 0; c < ncells; ++c) {
    std::size_t in_reach = 0;
    for (std::uint32_t s = stencil_start[c]; s < stencil_start[c + 1]; ++s)
      in_reach += cell_start[stencil[s] + 1] - cell_start[stencil[s]];
    most = std::max(most, in_reach);
  }

  return build_in_slices(n, threads, [&](std::size_t lo, std::size_t hi, NeighbourList& nl) {
    nl.start.reserve(hi - lo);
    nl.nbr.reserve((hi - lo) * 4);
    // Every grain in reach is written and the ends move on only for the
    // neighbours past i: no branch to mispredict (a binary search for the
    // first member past i in each cell, and a push per neighbour, took half
    // of the build).
    std::vector<std::uint32_t> interior(most), across(most);
    for (std::size_t i = lo; i < hi; ++i) {
      const Vec<D> ri = p.position(i);
      const std::uint32_t ci = cell_of[i];
      const bool fold = folds[ci];
      std::size_t n_interior = 0, n_across = 0;
      for (std::uint32_t s = stencil_from[ci]; s < stencil_start[ci + 1]; ++s) {
        const std::uint32_t cj = stencil[s];
        const std::uint32_t m_from = in_cell_order && cj == ci ? static_cast<std::uint32_t>(i + 1) : cell_start[cj];
        for (std::uint32_t m = m_from; m < cell_start[cj + 1]; ++m) {
          const std::uint32_t j = members[m];
          const Vec<D> rj = p.position(j);
          PairSeparation<D> sep;
          if (fold) {
            sep = box.separation(ri, rj);
          } else {
            for (int d = 0; d < D; ++d) sep.dr[d] = ri[d] - rj[d];
          }
          double r2 = 0.0;
          for (int d = 0; d < D; ++d) r2 += sep.dr[d] * sep.dr[d];
          const double rcij = 0.5 * (p.sigma[i] + p.sigma[j]) + skin;
          const bool take = (j > i) & (r2 < rcij * rcij);
          const bool unfolded = !fold || is_unfolded(sep, ri, rj);
          interior[n_interior] = j;
          across[n_across] = j;
          n_interior += take & unfolded;
          n_across += take & !unfolded;
        }
      }
      nl.append_row(static_cast<std::uint32_t>(i), interior.data(), n_interior, across.data(), n_across);
    }
  });
}

// The pairs of `outer` within sigma_ij + skin at the particles' present
// positions, in the same order, each where it was (interior or across).
// Valid only while `outer` is: interior pairs take r_i - r_j as it stands.
template <int D>
NeighbourList filter_list(const NeighbourList& outer, const Particles<D>& p, const LeesEdwardsBox<D>& box,
                          double skin, int threads = 1) {
  const auto near = [&](std::uint32_t i, std::uint32_t j, const Vec<D>& dr) {
    double r2 = 0.0;
    for (int d = 0; d < D; ++d) r2 += dr[d] * dr[d];
    const double rc = 0.5 * (p.sigma[i] + p.sigma[j]) + skin;
    return r2 < rc * rc;
  };
  return build_in_slices(outer.rows(), threads, [&](std::size_t lo, std::size_t hi, NeighbourList& nl) {
    // Every pair is written and the end moves on only for the near ones: no
    // branch to mispredict for the fifth of the pairs dropped.
    nl.start.resize(hi - lo);
    nl.nbr.resize(outer.start[hi] - outer.start[lo]);
    std::uint32_t m = 0;
    for (std::size_t i = lo; i < hi; ++i) {
      nl.start[i - lo] = m;
      const Vec<D> ri = p.position(i);
      for (std::uint32_t k = outer.start[i]; k < outer.start[i + 1]; ++k) {
        const std::uint32_t j = outer.nbr[k];
        Vec<D> dr;
        for (int d = 0; d < D; ++d) dr[d] = ri[d] - p.x[d][j];
        nl.nbr[m] = j;
        m += near(static_cast<std::uint32_t>(i), j, dr);
      }
    }
    nl.nbr.resize(m);
    const auto [q_lo, q_hi] = outer.across_of(lo, hi);
    for (std::size_t q = q_lo; q < q_hi; ++q) {
      const std::uint32_t i = outer.across_i[q], j = outer.across_j[q];
      if (near(i, j, box.separation(p.position(i), p.position(j)).dr)) {
        nl.across_i.push_back(i);
        nl.across_j.push_back(j);
      }
    }
  });
}

// Keeps a cell-built Verlet list valid under shear. Between builds it tracks
// each particle's displacement relative to the affine flow,
//   u_i = r_i(t) - r_i(t0) - gdot (t - t0) y_i(t0) e_x,
// and the accumulated strain dgamma = gdot (t - t0). A pair that was farther
// than sigma_ij + skin apart can have come into contact only if
//   2 u_max + dgamma (sigma_max + 2 u_max) >= skin,
// because its separation changed by (u_i - u_j) + dgamma dy_ij(t0) e_x and
// |dy_ij(t0)| < sigma_max + 2 u_max for any pair now in contact. A list is
// renewed when that bound reaches its skin, never on a lab-frame criterion
// alone (which would fail for pairs far apart in y).
//
// Two levels. The outer list, with the user's skin, comes from the cells; the
// pair loop runs over an inner list with a thinner skin, the outer list's
// pairs still within sigma_ij + inner_skin, filtered again whenever the
// criterion with the inner skin says so. Fewer listed pairs out of contact
// made the pair loop about a tenth faster (docs/benchmarks.md). The inner list
// holds every pair in contact as long as the outer list held, at the inner
// filtering, every pair within sigma_ij + inner_skin: that is the criterion
// for the outer list with skin - inner_skin, checked at each filtering; when
// it fails, the cells are searched afresh. With inner_skin = skin the two
// levels are one list.
template <int D>
class VerletList {
 public:
  // What a checkpoint needs to continue bit for bit (state.h).
  using State = VerletListState<D>;

  explicit VerletList(double skin = 0.3) : VerletList(skin, skin) {}
  // threads: for the cell search and the filtering (the same lists).
  VerletList(double skin, double inner_skin, int threads = 1)
      : skin_(skin), inner_skin_(std::min(skin, inner_skin)), threads_(threads) {}

  double skin() const { return skin_; }
  double inner_skin() const { return inner_skin_; }
  // The inner list: what the pair loop runs over (the outer one itself when
  // the two levels are one).
  const NeighbourList& list() const { return two_level() ? list_ : outer_; }
  bool two_level() const { return inner_skin_ < skin_; }
  const NeighbourList& outer() const { return outer_; }
  long builds() const { return state_.builds; }
  long filterings() const { return filterings_; }
  // Counts the times list() was made anew (a filtering, a build, a restore):
  // what a consumer of the list compares to know it must take it again.
  long version() const { return version_; }
  const State& state() const { return state_; }

  // Wraps every particle into the primary box, optionally reorders the
  // particles in space, then builds both lists. box must be at time_now.
  void build(Particles<D>& p, const LeesEdwardsBox<D>& box, double time_now, bool sort = false) {
    const long n = static_cast<long>(p.size());
#pragma omp parallel for num_threads(threads_) schedule(static) if (threads_ > 1)
    for (long i = 0; i < n; ++i) {
      Vec<D> r = p.position(i);
      box.wrap(r, p.v[0][i]);
      p.set_position(i, r);
    }
    // Spatial sorting: permuting by the cell sort's members puts the
    // particles of a cell next to each other in memory, cells in row order,
    // so neighbours in space are neighbours in the arrays and the pair loop's
    // reads of x[j] hit the cache. The sort is then reused for the list.
    CellSort cells = sort_into_cells(p, list_grid(p, box, skin_));
    if (sort) {
      p.permute(cells.members, threads_);
      cells = cells.after_permutation();
    }
    outer_ = build_cell_list(p, box, skin_, &cells, threads_);
    for (int d = 0; d < D; ++d) state_.outer_x0[d] = p.x[d];
    state_.outer_time0 = time_now;
    sigma_max_ = *std::max_element(p.sigma.begin(), p.sigma.end());
    ++state_.builds;
    filter(p, box, time_now);
  }

  // Renews the inner list at the present positions: from the outer list if
  // that still holds every pair within sigma_ij + inner_skin, else from the
  // cells (build). box must be at time_now.
  void renew(Particles<D>& p, const LeesEdwardsBox<D>& box, double time_now, bool sort = false) {
    if (outer_.start.empty() || !two_level() || outer_displaced(p, box, time_now))
      build(p, box, time_now, sort);
    else
      filter(p, box, time_now);
  }

  // Rebuilds both lists exactly as they were at s.outer_time0 and s.time0
  // (the particles are already in the order of that build).
  // A state without outer_x0 (a checkpoint from before the two-level list)
  // had one list, built at x0 and time0: the cells are searched as then.
  void restore(const State& s, const Particles<D>& p, LeesEdwardsBox<D> box) {
    state_ = s;
    if (s.outer_x0[0].empty()) {
      state_.outer_x0 = s.x0;
      state_.outer_time0 = s.time0;
    }
    Particles<D> at = p;
    for (int d = 0; d < D; ++d) at.x[d] = state_.outer_x0[d];
    box.set_time(state_.outer_time0);
    outer_ = build_cell_list(at, box, skin_, nullptr, threads_);
    for (int d = 0; d < D; ++d) at.x[d] = s.x0[d];
    box.set_time(s.time0);
    make_inner(at, box);
    sigma_max_ = *std::max_element(p.sigma.begin(), p.sigma.end());
    ++version_;
  }

  // The shear strain since the last inner filtering, at time_now (the box's
  // own time may lag: the update asks for the next step's).
  double dgamma(const LeesEdwardsBox<D>& box, double time_now) const { return box.gdot() * (time_now - state_.time0); }

  // The criterion above as a bound on each |u_i|^2: a rebuild is due at
  // time_now once some |u_i|^2 >= the value returned (negative: whatever the
  // displacements). Solving 2 u + |dgamma| (sigma_max + 2 u) >= skin for u,
  // rounded down by a relative 1e-12 so that round-off can only rebuild early.
  double rebuild_u2(const LeesEdwardsBox<D>& box, double time_now) const {
    return bound_u2(inner_skin_, sigma_max_, dgamma(box, time_now));
  }

  // How many of the particles [lo, hi) have |u_i|^2 >= u2_rebuild, where
  //   u_i = r_i(t) - r_i(t0) - dgamma y_i(t0) e_x
  // is the displacement relative to the affine flow since the build. Plain
  // loops over the arrays, which GCC vectorises; u2 is scratch of p.size().
  long displaced(const Particles<D>& p, std::size_t lo, std::size_t hi, double dgamma, double u2_rebuild,
                 double* __restrict u2) const {
    return displaced_from(state_.x0, p, lo, hi, dgamma, u2_rebuild, u2);
  }

  bool needs_rebuild(const Particles<D>& p, const LeesEdwardsBox<D>& box, double time_now) const {
    if (list().start.empty()) return true;
    std::vector<double> u2(p.size());
    return displaced(p, 0, p.size(), dgamma(box, time_now), rebuild_u2(box, time_now), u2.data()) > 0;
  }

 private:
  // 2 u + |dgamma| (reach + 2 u) >= skin as a bound on |u_i|^2 (see
  // rebuild_u2); reach bounds |dy| of the pairs that must stay listed.
  static double bound_u2(double skin, double reach, double dgamma) {
    const double g = std::abs(dgamma);
    const double u = (skin - g * reach) / (2.0 * (1.0 + g));
    return u > 0.0 ? u * u * (1.0 - 1e-12) : -1.0;
  }

  // Whether the outer list may miss a pair now within sigma_ij + inner_skin:
  // the criterion with the outer skin less the inner one, and reach
  // sigma_max + inner_skin, as such a pair has |dy| < sigma_max + inner_skin.
  bool outer_displaced(const Particles<D>& p, const LeesEdwardsBox<D>& box, double time_now) const {
    const double g = box.gdot() * (time_now - state_.outer_time0);
    const double bound = bound_u2(skin_ - inner_skin_, sigma_max_ + inner_skin_, g);
    std::vector<double> u2(p.size());
    return displaced_from(state_.outer_x0, p, 0, p.size(), g, bound, u2.data()) > 0;
  }

  // The inner list from the outer one at p's positions (nothing to make for
  // one level: list() is then the outer list).
  void make_inner(const Particles<D>& p, const LeesEdwardsBox<D>& box) {
    if (two_level()) list_ = filter_list(outer_, p, box, inner_skin_, threads_);
  }

  void filter(const Particles<D>& p, const LeesEdwardsBox<D>& box, double time_now) {
    make_inner(p, box);
    for (int d = 0; d < D; ++d) state_.x0[d] = p.x[d];
    state_.time0 = time_now;
    ++filterings_;
    ++version_;
  }

  static long displaced_from(const std::array<std::vector<double>, D>& r0, const Particles<D>& p, std::size_t lo,
                             std::size_t hi, double dgamma, double u2_rebuild, double* __restrict u2) {
    {
      const double* __restrict x = p.x[0].data();
      const double* __restrict x0 = r0[0].data();
      const double* __restrict y0 = r0[1].data();
      for (std::size_t i = lo; i < hi; ++i) {
        const double ux = mul_add_scalar(-dgamma, y0[i], x[i] - x0[i]);
        u2[i] = ux * ux;
      }
    }
    for (int d = 1; d < D; ++d) {
      const double* __restrict x = p.x[d].data();
      const double* __restrict x0 = r0[d].data();
      for (std::size_t i = lo; i < hi; ++i) {
        const double ud = x[i] - x0[i];
        u2[i] = mul_add_scalar(ud, ud, u2[i]);
      }
    }
    long count = 0;
    for (std::size_t i = lo; i < hi; ++i) count += u2[i] >= u2_rebuild;
    return count;
  }

  double skin_, inner_skin_;
  int threads_ = 1;
  NeighbourList outer_, list_;
  State state_;
  long filterings_ = 0;
  long version_ = 0;
  double sigma_max_ = 1.0;
};

}  // namespace jamscale
