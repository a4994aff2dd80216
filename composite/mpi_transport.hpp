// The `host-mpi` transport: keys travel through host memory over MPI point-to-point messages
// (the paper's "C" transfer). Built only with VKINSITU_MPI; this header has no MPI types.
#pragma once

#include <memory>

#include "composite/transport.hpp"

namespace vki::composite {

// True when the process was started by an MPI launcher (mpirun, srun): only then is MPI
// initialized, so a plain `vkinsitu render` never pays for it.
bool launched_by_mpi();

// Initializes MPI for the lifetime of the object (MPI_THREAD_FUNNELED) and finalizes it after.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  // Ends every rank at once after an error this rank cannot agree on with the others.
  [[noreturn]] static void abort(int status);
};

// A transport over MPI_COMM_WORLD, or over the MPI_Comm that `mpi_comm` points to (an
// MPI_Comm*: this header has no MPI types). The communicator is duplicated, so our tags never
// meet the application's.
std::unique_ptr<Transport> make_mpi_transport(const void* mpi_comm = nullptr);

}  // namespace vki::composite
