// MPI return codes as vki::Error, naming the call and MPI's own message. Header-only, for the
// code that links MPI (composite/mpi_transport.cpp, dem/mpi_domain.cpp); it includes mpi.h.
#pragma once

#include <mpi.h>

#include <string>

#include "util/error.hpp"

namespace vki {

inline void check_mpi(int result, const std::string& what) {
  if (result == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(result, text, &length);
  throw Error(what + ": " + std::string(text, length));
}

}  // namespace vki
