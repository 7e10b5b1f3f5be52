#include "series_blocks.h"

#include <cassert>
#include <stdexcept>

namespace jamscale {

namespace {

// The fields that are averaged (all but strain).
constexpr double SeriesRow::*kMeanFields[] = {&SeriesRow::T,         &SeriesRow::S,        &SeriesRow::P, &SeriesRow::Z,
                                              &SeriesRow::S_kinetic, &SeriesRow::P_kinetic};

}  // namespace

SeriesBlocks::SeriesBlocks(std::size_t max_rows) : max_rows_(max_rows) {
  if (max_rows_ < 2 || max_rows_ % 2 != 0) throw std::invalid_argument("series rows: an even number >= 2");
}

void SeriesBlocks::push(const SeriesRow& m, double wall) {
  if (partial_count_ == 0) {
    partial_ = m;
    partial_wall_ = wall;
  } else {
    for (auto f : kMeanFields) partial_.*f += m.*f;
  }
  ++partial_count_;
  ++measurements_;
  if (partial_count_ < block_) return;
  SeriesRow row = partial_;
  if (block_ > 1)
    for (auto f : kMeanFields) row.*f /= static_cast<double>(block_);
  rows_.push_back(row);
  walls_.push_back(partial_wall_);
  partial_count_ = 0;
  if (rows_.size() >= max_rows_) halve();
}

void SeriesBlocks::halve() {
  assert(rows_.size() % 2 == 0);  // a partial block, if any, starts at a new row
  const std::size_t half = rows_.size() / 2;
  for (std::size_t k = 0; k < half; ++k) {
    const SeriesRow& a = rows_[2 * k];
    const SeriesRow& b = rows_[2 * k + 1];
    SeriesRow r = a;  // strain and wall: the first measurement's
    for (auto f : kMeanFields) r.*f = 0.5 * (a.*f + b.*f);
    rows_[k] = r;
    walls_[k] = walls_[2 * k];
  }
  rows_.resize(half);
  walls_.resize(half);
  block_ *= 2;
}

SeriesBlocks::State SeriesBlocks::state() const {
  return {rows_, walls_, block_, partial_, partial_wall_, partial_count_, measurements_};
}

void SeriesBlocks::restore(State s) {
  if (s.walls.size() != s.rows.size() || s.block < 1 || s.partial_count < 0 || s.partial_count >= s.block)
    throw std::invalid_argument("checkpoint: inconsistent series blocks");
  rows_ = std::move(s.rows);
  walls_ = std::move(s.walls);
  block_ = s.block;
  partial_ = s.partial_sum;
  partial_wall_ = s.partial_wall;
  partial_count_ = s.partial_count;
  measurements_ = s.measurements;
  // A checkpoint of a run that kept every measurement: pair its rows until
  // they fit. An odd last row cannot be paired; it joins the front of the
  // partial block, which then holds fewer than the doubled block.
  while (rows_.size() >= max_rows_) {
    if (rows_.size() % 2 != 0) {
      SeriesRow front = rows_.back();
      for (auto f : kMeanFields) front.*f = front.*f * static_cast<double>(block_) + (partial_count_ ? partial_.*f : 0.0);
      partial_ = front;
      partial_wall_ = walls_.back();
      partial_count_ += block_;
      rows_.pop_back();
      walls_.pop_back();
    }
    halve();
  }
}

}  // namespace jamscale
