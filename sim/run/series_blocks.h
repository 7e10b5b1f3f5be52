// The measured time series of one state point, kept at most max_rows rows
// long. Once full, adjacent rows are averaged in pairs, and each row then holds
// the mean of twice as many consecutive measurements (block(), always a power
// of 2). This is the first step of the blocking analysis (Flyvbjerg and
// Petersen, statistics.h) done while the run goes: the mean is the full
// series' mean and the blocking levels above log2(block()) are its levels, but
// a point of 10^7 measurements keeps 4 MB instead of 600 MB in memory, in its
// checkpoints and in its point file. Rows are much shorter than the
// correlation time wherever that matters: 65536 rows over a run leave about
// 6500 rows per unit of strain even at strain 10.
#pragma once

#include <cstddef>
#include <vector>

namespace jamscale {

// Rows of the stored time series at most.
constexpr std::size_t kDefaultSeriesRows = 65536;

// One measurement, or the mean of a block of consecutive ones with the
// strain of its first (SeriesBlocks), as stored in the time series.
struct SeriesRow {
  double strain, T, S, P, Z, S_kinetic, P_kinetic;
};

class SeriesBlocks {
 public:
  explicit SeriesBlocks(std::size_t max_rows = kDefaultSeriesRows);

  // One measurement taken at wall-clock time `wall` (seconds into the run).
  void push(const SeriesRow& m, double wall);

  // The complete rows: each field the mean of block() measurements, except
  // strain, which is the strain of the row's first measurement (so that a row
  // counts as transient if any of its measurements does).
  const std::vector<SeriesRow>& rows() const { return rows_; }
  // The wall-clock time of each row's first measurement.
  const std::vector<double>& walls() const { return walls_; }
  long block() const { return block_; }
  // Measurements pushed, those still in the partial last block included.
  long measurements() const { return measurements_; }

  // Everything needed to continue bit for bit (checkpoints). A checkpoint
  // from before the blocks reads as block 1, no partial block and
  // measurements = rows.
  struct State {
    std::vector<SeriesRow> rows;
    std::vector<double> walls;
    long block = 1;
    SeriesRow partial_sum{};  // strain: the first measurement's
    double partial_wall = 0.0;
    long partial_count = 0;
    long measurements = 0;
  };
  State state() const;
  // Rows beyond max_rows (a checkpoint of a run that kept every measurement)
  // are averaged in pairs until they fit.
  void restore(State s);

 private:
  void halve();

  std::size_t max_rows_;
  std::vector<SeriesRow> rows_;
  std::vector<double> walls_;
  long block_ = 1;
  SeriesRow partial_{};
  double partial_wall_ = 0.0;
  long partial_count_ = 0;
  long measurements_ = 0;
};

}  // namespace jamscale
