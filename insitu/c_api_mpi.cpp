// vki_initialize_mpi (vkinsitu_mpi.h). What cannot be agreed, because there is no communicator
// to agree over, is checked first and is the same on every rank of a valid communicator.
#include "composite/mpi_transport.hpp"
#include "insitu/c_api_support.hpp"
#include "vkinsitu/vkinsitu_mpi.h"

extern "C" vki_status vki_initialize_mpi(const vki_config* config, MPI_Comm comm,
                                         vki_context** context) {
  using namespace vki::insitu;
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  if (!initialized || finalized)
    return fail_call(VKI_ERROR_INVALID_STATE,
                     "vki_initialize_mpi: MPI is not initialized (call MPI_Init first) or "
                     "already finalized");
  if (comm == MPI_COMM_NULL)
    return fail_call(VKI_ERROR_INVALID_ARGUMENT, "vki_initialize_mpi: comm is MPI_COMM_NULL");
  std::shared_ptr<vki::composite::Transport> transport;
  vki_status made = guarded([&] { transport = vki::composite::make_mpi_transport(&comm); });
  if (made != VKI_OK) return made;
  return initialize_session(std::move(transport), config, context);
}
