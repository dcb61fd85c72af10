#pragma once
// Work split across the processes of an MPI job (Open MPI: `mpirun -np K shallowbox ...`):
// scan and lattice-scan cells, sweep runs, simulate --seeds ensembles, calibrate's lattice
// runs.  MPI is started only when the process was launched by mpirun (its environment says
// so); otherwise this is a single rank and no MPI call is made, so every other use of
// shallowbox pays nothing.  The work is split into K contiguous blocks, rank r does block r
// (with its threads), and rank 0 gathers the blocks' output in rank order and writes the
// files: the same bytes as a single-process run.
#include <string>
#include <utility>

namespace shallowbox::cli {

class MpiRanks {
 public:
  MpiRanks() = default;                // one rank, no MPI
  MpiRanks(int* argc, char*** argv);  // MPI_Init_thread when launched by mpirun
  ~MpiRanks();                         // MPI_Finalize
  MpiRanks(const MpiRanks&) = delete;
  MpiRanks& operator=(const MpiRanks&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }
  // This rank's cells of a scan of `total`: [first, second).
  std::pair<long, long> block(long total) const;
  // Every rank's text concatenated in rank order, on rank 0 ("" elsewhere).
  std::string gather(const std::string& mine) const;
  // Every rank's text concatenated in rank order, on every rank.
  std::string all_gather(const std::string& mine) const;
  // Ends every rank of the job with this status (MPI_Abort); a no-op for one rank.
  void abort(int status) const;
  // The sum over the ranks, on every rank.
  long sum(long mine) const;

 private:
  int rank_ = 0, size_ = 1;
  bool started_ = false;
};

// The process's ranks (set up by main).
const MpiRanks& mpi_ranks();
void set_mpi_ranks(const MpiRanks* ranks);

}  // namespace shallowbox::cli
