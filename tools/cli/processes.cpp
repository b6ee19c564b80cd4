// The processes of an MPI launch (processes.hpp).
#include "tools/cli/processes.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#ifdef COLDGAS_HAVE_MPI
#include <mpi.h>
#endif

namespace coldgas {
namespace {

/// Whether a launcher started this process: its environment says so.
[[maybe_unused]] bool LaunchedUnderMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

/// MPI counts and displacements are int: a block beyond 2^31 elements is refused, not wrapped.
[[maybe_unused]] int MpiCount(std::size_t count) {
  if (count > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw std::length_error("a block of more than 2^31 elements cannot be gathered over MPI");
  }
  return static_cast<int>(count);
}

}  // namespace

#ifdef COLDGAS_HAVE_MPI
MpiSession::MpiSession() {
  if (!LaunchedUnderMpi()) return;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    MPI_Init(nullptr, nullptr);
    owned_ = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &processes_.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &processes_.size);
}

MpiSession::~MpiSession() {
  if (owned_) MPI_Finalize();
}
#else
MpiSession::MpiSession() = default;
MpiSession::~MpiSession() = default;
#endif

std::size_t BlockStart(std::size_t items, int rank, int size) {
  return items / static_cast<std::size_t>(size) * static_cast<std::size_t>(rank) +
         std::min<std::size_t>(static_cast<std::size_t>(rank), items % static_cast<std::size_t>(size));
}

bool AnyProcessFailed(bool failed, [[maybe_unused]] const Processes& processes) {
#ifdef COLDGAS_HAVE_MPI
  if (processes.size > 1) {
    int mine = failed ? 1 : 0, any = 0;
    MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return any != 0;
  }
#endif
  return failed;
}

std::vector<std::vector<std::uint8_t>> GatherBytes(const std::vector<std::uint8_t>& mine,
                                                   [[maybe_unused]] const Processes& processes) {
#ifdef COLDGAS_HAVE_MPI
  if (processes.size > 1) {
    const int my_count = MpiCount(mine.size());
    std::vector<int> counts(processes.rank == 0 ? processes.size : 0);
    MPI_Gather(&my_count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<int> displacements;
    std::size_t total = 0;
    for (const int count : counts) {
      displacements.push_back(MpiCount(total));
      total += static_cast<std::size_t>(count);
    }
    std::vector<std::uint8_t> all(total);
    MPI_Gatherv(mine.data(), my_count, MPI_BYTE, all.data(), counts.data(), displacements.data(), MPI_BYTE, 0,
                MPI_COMM_WORLD);
    std::vector<std::vector<std::uint8_t>> buffers;
    for (std::size_t r = 0; r < counts.size(); ++r) {
      const auto begin = all.begin() + displacements[r];
      buffers.emplace_back(begin, begin + counts[r]);
    }
    return buffers;
  }
#endif
  return {mine};
}

std::vector<double> GatherDoubles(const std::vector<double>& mine, const std::vector<std::size_t>& counts,
                                  [[maybe_unused]] const Processes& processes) {
#ifdef COLDGAS_HAVE_MPI
  if (processes.size > 1) {
    std::vector<int> sizes, displacements;
    std::size_t total = 0;
    for (const std::size_t count : counts) {
      sizes.push_back(MpiCount(count));
      displacements.push_back(MpiCount(total));
      total += count;
    }
    std::vector<double> all(processes.rank == 0 ? total : 0);
    MPI_Gatherv(mine.data(), MpiCount(mine.size()), MPI_DOUBLE, all.data(), sizes.data(), displacements.data(),
                MPI_DOUBLE, 0, MPI_COMM_WORLD);
    return all;
  }
#endif
  (void)counts;
  return mine;
}

}  // namespace coldgas
