#pragma once
/// The processes of an MPI launch, for the commands that split their work over them
/// (`coldgas montecarlo`, `coldgas sweep`): who this process is, which contiguous block of the
/// work is its own, and rank 0 collecting every block in rank order. Built without MPI
/// (COLDGAS_HAVE_MPI undefined) or started without a launcher, there is one process, rank 0.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace coldgas {

struct Processes {
  int rank = 0;
  int size = 1;
};

/// MPI for the life of one command: initialised only when a launcher (mpirun, srun) started this
/// process, finalised at the end. Without MPI: one process.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  const Processes& processes() const { return processes_; }

 private:
  Processes processes_;
  bool owned_ = false;
};

/// The first item of `rank`'s block: `items` split as evenly as they go, in rank order.
std::size_t BlockStart(std::size_t items, int rank, int size);

/// Whether any process says it failed (every process calls it; true on all when one did). Lets
/// the others end instead of waiting in a gather for a process that has thrown.
bool AnyProcessFailed(bool failed, const Processes& processes);

/// Rank 0 receives every process's bytes, one buffer per rank in rank order; the others get none.
std::vector<std::vector<std::uint8_t>> GatherBytes(const std::vector<std::uint8_t>& mine, const Processes& processes);

/// Rank 0 receives every process's doubles, in rank order; `counts[r]` of them from rank r.
std::vector<double> GatherDoubles(const std::vector<double>& mine, const std::vector<std::size_t>& counts,
                                  const Processes& processes);

}  // namespace coldgas
