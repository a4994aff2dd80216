/* A tiny particle "simulation" visualized in situ through the C API: particles fall under
 * gravity and bounce on the floor; vkinsitu owns their buffers (vki_allocate_particles) and
 * renders every 5th step to OUT_DIR/c_frame_NNNN.png. Built with VKINSITU_EXAMPLE_MPI, every
 * rank simulates its own slab of particles and the ranks composite one image.
 *
 *   c_example [OUT_DIR]        exit status 0 when every frame was written */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef VKINSITU_EXAMPLE_MPI
#include <vkinsitu/vkinsitu_mpi.h>
#else
#include <vkinsitu/vkinsitu.h>
#endif

#define STEPS 21
#define SIDE 8 /* SIDE^3 particles per rank */

static int check(vki_status status, const char* what) {
  if (status == VKI_OK) return 1;
  fprintf(stderr, "c_example: %s: %s: %s\n", what, vki_status_name(status), vki_last_error());
  return 0;
}

int main(int argc, char** argv) {
  const char* out_dir = argc > 1 ? argv[1] : ".";
  int rank = 0, ranks = 1, ok = 1;
#ifdef VKINSITU_EXAMPLE_MPI
  MPI_Init(&argc, &argv);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
#endif
  vki_config config = vki_config_default();
  config.width = 160;
  config.height = 120;
  config.every = 5;
  config.color_by = VKI_COLOR_SCALAR;
  config.fixed_scalar_range = 1; /* speed 0..3, the same colours in every frame */
  config.scalar_range[0] = 0;
  config.scalar_range[1] = 3;
  snprintf(config.output, sizeof config.output, "%s/c_frame_{step:04}.png", out_dir);

  vki_context* vis = NULL;
#ifdef VKINSITU_EXAMPLE_MPI
  ok = check(vki_initialize_mpi(&config, MPI_COMM_WORLD, &vis), "vki_initialize_mpi");
#else
  ok = check(vki_initialize(&config, &vis), "vki_initialize");
#endif
  const uint64_t n = SIDE * SIDE * SIDE;
  vki_particle_buffers p;
  ok = ok &&
       check(vki_allocate_particles(vis, n, VKI_FLOAT32, VKI_LAYOUT_SOA, VKI_MEMORY_HOST, 1, &p),
             "vki_allocate_particles");
  float* vz = calloc(n, sizeof(float));
  if (ok) {
    for (uint64_t i = 0; i < n; ++i) { /* rank r holds the slab x in [r, r + 1) */
      float* f[5] = {p.x, p.y, p.z, p.radius, p.scalar};
      f[0][i] = (float)rank + ((float)(i % SIDE) + 0.5f) / SIDE;
      f[1][i] = ((float)(i / SIDE % SIDE) + 0.5f) / SIDE;
      f[2][i] = 1.0f + ((float)(i / (SIDE * SIDE)) + 0.5f) / SIDE;
      f[3][i] = 0.4f / SIDE;
      f[4][i] = 0;
    }
  }
  for (int64_t step = 0; ok && step < STEPS; ++step) {
    float *z = p.z, *speed = p.scalar;
    for (uint64_t i = 0; i < n; ++i) { /* gravity, and a floor at z = 0 that loses 20% */
      vz[i] -= 0.1f;
      z[i] += 0.05f * vz[i];
      if (z[i] < 0.05f) {
        z[i] = 0.05f;
        vz[i] = -0.8f * vz[i];
      }
      speed[i] = fabsf(vz[i]);
    }
    vki_frame_stats stats;
    ok = check(vki_visualize(vis, step, &stats), "vki_visualize");
    if (ok && stats.validation_messages != 0) {
      fprintf(stderr, "c_example: %llu Vulkan validation messages\n",
              (unsigned long long)stats.validation_messages);
      ok = 0;
    }
    /* float32 positions far from the origin move the spheres: say so (docs/api.md). */
    if (ok && rank == 0 && stats.float32_step_per_radius > 0.01)
      fprintf(stderr, "c_example: float32 positions are %g apart, %.2g of the mean radius\n",
              stats.float32_position_step, stats.float32_step_per_radius);
    if (ok && stats.rendered && rank == 0) {
      FILE* written = fopen(stats.output, "rb");
      ok = written != NULL;
      if (written) fclose(written);
      printf("step %3lld: %s, %llu particles on %d rank(s), %llu in view, render %.2f ms\n",
             (long long)step, ok ? stats.output : "(missing file)",
             (unsigned long long)stats.particles_input, ranks,
             (unsigned long long)stats.particles_in_view, stats.render_ms);
    }
  }
  free(vz);
  if (vis) ok = check(vki_finalize(vis), "vki_finalize") && ok;
#ifdef VKINSITU_EXAMPLE_MPI
  MPI_Finalize();
#endif
  return ok ? 0 : 1;
}
