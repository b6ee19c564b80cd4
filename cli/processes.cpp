// The processes of an MPI launch (processes.hpp).
#include "cli/processes.hpp"

#include <dlfcn.h>
#include <limits.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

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

#ifdef COLDGAS_HAVE_MPI
/// The MPI plugin (cli/mpi_plugin.c, coldgas_mpi.so): OpenMPI is loaded only by the
/// processes a launcher started. Looked for next to the executable (the build tree), then where
/// `cmake --install` puts it (COLDGAS_MPI_PLUGIN_FROM_BINDIR, relative to the executable's folder).
struct MpiPlugin {
  int (*start)(int* rank, int* size, int* owned) = nullptr;
  int (*finish)() = nullptr;
  int (*max_int)(int mine, int* any) = nullptr;
  int (*gather_int)(int mine, int* all) = nullptr;
  int (*gather_bytes)(const void* mine, int count, void* all, const int* counts, const int* displacements) = nullptr;
  int (*gather_doubles)(const double* mine, int count, double* all, const int* counts, const int* displacements) = nullptr;
};

std::string ExecutableFolder() {
  char path[PATH_MAX];
  const ssize_t length = readlink("/proc/self/exe", path, sizeof path - 1);
  if (length <= 0) return ".";
  const std::string executable(path, static_cast<std::size_t>(length));
  const std::size_t slash = executable.rfind('/');
  return slash == std::string::npos ? "." : executable.substr(0, slash);
}

template <typename Function>
void Bind(void* library, const char* name, Function& function) {
  function = reinterpret_cast<Function>(dlsym(library, name));
  if (function == nullptr) throw std::runtime_error(std::string("the MPI plugin has no ") + name);
}

/// Loaded once; RTLD_GLOBAL: OpenMPI's own components resolve libmpi's symbols from the process.
const MpiPlugin& LoadMpiPlugin() {
  static const MpiPlugin plugin = [] {
    const std::string folder = ExecutableFolder();
    const std::string candidates[] = {folder + "/coldgas_mpi.so",
                                      folder + "/" COLDGAS_MPI_PLUGIN_FROM_BINDIR "/coldgas_mpi.so"};
    std::string reasons;
    for (const std::string& candidate : candidates) {
      void* library = dlopen(candidate.c_str(), RTLD_NOW | RTLD_GLOBAL);
      if (library == nullptr) {
        const char* reason = dlerror();
        reasons += "\n  " + (reason != nullptr ? std::string(reason) : candidate);
        continue;
      }
      MpiPlugin loaded;
      Bind(library, "coldgas_mpi_start", loaded.start);
      Bind(library, "coldgas_mpi_finish", loaded.finish);
      Bind(library, "coldgas_mpi_max_int", loaded.max_int);
      Bind(library, "coldgas_mpi_gather_int", loaded.gather_int);
      Bind(library, "coldgas_mpi_gather_bytes", loaded.gather_bytes);
      Bind(library, "coldgas_mpi_gather_doubles", loaded.gather_doubles);
      return loaded;
    }
    throw std::runtime_error("started by an MPI launcher, but the MPI plugin coldgas_mpi.so (built with the "
                             "executable) could not be loaded:" + reasons);
  }();
  return plugin;
}

/// MPI's status: anything but success ends the command (MPI's default handler aborts before).
void CheckMpi(int status, const char* what) {
  if (status != 0) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}
#endif

}  // namespace

#ifdef COLDGAS_HAVE_MPI
MpiSession::MpiSession() {
  if (!LaunchedUnderMpi()) return;
  int owned = 0;
  CheckMpi(LoadMpiPlugin().start(&processes_.rank, &processes_.size, &owned), "MPI_Init");
  owned_ = owned != 0;
}

MpiSession::~MpiSession() {
  if (owned_) LoadMpiPlugin().finish();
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
    int any = 0;
    CheckMpi(LoadMpiPlugin().max_int(failed ? 1 : 0, &any), "MPI_Allreduce");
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
    CheckMpi(LoadMpiPlugin().gather_int(my_count, counts.data()), "MPI_Gather");
    std::vector<int> displacements;
    std::size_t total = 0;
    for (const int count : counts) {
      displacements.push_back(MpiCount(total));
      total += static_cast<std::size_t>(count);
    }
    std::vector<std::uint8_t> all(total);
    CheckMpi(LoadMpiPlugin().gather_bytes(mine.data(), my_count, all.data(), counts.data(), displacements.data()),
             "MPI_Gatherv");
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
    CheckMpi(LoadMpiPlugin().gather_doubles(mine.data(), MpiCount(mine.size()), all.data(), sizes.data(),
                                            displacements.data()),
             "MPI_Gatherv");
    return all;
  }
#endif
  (void)counts;
  return mine;
}

}  // namespace coldgas
