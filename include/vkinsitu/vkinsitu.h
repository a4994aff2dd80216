/* vkinsitu: the in situ visualization API (C99). A simulation fills a configuration, calls
 * vki_initialize once (vki_initialize_mpi, in vkinsitu_mpi.h, for several ranks), hands over its
 * particles (vki_attach_particles for arrays it owns, vki_allocate_particles for buffers vkinsitu
 * owns and the simulation writes), calls vki_visualize every step, and vki_finalize at the end.
 *
 * Nothing here throws or aborts: every function returns a vki_status, and vki_last_error() gives
 * the message of the failed call. Under MPI, vki_initialize_mpi, vki_visualize and vki_finalize
 * are collective, and a failure on one rank is reported on every rank (VKI_ERROR_COLLECTIVE on
 * the ranks that did nothing wrong), so no rank is left waiting. See docs/api.md. */
#ifndef VKINSITU_H
#define VKINSITU_H

#include <stddef.h>
#include <stdint.h>

#if defined(_WIN32)
#define VKI_API
#else
#define VKI_API __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

typedef enum vki_status {
  VKI_OK = 0,
  VKI_ERROR_INVALID_ARGUMENT = 1, /* null pointer, zero size, bad enum value, bad config */
  VKI_ERROR_INVALID_STATE = 2,    /* call out of order, second initialize, use after finalize */
  VKI_ERROR_UNSUPPORTED = 3,      /* valid request this build or device cannot serve */
  VKI_ERROR_OUT_OF_MEMORY = 4,
  VKI_ERROR_IO = 5,         /* config file unreadable, output not writable */
  VKI_ERROR_DEVICE = 6,     /* no usable Vulkan device, device failure */
  VKI_ERROR_COLLECTIVE = 7, /* another rank failed this collective call */
  VKI_ERROR_INTERNAL = 8
} vki_status;

/* Opaque handle. Handles are never reused: a finalized handle stays an error, not a crash. */
typedef struct vki_context vki_context;

typedef enum vki_view {
  VKI_VIEW_ISO = 0, /* auto views fit the bounding box of every rank's particles, each frame */
  VKI_VIEW_FRONT = 1,
  VKI_VIEW_TOP = 2,
  VKI_VIEW_SIDE = 3,
  VKI_VIEW_CAMERA = 4 /* the explicit camera_* fields */
} vki_view;

typedef enum vki_shading {
  VKI_SHADING_FLAT = 0,
  VKI_SHADING_LAMBERT = 1,
  VKI_SHADING_PHONG = 2
} vki_shading;

typedef enum vki_color_by {
  VKI_COLOR_AUTO = 0, /* scalar when every rank holding particles attached a scalar */
  VKI_COLOR_UNIFORM = 1,
  VKI_COLOR_ID = 2,
  VKI_COLOR_SCALAR = 3
} vki_color_by;

typedef enum vki_strategy {
  VKI_STRATEGY_AUTO = 0,
  VKI_STRATEGY_DIRECT_SEND = 1,
  VKI_STRATEGY_BINARY_TREE = 2,
  VKI_STRATEGY_BINARY_SWAP = 3,
  VKI_STRATEGY_RADIX_K = 4
} vki_strategy;

typedef enum vki_codec {
  VKI_CODEC_EXACT = 0,
  VKI_CODEC_SPARSE = 1,
  VKI_CODEC_COMPACT = 2
} vki_codec;

/* Where compositing runs (DESIGN.md): GCG = host-mpi transport + Vulkan combine, GCC = host-mpi
 * + CPU combine, GGG = CUDA combine over the cuda-ipc transport (ranks of one node, also sharing
 * a GPU; each rank combines on the CUDA device current at vki_initialize and renders there;
 * VKI_ERROR_UNSUPPORTED without a CUDA build or device, or across nodes). AUTO is GCG. */
typedef enum vki_pipeline {
  VKI_PIPELINE_AUTO = 0,
  VKI_PIPELINE_GCG = 1,
  VKI_PIPELINE_GCC = 2,
  VKI_PIPELINE_GGG = 3
} vki_pipeline;

#define VKI_PATH_MAX 1024

typedef struct vki_config {
  uint32_t width, height; /* 1..65536 each */
  vki_view view;
  double camera_eye[3], camera_target[3], camera_up[3]; /* VKI_VIEW_CAMERA only */
  double fov_deg;                                       /* vertical, 0 < fov < 180 */
  vki_shading shading;
  vki_color_by color_by;
  uint8_t color[3];       /* uniform colour, RGB */
  uint8_t background[3];  /* RGB */
  int fixed_scalar_range; /* nonzero: use scalar_range; zero: min..max over every rank */
  double scalar_range[2];
  vki_strategy strategy;
  vki_codec codec;
  vki_pipeline pipeline;
  /* PNG written by rank 0 at every rendered step; "{step}" or "{step:06}" (zero-padded to 6)
   * is replaced by the step. Empty: render and composite (no image is decoded), write nothing. */
  char output[VKI_PATH_MAX];
  uint32_t every;  /* vki_visualize renders when step % every == 0; at least 1 */
  char device[64]; /* "auto", "gpu", "cpu" or a device index (see `vkinsitu info`) */
  int validation;  /* nonzero: Khronos validation layer on (also VKINSITU_VALIDATION=1) */
  /* nonzero: rank 0 encodes each PNG on a writer thread while the simulation goes on; a file is
   * complete once the next vki_visualize that writes returns, or vki_finalize, which also report
   * its failure. Zero: the file is complete when vki_visualize returns. */
  int write_in_background;
} vki_config;

/* The defaults: 1024x1024, iso view, fov 40, phong, auto colour (230,150,60) on (26,26,26),
 * auto strategy, exact codec, auto pipeline, output "frame_{step:06}.png", every 1, device
 * "auto", validation off, writes in the calling thread. */
VKI_API vki_config vki_config_default(void);

/* Loads a JSON config file over the defaults (docs/api.md lists the keys). Unknown keys and
 * bad values are VKI_ERROR_INVALID_ARGUMENT naming the file and key; an unreadable file or
 * malformed JSON is VKI_ERROR_IO / VKI_ERROR_INVALID_ARGUMENT. *config is unchanged on error. */
VKI_API vki_status vki_config_load(const char* path, vki_config* config);

/* One rank, no MPI. VKI_ERROR_INVALID_STATE while another context is live in this process. */
VKI_API vki_status vki_initialize(const vki_config* config, vki_context** context);

typedef enum vki_type { VKI_TYPE_NONE = 0, VKI_FLOAT32 = 1, VKI_FLOAT64 = 2 } vki_type;
typedef enum vki_memory { VKI_MEMORY_HOST = 0, VKI_MEMORY_CUDA = 1 } vki_memory;
typedef enum vki_layout { VKI_LAYOUT_SOA = 0, VKI_LAYOUT_AOS = 1 } vki_layout;

/* One per-particle component: element i is at (char*)data + i * stride. stride 0 means tightly
 * packed (the size of type; for xyz, three of them). data NULL and type NONE: absent. */
typedef struct vki_array {
  const void* data;
  vki_type type;
  size_t stride;
} vki_array;

/* Positions either as x, y, z (SoA, or any strided view) or as one xyz array holding x, y, z
 * consecutively (AoS); not both. radius is an array or, with radius.data NULL, constant_radius.
 * scalar is optional. count 0 is valid (a rank holding no particles; pointers may be NULL). */
typedef struct vki_particle_arrays {
  uint64_t count;
  vki_memory memory;
  vki_array x, y, z;
  vki_array xyz;
  vki_array radius;
  double constant_radius;
  vki_array scalar;
} vki_particle_arrays;

/* Uses the arrays at every later vki_visualize (read then; keep them valid until the next
 * attach, allocate or finalize). Replaces any earlier attach or allocation. Local to the rank.
 * VKI_MEMORY_CUDA (copy-in, CUDA builds): device arrays of any type, layout and stride, gathered
 * into vkinsitu's float32 buffers by one kernel at each rendered step, after vki_visualize has
 * waited for the CUDA device; arrays not in CUDA device memory are VKI_ERROR_INVALID_ARGUMENT. */
VKI_API vki_status vki_attach_particles(vki_context* context, const vki_particle_arrays* arrays);

/* Buffers vkinsitu owns and the simulation writes: x, y, z, radius and (with_scalar) scalar,
 * each element i at pointer + i * stride. AoS interleaves x,y,z,radius[,scalar] per particle;
 * SoA gives separate arrays. Host pointers for VKI_MEMORY_HOST. VKI_MEMORY_CUDA (CUDA builds,
 * the Vulkan device being the current CUDA device) gives device pointers into Vulkan memory
 * imported into CUDA, rendered in place (zero copy): VKI_FLOAT32 + VKI_LAYOUT_AOS only
 * (else VKI_ERROR_UNSUPPORTED), x/y/z/radius one float4 per particle (stride 16; (float4*)x
 * is the array), scalar a separate packed float array (stride 4, not `stride`). vki_visualize
 * waits for the CUDA device (cudaDeviceSynchronize) before reading; do not write the buffers
 * while it runs. Positions are absolute (origin 0). The buffers live until the next attach,
 * allocate or finalize; do not free them. See docs/api.md. */
typedef struct vki_particle_buffers {
  void *x, *y, *z, *radius, *scalar;
  size_t stride;
} vki_particle_buffers;
VKI_API vki_status vki_allocate_particles(vki_context* context, uint64_t count, vki_type type,
                                          vki_layout layout, vki_memory memory, int with_scalar,
                                          vki_particle_buffers* buffers);

/* How many of the allocated particles (the first `count`; 0 .. the allocated count) the next
 * vki_visualize calls read: for a rank whose particle count changes, as particles migrate
 * between ranks, without a new allocation. An allocation starts with all of them. Local to the
 * rank. VKI_ERROR_INVALID_STATE unless the particles came from vki_allocate_particles;
 * VKI_ERROR_INVALID_ARGUMENT above the allocated count (the count stays as it was). */
VKI_API vki_status vki_set_particle_count(vki_context* context, uint64_t count);

typedef struct vki_frame_stats {
  int64_t step;
  int rendered; /* nonzero when this step produced a frame (step % every == 0) */
  int ranks;
  /* milliseconds: this rank's render (GPU timestamps where available), composite, gather of
   * particles into the upload (conversion; for VKI_MEMORY_CUDA the copy-in kernel and the GPU
   * bounds reduction, not the wait for the simulation's GPU work), write (root only; with
   * write_in_background, the wait for the previous file and the hand-over), and the whole call */
  double prepare_ms, render_ms, composite_ms, write_ms, total_ms;
  uint64_t bytes_sent, bytes_received; /* this rank, compositing */
  /* summed over every rank: input, skipped (non-finite or bad radius), in view */
  uint64_t particles_input, particles_skipped, particles_in_view;
  /* float32 positions (host VKI_FLOAT32 arrays, and all VKI_MEMORY_CUDA particles, which render
   * from float32 buffers): the float32 spacing at the farthest drawable centre, and that spacing
   * over the mean radius, of the rank where this ratio is largest; both 0 when no rank has float32
   * positions. Above 0.01 the rounding visibly moves sphere edges (docs/api.md, "Precision"). */
  double float32_position_step, float32_step_per_radius;
  uint64_t validation_messages; /* Vulkan validation messages seen so far on this rank */
  char output[VKI_PATH_MAX];    /* the file written at this step ("" if none, or not root) */
} vki_frame_stats;

/* Collective. Every rank passes the same step (checked). stats may be NULL. */
VKI_API vki_status vki_visualize(vki_context* context, int64_t step, vki_frame_stats* stats);

/* Collective. Releases everything; the handle is invalid afterwards (VKI_ERROR_INVALID_STATE). */
VKI_API vki_status vki_finalize(vki_context* context);

/* The message of this thread's last call; "" after a call that returned VKI_OK. */
VKI_API const char* vki_last_error(void);
/* "VKI_OK", "VKI_ERROR_INVALID_ARGUMENT", ...; "unknown status" for other values. */
VKI_API const char* vki_status_name(vki_status status);

#ifdef __cplusplus
}
#endif

#endif /* VKINSITU_H */
