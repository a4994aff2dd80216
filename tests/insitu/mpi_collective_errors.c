/* Errors agreed across ranks (docs/api.md): under mpirun -np 3, one rank makes a bad call inside
 * a collective step and every rank must return from it, the bad rank with its own status and the
 * others with VKI_ERROR_COLLECTIVE naming it, so nobody hangs (ctest's timeout would catch a
 * hang). Cases: a bad config on one rank at vki_initialize_mpi; visualize with no particles
 * attached on one rank; a sub-communicator of ranks 0 and 2 visualizing on their own.
 * Exit status 0 when every expectation holds on this rank. */
#include <stdio.h>
#include <string.h>
#include <vkinsitu/vkinsitu_mpi.h>

static int failures = 0;

static void expect(int condition, int rank, const char* what) {
  if (condition) return;
  fprintf(stderr, "rank %d: expected %s (last error: %s)\n", rank, what, vki_last_error());
  ++failures;
}

static vki_config small_config(const char* output) {
  vki_config c = vki_config_default();
  c.width = 32;
  c.height = 24;
  c.every = 1;
  snprintf(c.output, sizeof c.output, "%s", output);
  return c;
}

static float xs[4] = {0.1f, 0.4f, 0.6f, 0.9f}, ys[4] = {0.5f, 0.5f, 0.5f, 0.5f},
             zs[4] = {0.5f, 0.5f, 0.5f, 0.5f}, rs[4] = {0.1f, 0.1f, 0.1f, 0.1f};

static vki_status attach(vki_context* vis) {
  vki_particle_arrays a;
  memset(&a, 0, sizeof a);
  a.count = 4;
  a.memory = VKI_MEMORY_HOST;
  a.x = (vki_array){xs, VKI_FLOAT32, 0};
  a.y = (vki_array){ys, VKI_FLOAT32, 0};
  a.z = (vki_array){zs, VKI_FLOAT32, 0};
  a.radius = (vki_array){rs, VKI_FLOAT32, 0};
  return vki_attach_particles(vis, &a);
}

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  const char* out = argc > 1 ? argv[1] : ".";
  char pattern[512];
  snprintf(pattern, sizeof pattern, "%s/collective_{step}.png", out);

  /* 1. Rank 1 passes width 0: it gets INVALID_ARGUMENT, the others COLLECTIVE. */
  vki_config config = small_config(pattern);
  if (rank == 1) config.width = 0;
  vki_context* vis = NULL;
  vki_status s = vki_initialize_mpi(&config, MPI_COMM_WORLD, &vis);
  expect(s == (rank == 1 ? VKI_ERROR_INVALID_ARGUMENT : VKI_ERROR_COLLECTIVE), rank,
         "initialize: INVALID_ARGUMENT on rank 1, COLLECTIVE elsewhere");
  expect(vis == NULL, rank, "no context after a failed initialize");
  if (rank != 1)
    expect(strstr(vki_last_error(), "rank 1") != NULL, rank, "the message names rank 1");

  /* 2. All initialize; rank 2 never attaches particles, then everyone visualizes. */
  config = small_config(pattern);
  s = vki_initialize_mpi(&config, MPI_COMM_WORLD, &vis);
  expect(s == VKI_OK, rank, "initialize with good configs");
  if (rank != 2) expect(attach(vis) == VKI_OK, rank, "attach");
  vki_frame_stats stats;
  s = vki_visualize(vis, 0, &stats);
  expect(s == (rank == 2 ? VKI_ERROR_INVALID_STATE : VKI_ERROR_COLLECTIVE), rank,
         "visualize: INVALID_STATE on rank 2, COLLECTIVE elsewhere");
  if (rank == 2) expect(attach(vis) == VKI_OK, rank, "attach late");
  s = vki_visualize(vis, 1, &stats);
  expect(s == VKI_OK, rank, "the next visualize works on every rank");
  expect(vki_finalize(vis) == VKI_OK, rank, "finalize");

  /* 3. A sub-communicator: ranks 0 and 2 visualize on their own; rank 1 sits out. */
  MPI_Comm pair;
  MPI_Comm_split(MPI_COMM_WORLD, rank == 1 ? MPI_UNDEFINED : 0, rank, &pair);
  if (pair != MPI_COMM_NULL) {
    snprintf(pattern, sizeof pattern, "%s/pair_{step}.png", out);
    config = small_config(pattern);
    expect(vki_initialize_mpi(&config, pair, &vis) == VKI_OK, rank, "initialize on a pair");
    expect(attach(vis) == VKI_OK, rank, "attach on a pair");
    expect(vki_visualize(vis, 0, &stats) == VKI_OK, rank, "visualize on a pair");
    expect(vki_finalize(vis) == VKI_OK, rank, "finalize on a pair");
    MPI_Comm_free(&pair);
  }
  MPI_Finalize();
  return failures == 0 ? 0 : 1;
}
