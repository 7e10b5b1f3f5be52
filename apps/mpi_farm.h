// Points handed out across MPI ranks: one shared counter on rank 0, taken
// with an atomic fetch-and-add (MPI-3 one-sided), so ranks that finish early
// take more points. Without MPI (or when not started by mpirun) a farm of one.
#pragma once

#include <cstddef>
#include <mutex>
#include <string>

namespace jamscale::cli {

class MpiFarm {
 public:
  MpiFarm(int* argc, char*** argv);  // MPI_Init only under mpirun
  ~MpiFarm();
  MpiFarm(const MpiFarm&) = delete;
  MpiFarm& operator=(const MpiFarm&) = delete;

  bool active() const { return active_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  void barrier();
  // Rank 0's verdict to everyone: empty = go on, else the error to print.
  std::string broadcast(const std::string& from_root);
  // The next index of a shared counter (thread-safe).
  std::size_t next();
  void abort(int code);

 private:
  bool active_ = false;
  int rank_ = 0, size_ = 1;
  void* win_ = nullptr;   // MPI_Win
  long* counter_ = nullptr;
  std::mutex mu_;
  std::size_t local_ = 0;
};

}  // namespace jamscale::cli
