#include "mpi_farm.h"

#include <cstdlib>
#include <vector>

#ifdef JAMSCALE_HAVE_MPI
#include <mpi.h>
#endif

namespace jamscale::cli {

namespace {
bool under_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}
}  // namespace

MpiFarm::MpiFarm(int* argc, char*** argv) {
#ifdef JAMSCALE_HAVE_MPI
  if (!under_mpirun()) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided);
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Win win;
  MPI_Win_allocate(rank_ == 0 ? sizeof(long) : 0, sizeof(long), MPI_INFO_NULL, MPI_COMM_WORLD, &counter_, &win);
  if (rank_ == 0) {
    MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, win);
    *counter_ = 0;
    MPI_Win_unlock(0, win);
  }
  win_ = new MPI_Win(win);
  MPI_Barrier(MPI_COMM_WORLD);
#else
  (void)argc;
  (void)argv;
#endif
}

MpiFarm::~MpiFarm() {
#ifdef JAMSCALE_HAVE_MPI
  if (!active_) return;
  auto* win = static_cast<MPI_Win*>(win_);
  MPI_Win_free(win);
  delete win;
  MPI_Finalize();
#endif
}

void MpiFarm::barrier() {
#ifdef JAMSCALE_HAVE_MPI
  if (active_) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

std::string MpiFarm::broadcast(const std::string& from_root) {
#ifdef JAMSCALE_HAVE_MPI
  if (!active_) return from_root;
  long n = rank_ == 0 ? static_cast<long>(from_root.size()) : 0;
  MPI_Bcast(&n, 1, MPI_LONG, 0, MPI_COMM_WORLD);
  std::vector<char> buf(from_root.begin(), from_root.end());
  buf.resize(n);
  if (n) MPI_Bcast(buf.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
  return std::string(buf.begin(), buf.end());
#else
  return from_root;
#endif
}

std::size_t MpiFarm::next() {
  std::lock_guard<std::mutex> lock(mu_);
#ifdef JAMSCALE_HAVE_MPI
  if (active_) {
    auto* win = static_cast<MPI_Win*>(win_);
    const long one = 1;
    long got = 0;
    MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, *win);
    MPI_Fetch_and_op(&one, &got, MPI_LONG, 0, 0, MPI_SUM, *win);
    MPI_Win_unlock(0, *win);
    return static_cast<std::size_t>(got);
  }
#endif
  return local_++;
}

void MpiFarm::abort(int code) {
#ifdef JAMSCALE_HAVE_MPI
  if (active_) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

}  // namespace jamscale::cli
