/* The MPI plugin of the command line (cli/processes.cpp): coldgas_mpi.so, the only code
 * that links OpenMPI. The coldgas executable loads it (dlopen) only when a launcher (mpirun,
 * srun) started the process, so that no other command pays for loading and initialising OpenMPI
 * (open-pal, open-rte, hwloc, libevent, udev: ~10 ms of every process, issue 24). Plain C over the
 * MPI C API: the plugin needs nothing of the C++ runtime. Every function returns MPI's status. */
#include <mpi.h>

/* MPI for this process: initialised here unless it already is (*owned = 1 then); its rank and size. */
int coldgas_mpi_start(int* rank, int* size, int* owned) {
  int initialised = 0;
  int status = MPI_Initialized(&initialised);
  *owned = 0;
  if (status == MPI_SUCCESS && !initialised) {
    status = MPI_Init(0, 0);
    *owned = status == MPI_SUCCESS;
  }
  if (status == MPI_SUCCESS) status = MPI_Comm_rank(MPI_COMM_WORLD, rank);
  if (status == MPI_SUCCESS) status = MPI_Comm_size(MPI_COMM_WORLD, size);
  return status;
}

int coldgas_mpi_finish(void) { return MPI_Finalize(); }

/* *any = the largest `mine` over the processes (every process receives it). */
int coldgas_mpi_max_int(int mine, int* any) { return MPI_Allreduce(&mine, any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD); }

/* Rank 0 receives every process's `mine` into all[rank]. */
int coldgas_mpi_gather_int(int mine, int* all) {
  return MPI_Gather(&mine, 1, MPI_INT, all, 1, MPI_INT, 0, MPI_COMM_WORLD);
}

/* Rank 0 receives counts[r] bytes from rank r at all + displacements[r]. */
int coldgas_mpi_gather_bytes(const void* mine, int count, void* all, const int* counts, const int* displacements) {
  return MPI_Gatherv(mine, count, MPI_BYTE, all, counts, displacements, MPI_BYTE, 0, MPI_COMM_WORLD);
}

/* Rank 0 receives counts[r] doubles from rank r at all + displacements[r]. */
int coldgas_mpi_gather_doubles(const double* mine, int count, double* all, const int* counts,
                               const int* displacements) {
  return MPI_Gatherv(mine, count, MPI_DOUBLE, all, counts, displacements, MPI_DOUBLE, 0, MPI_COMM_WORLD);
}
