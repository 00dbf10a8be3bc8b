#include "apps/mpi_farm.hpp"

#ifdef SOFTGRAIN_HAVE_MPI
#include <mpi.h>
#endif

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace sg::app {
namespace {
// The job size mpirun announces (Open MPI, then MPICH/PMI); 1 when absent.
int launched_ranks() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* s = std::getenv(v)) return std::max(1, std::atoi(s));
  return 1;
}
}  // namespace

MpiFarm::MpiFarm(int* argc, char*** argv) {
  if (launched_ranks() <= 1) return;
#ifdef SOFTGRAIN_HAVE_MPI
  MPI_Init(argc, argv);
  joined_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks_);
#else
  (void)argc, (void)argv;
  throw std::runtime_error("started by mpirun with " + std::to_string(launched_ranks()) +
                           " ranks, but this softgrain was built without MPI (install libopenmpi-dev and rebuild)");
#endif
}

MpiFarm::~MpiFarm() {
#ifdef SOFTGRAIN_HAVE_MPI
  if (joined_) MPI_Finalize();
#endif
}

std::function<void()> MpiFarm::barrier() const {
#ifdef SOFTGRAIN_HAVE_MPI
  if (joined_) return [] { MPI_Barrier(MPI_COMM_WORLD); };
#endif
  return [] {};
}

}  // namespace sg::app
