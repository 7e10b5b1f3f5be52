// The vector pair kernel: the fast twin of the one generic pair loop
// (pair_loop.h), held to it by tests/simd_pair_loop_test.cc.
//
// Why it is faster (docs/benchmarks.md, twelfth session). On this project's
// Zen 3 host the scalar loop spends about 70 % of its time in the divider
// (one sqrt and one divide per contact, 13 cycles a contact) and most of the
// rest in adding the force on j into f[j] through memory: every such
// read-modify-write may alias a store still in flight, and the core waits.
// So the kernel works in two passes:
//   1. four listed pairs at a time, in 256-bit registers: r_i - r_j and
//      v_i - v_j from one record per grain (x, v, padding: one or two loads
//      and a 4 x 4 transpose for four pairs), the sheared minimum image for
//      the pairs across a boundary (kept apart, as in the scalar loop), the
//      law (contact.h, the same code as the scalar loop's, on Simd4), and F/r
//      (r_i - r_j) stored per pair, zero out of contact (one 256-bit sqrt or
//      divide costs what a scalar one does, so the divider's work per pair
//      falls to a quarter, though the fifth of the listed pairs out of
//      contact now pay it too); the next block's sqrt and divide are issued
//      before this block's law (software pipelining), so the divider is
//      never idle waiting for the scheduler to drain;
//   2. for each grain, the sum of its pairs' entries, + for the pairs it owns
//      and - for those where it is j: a gather of one 16- or 32-byte slot
//      per entry, the force stored once (in 3D per grain, in 2D as vectors
//      of four grains), and no read-modify-write of f at all. In 2D pass 1
//      stores each pair's opposite too, and a grain's row adds them all; in
//      3D a row adds the pairs the grain is the i of and subtracts those it
//      is the j of, from the pairs' own slots (kSub: half the stores, and
//      half the slots to read).
//      Each grain's row has a fixed width of kWidth entries (padded with a
//      zero slot, the rare entries past their part added after), so the loop has no
//      exit that depends on the grain: a trip count that changed from grain
//      to grain likely mispredicted about once a grain and threw the loads
//      in flight away (fixed rows took pass 2 from 25 to 18-20 % of a step;
//      docs/benchmarks.md, thirteenth session). In 2D four grains at a
//      time, so that their forces come out as vectors, and in a plain step
//      their kick and drift follow at once (advance(), kFusedUpdate).
// The sums run in another order than the scalar loop's, so forces and
// measured sums agree with it to round-off, not to the bit; a plain and a
// measuring step share pass 1's arithmetic, so a measurement moves the grains
// exactly as a plain step does (tests/cadence_test.cc).
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <omp.h>
#include <cstdint>
#include <optional>
#include <type_traits>
#include <vector>

#include "box.h"
#include "kick_drift.h"
#include "neighbour_list.h"
#include "pair_loop.h"
#include "particles.h"
#include "simd.h"

namespace jamscale {
JAMSCALE_SIMD_NAMESPACE_BEGIN

// Whether the kernel serves a law: every law whose code takes Simd4, that is
// all but the general power law's pow() (contact.h).
template <class Law>
concept SimdLaw = requires(const Law& law, Simd4 x) {
  law(x, x, x);
  law.energy(x, x);
};

// The contact sums of a measuring step, lane by lane, in pass 1 of the
// kernel below (nothing to sum without Measure).
template <int D, bool Measure>
struct SimdContactSums {};

template <int D>
struct SimdContactSums<D, true> {
  Simd4 virial[D * D], virial_elastic[D * D], energy = Simd4(0.0), worst = Simd4(0.0), worst_k = Simd4(-1.0);
  long contacts = 0;
  SimdContactSums() {
    for (int a = 0; a < D * D; ++a) virial[a] = virial_elastic[a] = Simd4(0.0);
  }
  // The four pairs from k on: their separations dr, forces fd (zero out of
  // contact), elastic F/r (zero out of contact), energies and overlap ratios.
  void add(std::size_t k, Mask4 touch, const Simd4* dr, const Simd4* fd, Simd4 fel_over_r, Simd4 u, Simd4 ratio) {
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) {
        virial[a * D + b] = mul_add(dr[a], fd[b], virial[a * D + b]);
        virial_elastic[a * D + b] = mul_add(dr[a], fel_over_r * dr[b], virial_elastic[a * D + b]);
      }
    energy = energy + select_or_zero(touch, u);
    contacts += std::popcount(static_cast<unsigned>(touch.bits()));
    ratio = select_or_zero(touch, ratio);
    const Mask4 worse = ratio > worst;
    worst = select(worse, ratio, worst);
    worst_k = select(worse, Simd4(static_cast<double>(k)) + Simd4(0.0, 1.0, 2.0, 3.0), worst_k);
  }
  void add_to(ContactSums<D>& sums, const std::vector<std::uint32_t>& pi, const std::vector<std::uint32_t>& pj) const {
    ContactSums<D> mine;
    for (int a = 0; a < D * D; ++a) {
      mine.virial[a] = sum_lanes(virial[a]);
      mine.virial_elastic[a] = sum_lanes(virial_elastic[a]);
    }
    mine.potential_energy = sum_lanes(energy);
    mine.contacts = contacts;
    // The first pair with the worst ratio, as the scalar loop keeps it (to
    // the ulp by which xi (1 / sigma_min) may differ from xi / sigma_min):
    // the lanes' worst, the lowest k on a tie, then merge()'s rule against
    // the sums so far (interior pairs before those across a boundary).
    double best_k = -1.0;
    for (int l = 0; l < 4; ++l) {
      const double w = lane(worst, l), wk = lane(worst_k, l);
      if (w > mine.worst_overlap_ratio || (w == mine.worst_overlap_ratio && best_k >= 0.0 && wk < best_k)) {
        mine.worst_overlap_ratio = w;
        best_k = wk;
      }
    }
    if (best_k >= 0.0) {
      mine.worst_i = pi[static_cast<std::size_t>(best_k)];
      mine.worst_j = pj[static_cast<std::size_t>(best_k)];
    }
    merge(sums, mine);
  }

};

template <int D>
class SimdPairLoop {
 public:
  // The entries in a row of pass 2 (below): the 2D bench case has 4.7 per
  // grain on average, 5 and 7 were slower than 6; the 3D one 8 (11 chosen
  // among 6 to 15; docs/benchmarks.md, thirteenth session).
  static constexpr std::uint32_t kWidth = D == 2 ? 6 : 11;
  // How a row is split: its first kAdd entries are added, the other kSub
  // subtracted. In 2D all are added (kSub = 0): pass 1 stores each pair's
  // opposite as well, in a slot of its own, and the entries of the pairs a
  // grain is the j of point there. In 3D a grain's row holds kAdd entries of
  // the pairs it is the i of, then kSub of those it is the j of, all pointing
  // at the pairs' own slots: one slot per pair, half the stores of pass 1 and
  // half the memory that pass 2 reads (in the 3D bench case q_ is 256 KB
  // now, 512 KB with opposites: it competes less with the records and rows
  // for the L2 cache). That took the 3D case from 19.1-19.6 to 17.3-18.3 ns per
  // particle-step (6 + 5 and 5 + 5 alike); 2D rows of 3 + 3 were slower, 8.0
  // and 8.3 against 6.9 (docs/benchmarks.md, sixteenth session).
  static constexpr std::uint32_t kSub = D == 2 ? 0 : kWidth / 2;
  static constexpr std::uint32_t kAdd = kWidth - kSub;
  static constexpr bool kOpposites = kSub == 0;

  // Whether pass 2 sums four grains at a time (for every step) and a plain
  // step's kick and drift follow in it (advance()): in 2D, where that took
  // the bench case from 10.3 to 9.8-10.0 ns per particle-step. In 3D, work
  // added to pass 2 (the update, or four grains' sums and a transpose to
  // give their forces as vectors) made it slower, likely by leaving fewer
  // grains' loads in flight: with opposite slots, 14 % more time in pass 2
  // and the update together, 28.5 against 26.6 ns in all (docs/benchmarks.md,
  // fifteenth session); with one slot per pair, 27.4-28.1 against 26.2-26.4
  // (sixteenth session).
  static constexpr bool kFusedUpdate = D == 2;

  // Takes the pairs of nl for the particles of p (their order and
  // diameters): call again whenever the list is made anew.
  void prepare(const NeighbourList& nl, const Particles<D>& p) {
    n_ = p.size();
    const std::size_t m_in = nl.nbr.size(), m_across = nl.across_i.size();
    interior_ = round_up(m_in);
    padded_ = interior_ + round_up(m_across);
    pi_.resize(padded_);
    pj_.resize(padded_);
    sij_.resize(padded_);
    inv_smin_.resize(padded_);
    inv_sigma_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) inv_sigma_[i] = 1.0 / p.sigma[i];  // a divide per grain, not per pair
    // Raw pointers here and below: the rare push_back of place() would
    // otherwise make the compiler load the members and the list's arrays
    // again at every entry.
    std::uint32_t* const pi = pi_.data();
    std::uint32_t* const pj = pj_.data();
    double* const sij = sij_.data();
    double* const inv_smin = inv_smin_.data();
    const double* const sigma = p.sigma.data();
    const double* const inv_sigma = inv_sigma_.data();
    const auto set = [&](std::size_t k, std::uint32_t i, std::uint32_t j) {
      pi[k] = i;
      pj[k] = j;
      sij[k] = 0.5 * (sigma[i] + sigma[j]);
      inv_smin[k] = std::max(inv_sigma[i], inv_sigma[j]);
    };
    // Padding pairs (0, 0) have sigma_ij = 0: never in contact, so F/r = 0.
    const auto pad = [&](std::size_t from, std::size_t to) {
      for (std::size_t k = from; k < to; ++k) {
        pi[k] = pj[k] = 0;
        sij[k] = 0.0;
        inv_smin[k] = 1.0;
      }
    };
    const std::size_t zero_slot = (kOpposites ? 2 : 1) * padded_;  // after every pair's slot (and opposite)
    assert((zero_slot + 1) * kSlot <= UINT32_MAX);  // every entry, the zero slot's too, fits at()
    // Each grain's entries, in pass 2's rows of kWidth (padded with the zero
    // slot after all the others; the entries past the row apart, in
    // extra_): where in q_ its terms are (entry / kSlot: the slot). The
    // added part (kAdd) first holds the pairs the grain owns (F/r dr at slot
    // k: its interior row, contiguous), then those across a boundary where it
    // is i (slot interior_ + q). Those where it is j, in the order of k, then
    // of q: with kOpposites, added too, after them (-F/r dr at slot
    // padded_ + k, padded_ + interior_ + q); else in the subtracted part
    // (kSub), pointing at the pair's own slot k or interior_ + q.
    // next_[g], next_sub_[g]: the place of g's next entry in each part.
    row_.assign(n_ * kWidth, at(zero_slot));
    extra_.clear();
    next_.assign(n_, 0);
    next_sub_.assign(n_, 0);
    std::uint32_t* const row = row_.data();
    std::uint32_t* const next = next_.data();
    std::uint32_t* const next_sub = next_sub_.data();
    // Entry m of g's added part (Sub = false) or subtracted part, or past it.
    const auto place_in = [&]<bool Sub>(std::uint32_t g, std::uint32_t m, std::uint32_t entry) {
      if (m < (Sub ? kSub : kAdd)) [[likely]]
        row[std::size_t{g} * kWidth + (Sub ? kAdd : 0) + m] = entry;
      else
        extra_.push_back({g, entry, Sub});
    };
    const auto place = [&](std::uint32_t g, std::uint32_t m, std::uint32_t entry) {
      place_in.template operator()<false>(g, m, entry);
    };
    // A pair's term where grain j is its j.
    const auto place_j = [&](std::uint32_t j, std::size_t slot) {
      if constexpr (kOpposites)
        place(j, next[j]++, at(padded_ + slot));
      else
        place_in.template operator()<true>(j, next_sub[j]++, at(slot));
    };
    // One pass over the interior rows: each pair's terms, and its entry
    // among those of the grain that owns it; then one read-modify-write of
    // next_ per further entry. On the bench case's interior pairs
    // (bench/pair_loop_bench, simd_prepare) a pass that counted ranks first,
    // then placed them, took 42 us a call (21 ns a grain), this 34, and with
    // the raw pointers 29 to 31 (docs/benchmarks.md, fourteenth session): at
    // gdot = 1e-4 a call comes about every 30 steps.
    const std::uint32_t* const start = nl.start.data();
    const std::uint32_t* const nbr = nl.nbr.data();
    for (std::uint32_t g = 0; g < nl.rows(); ++g) {
      const std::uint32_t k_lo = start[g], k_hi = start[g + 1];
      next[g] = k_hi - k_lo;
      for (std::uint32_t k = k_lo; k < k_hi; ++k) {
        set(k, g, nbr[k]);
        place(g, k - k_lo, at(k));
      }
    }
    pad(m_in, interior_);
    for (std::size_t q = 0; q < m_across; ++q) set(interior_ + q, nl.across_i[q], nl.across_j[q]);
    pad(interior_ + m_across, padded_);
    if constexpr (!kOpposites)  // the added part: the pairs across where the grain is i
      for (std::size_t q = 0; q < m_across; ++q) place(nl.across_i[q], next[nl.across_i[q]]++, at(interior_ + q));
    for (std::size_t k = 0; k < m_in; ++k) place_j(nbr[k], k);
    for (std::size_t q = 0; q < m_across; ++q) {
      if constexpr (kOpposites) place(nl.across_i[q], next[nl.across_i[q]]++, at(interior_ + q));
      place_j(nl.across_j[q], interior_ + q);
    }
    // A grain's entries were placed in their order (its m only grows), so
    // sorting by grain alone, stably, keeps each grain's in order.
    std::stable_sort(extra_.begin(), extra_.end(), [](const Extra& a, const Extra& b) { return a.g < b.g; });
    q_.resize((zero_slot + 1) * kSlot);  // pass 1 writes every slot but the last, the zero slot
    std::fill(q_.end() - kSlot, q_.end(), 0.0);
    rec_.resize(n_ * kChunks);
    records_fresh_ = false;
  }

  // The grains' records (positions and velocities as the pair passes read
  // them) are packed from p at every compute(), unless the caller wrote them
  // since the particles last changed: the fused update (update.h) and the
  // kernel's own advance() have the four grains i .. i+3 in registers, xv[c]
  // their component c of x_0 .. x_{D-1}, v_0 .. v_{D-1}, and write them so
  // (the former then calls records_written(); advance() needs no call).
  void write_records(std::size_t i, const Simd4 (&xv)[2 * D]) {
    for (int c = 0; c < kChunks; ++c) {
      Simd4 rows[4], cols[4];
      for (int r = 0; r < 4; ++r) rows[r] = 4 * c + r < 2 * D ? xv[4 * c + r] : Simd4(0.0);
      transpose(rows, cols);
      for (int l = 0; l < 4; ++l) cols[l].store(rec_[(i + l) * kChunks + c].c);
    }
  }
  void write_record(std::size_t i, const double (&xv)[2 * D]) {
    for (int c = 0; c < kChunks; ++c)
      for (int r = 0; r < 4; ++r) rec_[i * kChunks + c].c[r] = 4 * c + r < 2 * D ? xv[4 * c + r] : 0.0;
  }
  void records_written() { records_fresh_ = true; }
  void records_stale() { records_fresh_ = false; }

  // Same contract as compute_forces (pair_loop.h): F(t) on every particle
  // into p.f, and with Measure the contact sums added to *sums; nl must be
  // the list prepare() took. On `threads` threads (OpenMP) each pass is cut
  // into contiguous slices, pass 1 by blocks of pairs, pass 2 and the packing
  // by grains: no two threads write the same slot or force, so the forces are
  // those of one thread to the bit, and the sums, added in slice order,
  // differ only by the order of their additions.
  template <bool Measure, class Law>
  void compute(Particles<D>& p, const LeesEdwardsBox<D>& box, const NeighbourList& nl, const Law& law,
               ContactSums<D>* sums, int threads = 1) {
    run<Measure, false>(p, box, nl, law, sums, nullptr, threads);
  }

  // A plain step: the forces as compute<false> gives them, and in the same
  // pass 2 each grain's kick and drift with them (kick_drift.h, the same
  // arithmetic as kick_drift_fused in update.h) and its record for the next
  // step, while its force is still in registers. Returns the grains past the
  // rebuild bound. A separate update pass read the forces back from memory
  // (see kFusedUpdate).
  template <class Law>
  long advance(Particles<D>& p, const LeesEdwardsBox<D>& box, const NeighbourList& nl, const Law& law,
               const KickDrift<D>& kd, int threads = 1) {
    const long displaced = run<false, true>(p, box, nl, law, nullptr, &kd, threads);
    records_fresh_ = true;
    return displaced;
  }

 private:
  template <bool Measure, bool Update, class Law>
  long run(Particles<D>& p, const LeesEdwardsBox<D>& box, const NeighbourList& nl, const Law& law,
           ContactSums<D>* sums, const KickDrift<D>* kd, int threads) {
    assert(p.size() == n_ && nl.nbr.size() <= interior_ && interior_ < nl.nbr.size() + 4);
    (void)nl;
    const bool pack_now = !records_fresh_;
    records_fresh_ = false;
    if (threads <= 1) {  // no OpenMP region at every step
      if (pack_now) pack(p, 0, n_);
      SimdContactSums<D, Measure> t;
      forces_of_pairs<false>(law, box, 0, interior_, t);
      forces_of_pairs<true>(law, box, interior_, padded_, t);
      if constexpr (Measure) t.add_to(*sums, pi_, pj_);
      return sum_per_grain<Update>(p, 0, n_, kd);
    }
    std::vector<SimdContactSums<D, Measure>> part(threads);
    std::vector<long> displaced(threads, 0);
    const std::size_t blocks = padded_ / 4, interior_blocks = interior_ / 4;
    int slices = threads;  // the threads the runtime gives: slices are cut for those
#pragma omp parallel num_threads(threads)
    {
#pragma omp single
      slices = omp_get_num_threads();  // (the barrier at its end publishes it)
      const int t = omp_get_thread_num();
      const int T = slices;
      // Grains [g_lo, g_hi), in whole blocks of four but the last.
      const std::size_t g_lo = n_ * t / T / 4 * 4, g_hi = t + 1 == T ? n_ : n_ * (t + 1) / T / 4 * 4;
      if (pack_now) pack(p, g_lo, g_hi);
#pragma omp barrier
      const std::size_t b_lo = blocks * t / T, b_hi = blocks * (t + 1) / T;
      forces_of_pairs<false>(law, box, 4 * std::min(b_lo, interior_blocks), 4 * std::min(b_hi, interior_blocks), part[t]);
      forces_of_pairs<true>(law, box, 4 * std::max(b_lo, interior_blocks), 4 * std::max(b_hi, interior_blocks), part[t]);
#pragma omp barrier
      displaced[t] = sum_per_grain<Update>(p, g_lo, g_hi, kd);
    }
    if constexpr (Measure)
      for (const auto& t : part) t.add_to(*sums, pi_, pj_);
    long all = 0;
    for (long d : displaced) all += d;
    return all;
  }

  // A grain's record: x_0 .. x_{D-1}, v_0 .. v_{D-1}, zeros, in chunks of four.
  static constexpr int kChunks = (2 * D + 3) / 4;
  // A slot of q_: F/r dr of one pair, its D components side by side (16
  // bytes in 2D; 32 in 3D, with a zero, and in 4D).
  static_assert(D <= 4, "a slot is one Simd2 or Simd4");
  static constexpr std::size_t kSlot = D == 2 ? 2 : 4;
  using Term = std::conditional_t<D == 2, Simd2, Simd4>;  // a slot in registers
  // An entry: the slot's first double in q_ (the slot times kSlot), so that
  // pass 2 takes its address in one instruction.
  static std::uint32_t at(std::size_t slot) { return static_cast<std::uint32_t>(slot * kSlot); }
  struct alignas(32) Chunk {
    double c[4];
  };
  static std::size_t round_up(std::size_t m) { return (m + 3) / 4 * 4; }

  // The records of the grains [i, hi) from the particle arrays, four grains
  // at a time (a transpose).
  void pack(const Particles<D>& p, std::size_t i, std::size_t hi) {
    for (; i + 4 <= hi; i += 4) {
      Simd4 xv[2 * D];
      for (int d = 0; d < D; ++d) {
        xv[d] = Simd4::load(p.x[d].data() + i);
        xv[D + d] = Simd4::load(p.v[d].data() + i);
      }
      write_records(i, xv);
    }
    for (; i < hi; ++i) {
      double xv[2 * D];
      for (int d = 0; d < D; ++d) {
        xv[d] = p.x[d][i];
        xv[D + d] = p.v[d][i];
      }
      write_record(i, xv);
    }
  }


  // Pass 1 over the pairs [k_begin, k_end) (whole blocks of four): F/r dr of
  // each into slot k of q_ (with kOpposites its opposite into slot
  // padded_ + k); the contact sums into
  // t. Across: the pairs across a boundary, with the box's sheared minimum
  // image (LeesEdwardsBox::separation, the same arithmetic lane by lane) and
  // the image's velocity; the interior pairs take r_i - r_j as it stands
  // (neighbour_list.h).
  template <bool Across, bool Measure, class Law>
  void forces_of_pairs(const Law& given_law, const LeesEdwardsBox<D>& box, std::size_t k_begin, std::size_t k_end,
                       SimdContactSums<D, Measure>& sums_out) {
    double* const q = q_.data();
    double* const q_opposite = q + padded_ * kSlot;  // (without kOpposites store_slots ignores it)
    // Local copies: the stores to q cannot then force reloads of the law's
    // constants, the box's or the sums (a thread's sums beside another's in
    // memory would also share its cache lines).
    const Law law = given_law;
    SimdContactSums<D, Measure> t = sums_out;
    std::array<double, D> side, inv_side;
    for (int d = 0; d < D; ++d) {
      side[d] = box.length(d);
      inv_side[d] = 1.0 / box.length(d);
    }
    const double offset = box.offset(), image_velocity = box.image_velocity();
    // And the arrays' addresses: a 256-bit store may alias anything (the
    // intrinsics' unaligned types), so members would be read again after each.
    const Chunk* const rec = rec_.data();
    const std::uint32_t* const pi = pi_.data();
    const std::uint32_t* const pj = pj_.data();
    const double* const sij_of = sij_.data();
    const double* const inv_smin = inv_smin_.data();
    // The geometry of four pairs up to the divider's results: the front half
    // of a block.
    struct Front {
      Simd4 comp[4 * kChunks];  // r_i - r_j, then v_i - v_j
      Simd4 r2, r, inv_r;
    };
    const auto front = [&](std::size_t k, Front& g) __attribute__((always_inline)) {
      for (int c = 0; c < kChunks; ++c) {
        Simd4 rows[4], cols[4];
        for (int l = 0; l < 4; ++l)
          rows[l] = Simd4::load(rec[pi[k + l] * kChunks + c].c) - Simd4::load(rec[pj[k + l] * kChunks + c].c);
        transpose(rows, cols);
        for (int r = 0; r < 4; ++r) g.comp[4 * c + r] = cols[r];
      }
      Simd4* dr = g.comp;
      Simd4* dv = g.comp + D;
      if constexpr (Across) {
        const Simd4 ny = nearbyint(dr[1] * Simd4(inv_side[1]));
        dr[1] = dr[1] - ny * Simd4(side[1]);
        dr[0] = dr[0] - ny * Simd4(offset);
        dv[0] = dv[0] - ny * Simd4(image_velocity);
        dr[0] = dr[0] - nearbyint(dr[0] * Simd4(inv_side[0])) * Simd4(side[0]);
        for (int d = 2; d < D; ++d) dr[d] = dr[d] - nearbyint(dr[d] * Simd4(inv_side[d])) * Simd4(side[d]);
      }
      g.r2 = dr[0] * dr[0];
      for (int d = 1; d < D; ++d) g.r2 = mul_add(dr[d], dr[d], g.r2);
      // As in the scalar loop: 1 / r as r / r^2, the divide beside the sqrt.
      g.r = sqrt(g.r2);
      g.inv_r = g.r * (Simd4(1.0) / g.r2);
    };
    // The law, the stores and the sums: the back half.
    const auto back = [&](std::size_t k, const Front& g) __attribute__((always_inline)) {
      const Simd4* dr = g.comp;
      const Simd4* dv = g.comp + D;
      const Simd4 sij = Simd4::load(sij_of + k);
      // !(r2 >= sigma_ij^2), as the scalar loop tests it: a NaN separation
      // counts as a contact, so that a blown-up state shows in the forces.
      const Mask4 touch = not_at_least(g.r2, sij * sij);
      const Simd4 xi = sij - g.r;
      Simd4 v_n = dv[0] * dr[0];
      for (int d = 1; d < D; ++d) v_n = mul_add(dv[d], dr[d], v_n);
      v_n = v_n * g.inv_r;
      ContactForceOf<Simd4> fc = law(xi, sij, v_n);
      // The measuring step also reads f_el: without this, F = f_el + f_vis
      // could fuse the multiply of f_el in a plain step only, and a
      // measurement would move the grains by a rounding.
      opaque(fc.elastic);
      opaque(fc.viscous);
      const Simd4 f_over_r = select_or_zero(touch, fc.total() * g.inv_r);
      Simd4 fd[D];
      for (int d = 0; d < D; ++d) fd[d] = f_over_r * dr[d];
      store_slots(fd, q + k * kSlot, q_opposite + k * kSlot);
      if constexpr (Measure) t.add(k, touch, dr, fd, select_or_zero(touch, fc.elastic * g.inv_r), law.energy(xi, sij),
                                   xi * Simd4::load(inv_smin + k));
    };
    // Software-pipelined: the next block's sqrt and divide are issued before
    // this block's law, so that the divider (9 + 4.5 cycles a block, not
    // pipelined) works while the law's chain waits on the results before;
    // in program order one block at a time, the divider's users filled the
    // scheduler and the next block's sqrt could not start.
    if (k_begin < k_end) {
      Front cur, next;
      front(k_begin, cur);
      for (std::size_t k = k_begin; k + 4 < k_end; k += 4) {
        front(k + 4, next);
        back(k, cur);
        cur = next;
      }
      back(k_end - 4, cur);
    }
    sums_out = t;
  }

  // Pass 2: the force on each grain of [g_lo, g_hi), the sum of its entries
  // (assigned, so p.f need not be cleared). In 2D four grains at a time, two
  // grains' slots side by side in a vector, so that the forces come out as
  // the particles' arrays hold them; each grain's sum runs in the order of
  // its entries, as one grain at a time adds them. With Update (2D: see
  // kFusedUpdate), then at once the grains' kick and drift with *kd and
  // their records; returns how many are past the rebuild bound (0 without
  // Update).
  template <bool Update>
  long sum_per_grain(Particles<D>& p, std::size_t g_lo, std::size_t g_hi, const KickDrift<D>* kd) {
    const std::uint32_t* const row = row_.data();
    const double* const q = q_.data();
    std::array<double*, D> f;
    for (int d = 0; d < D; ++d) f[d] = p.f[d].data();
    std::optional<KickDriftPass<D>> pass;
    if constexpr (Update) pass.emplace(p, *kd);
    // The entries past their part of a row, in order, after the rows (each
    // added or subtracted as it would have been there): the same sums, term
    // after term.
    auto x = std::lower_bound(extra_.begin(), extra_.end(), g_lo, [](const Extra& e, std::size_t g) { return e.g < g; });
    const auto add_extras = [&](std::size_t g_end) {
      for (; x != extra_.end() && x->g < g_end; ++x) {
        const Term t = Term::load(q + x->entry);
        for (int d = 0; d < D; ++d) f[d][x->g] += x->sub ? -lane(t, d) : lane(t, d);
      }
    };
    long count = 0;
    std::size_t g = g_lo;
    if constexpr (kFusedUpdate) {
      for (; g + 4 <= g_hi; g += 4) {
        // Grains g and g+2 in a, g+1 and g+3 in b: then x and y unpack in
        // grain order.
        const std::uint32_t* const r = row + g * kWidth;
        Simd4 a(0.0), b(0.0);
        for (std::uint32_t m = 0; m < kAdd; ++m) {
          a = a + load_halves(q + r[m], q + r[2 * kWidth + m]);
          b = b + load_halves(q + r[kWidth + m], q + r[3 * kWidth + m]);
        }
        for (std::uint32_t m = kAdd; m < kWidth; ++m) {
          a = a - load_halves(q + r[m], q + r[2 * kWidth + m]);
          b = b - load_halves(q + r[kWidth + m], q + r[3 * kWidth + m]);
        }
        Simd4 fg[D] = {unpack_even(a, b), unpack_odd(a, b)};
        for (int d = 0; d < D; ++d) fg[d].store(f[d] + g);
        if (x != extra_.end() && x->g < g + 4) [[unlikely]] {
          add_extras(g + 4);
          for (int d = 0; d < D; ++d) fg[d] = Simd4::load(f[d] + g);
        }
        if constexpr (Update) {
          Simd4 xv[2 * D];
          count += pass->block(g, fg, xv);
          write_records(g, xv);
        }
      }
    }
    for (; g < g_hi; ++g) {  // a grain at a time: the tail, or all in 3D and 4D
      Term s(0.0);
      const std::uint32_t* const r = row + g * kWidth;
      for (std::uint32_t m = 0; m < kAdd; ++m) s = s + Term::load(q + r[m]);
      for (std::uint32_t m = kAdd; m < kWidth; ++m) s = s - Term::load(q + r[m]);
      for (int d = 0; d < D; ++d) f[d][g] = lane(s, d);
      if constexpr (Update) {
        add_extras(g + 1);
        double fg[D], xv[2 * D];
        for (int d = 0; d < D; ++d) fg[d] = f[d][g];
        count += pass->one(g, fg, xv);
        write_record(g, xv);
      }
    }
    add_extras(g_hi);
    return count;
  }

  // Pass 1's stores: the four pairs' F/r dr (fd[d]: component d, lane by
  // lane) into their slots from `at` on, and with kOpposites their opposites
  // from `opposite` on. A slot holds its D components side by side (kSlot
  // doubles), so that pass 2 adds one 16- or 32-byte value per entry, not D
  // scattered doubles.
  [[gnu::always_inline]] static void store_slots(const Simd4 (&fd)[D], double* at, double* opposite) {
    if constexpr (D == 2) {
      Simd4 lo, hi;
      interleave(fd[0], fd[1], lo, hi);
      lo.store(at);
      hi.store(at + 4);
      if constexpr (kOpposites) {
        (-lo).store(opposite);
        (-hi).store(opposite + 4);
      }
    } else {
      Simd4 rows[4], cols[4];
      for (int r = 0; r < 4; ++r) rows[r] = r < D ? fd[r] : Simd4(0.0);
      transpose(rows, cols);
      for (std::size_t l = 0; l < 4; ++l) {
        cols[l].store(at + l * kSlot);
        if constexpr (kOpposites) (-cols[l]).store(opposite + l * kSlot);
      }
    }
  }

  std::size_t n_ = 0, interior_ = 0, padded_ = 0;
  std::vector<Chunk> rec_;                   // the grains' records, kChunks each
  bool records_fresh_ = false;               // written by the caller since the particles last changed
  // The pairs: interior ones in [0, interior_), those across a boundary in
  // [interior_, padded_), each part padded to a multiple of 4.
  std::vector<std::uint32_t> pi_, pj_;
  std::vector<double> sij_, inv_smin_;       // sigma_ij and 1 / min(sigma_i, sigma_j) of each (a divide less in measuring)
  std::vector<double> inv_sigma_;            // scratch of prepare()
  std::vector<double> q_;                    // slots (kSlot doubles): F/r dr of pair k in slot k, with kOpposites its opposite in slot padded_ + k; then the zero slot
  // Pass 2's rows: kWidth entries per grain, and the entries past them.
  struct Extra {
    std::uint32_t g, entry;  // sorted by g, in the grain's order
    bool sub;                // subtracted (a j entry of a row split in two)
  };
  std::vector<std::uint32_t> row_;
  std::vector<Extra> extra_;
  std::vector<std::uint32_t> next_, next_sub_;      // scratch of prepare()
};

JAMSCALE_SIMD_NAMESPACE_END
}  // namespace jamscale
