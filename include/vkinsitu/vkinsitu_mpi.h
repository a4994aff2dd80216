/* vkinsitu over MPI: the one entry point that needs mpi.h, kept apart so that single-rank users
 * of vkinsitu.h need no MPI headers. */
#ifndef VKINSITU_MPI_H
#define VKINSITU_MPI_H

#include <mpi.h>

#include "vkinsitu/vkinsitu.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Collective over comm: every rank of comm calls it. MPI must be initialized by the caller (and
 * finalized after vki_finalize). The communicator is duplicated, so vkinsitu's messages never
 * meet the simulation's. A bad config on one rank fails on every rank. Any intra-communicator
 * works (a sub-communicator lets a part of the ranks visualize). */
VKI_API vki_status vki_initialize_mpi(const vki_config* config, MPI_Comm comm,
                                      vki_context** context);

#ifdef __cplusplus
}
#endif

#endif /* VKINSITU_MPI_H */
