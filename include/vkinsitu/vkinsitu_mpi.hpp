// vkinsitu C++ API over MPI: a Context on every rank of a communicator (vkinsitu_mpi.h).
#pragma once

#include "vkinsitu/vkinsitu.hpp"
#include "vkinsitu/vkinsitu_mpi.h"

namespace vkinsitu {

// Collective over comm.
inline Context initialize_mpi(const vki_config& config, MPI_Comm comm) {
  vki_context* handle = nullptr;
  check(vki_initialize_mpi(&config, comm, &handle));
  return Context(handle);
}

}  // namespace vkinsitu
