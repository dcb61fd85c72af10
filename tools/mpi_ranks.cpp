#include "mpi_ranks.hpp"

#include <algorithm>
#include <cstdlib>
#include <mpi.h>
#include <vector>

namespace shallowbox::cli {

namespace {
const MpiRanks* current = nullptr;

bool launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}
}  // namespace

MpiRanks::MpiRanks(int* argc, char*** argv) {
  if (!launched_by_mpirun()) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);  // OpenMP threads make no MPI calls
  started_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiRanks::~MpiRanks() {
  if (started_) MPI_Finalize();
}

std::pair<long, long> MpiRanks::block(long total) const {
  const long r = rank_, k = size_;
  return {total * r / k, total * (r + 1) / k};
}

std::string MpiRanks::gather(const std::string& mine) const {
  if (!started_ || size_ == 1) return mine;
  const long long mine_size = static_cast<long long>(mine.size());
  std::vector<long long> sizes(static_cast<std::size_t>(size_));
  MPI_Gather(&mine_size, 1, MPI_LONG_LONG, sizes.data(), 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  // Sent in pieces below 2^31 bytes (MPI counts are int).
  constexpr long long piece = 1LL << 30;
  std::string all;
  if (root()) {
    all = mine;
    for (int r = 1; r < size_; ++r) {
      std::string part(static_cast<std::size_t>(sizes[static_cast<std::size_t>(r)]), '\0');
      for (long long off = 0; off < static_cast<long long>(part.size()); off += piece) {
        const int n = static_cast<int>(std::min<long long>(piece, static_cast<long long>(part.size()) - off));
        MPI_Recv(part.data() + off, n, MPI_CHAR, r, 7, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      }
      all += part;
    }
  } else {
    for (long long off = 0; off < mine_size; off += piece) {
      const int n = static_cast<int>(std::min<long long>(piece, mine_size - off));
      MPI_Send(mine.data() + off, n, MPI_CHAR, 0, 7, MPI_COMM_WORLD);
    }
  }
  return all;
}

std::string MpiRanks::all_gather(const std::string& mine) const {
  if (!started_ || size_ == 1) return mine;
  std::string all = gather(mine);
  long long n = static_cast<long long>(all.size());
  MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  all.resize(static_cast<std::size_t>(n));
  constexpr long long piece = 1LL << 30;
  for (long long off = 0; off < n; off += piece)
    MPI_Bcast(all.data() + off, static_cast<int>(std::min<long long>(piece, n - off)), MPI_CHAR, 0, MPI_COMM_WORLD);
  return all;
}

void MpiRanks::abort(int status) const {
  if (started_ && size_ > 1) MPI_Abort(MPI_COMM_WORLD, status);
}

long MpiRanks::sum(long mine) const {
  if (!started_ || size_ == 1) return mine;
  long all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
  return all;
}

const MpiRanks& mpi_ranks() {
  static const MpiRanks single;
  return current ? *current : single;
}
void set_mpi_ranks(const MpiRanks* ranks) { current = ranks; }

}  // namespace shallowbox::cli
