// One in situ session: what a vki_context is. It owns the transport (MPI, or one local rank),
// the Vulkan device and rasterizer, and the particles the simulation attached or had allocated,
// and renders sort-last frames at the steps the configuration asks for.
#pragma once

#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "composite/transport.hpp"
#include "insitu/api_error.hpp"
#include "insitu/config.hpp"
#include "insitu/particle_input.hpp"
#include "render/compute_rasterizer.hpp"
#include "util/background_job.hpp"
#include "vk/context.hpp"

namespace vki::insitu {

class CudaParticles;  // insitu/cuda_particles.hpp, CUDA builds only

class Session {
 public:
  // Collective: checks the configuration on every rank, agrees that every rank has the same,
  // and opens the device. `call_error` (or null) is a problem with the call found before (a null
  // argument, a second initialize): it fails every rank. Throws ApiError.
  Session(std::shared_ptr<composite::Transport> transport, const vki_config* config,
          const ApiError* call_error);
  ~Session();

  // Local to the rank. A failed attach leaves no particles attached, so the next visualize fails
  // on every rank instead of rendering stale data.
  void attach(const vki_particle_arrays* arrays);
  vki_particle_buffers allocate(uint64_t count, int type, int layout, int memory, bool with_scalar);
  // How many of the allocated particles visualize reads (vki_set_particle_count).
  void set_particle_count(uint64_t count);

  // Collective. `call_error` as for the constructor (a bad handle on this rank, found while
  // another rank's call is valid). Throws ApiError; fills `stats` when it returns.
  void visualize(int64_t step, const ApiError* call_error, vki_frame_stats& stats);

  // Collective agreement that every rank finalizes; throws ApiError if any cannot.
  void agree_finalize(const ApiError* call_error);
  // Collective, after agree_finalize: waits for the last background write. Its failure is
  // returned, not thrown, so that vki_finalize releases the context either way.
  std::optional<ApiError> finish_writes();

 private:
  void render_frame(int64_t step, vki_frame_stats& stats);
  void attach_cuda(const vki_particle_arrays& arrays);
  bool ids_need_host_copy() const;
  void finish_background_write();
  std::vector<uint32_t> take_spare_rgba();
  void keep_spare_rgba(std::vector<uint32_t> rgba);

  std::shared_ptr<composite::Transport> transport_;
  Settings settings_;
  std::unique_ptr<vk::Context> context_;
  std::unique_ptr<ComputeRasterizer> rasterizer_;
  composite::SortLastWorkspace workspace_;  // every frame's composite memory (before context_ goes)
  // Pipeline ggg: the CUDA device it combines on (made current on the thread of each frame), the
  // CUDA combine (its shared key buffers go before context_) and the cuda-ipc transport its
  // messages take (controlled over transport_).
  int cuda_device_ = -1;
  composite::KeyCompositor cuda_compositor_;
  std::unique_ptr<composite::Transport> gpu_transport_;
  std::unique_ptr<ParticleBuffers> buffers_;
  std::optional<vki_particle_arrays> arrays_;  // what visualize reads
  uint64_t allocated_ = 0;                     // particles allocate() made room for; 0: attached
  // Particles in CUDA memory: allocated there (zero copy) or gathered from arrays_ (copy-in).
  // shared_ptr: the type is complete only in CUDA builds.
  std::shared_ptr<CudaParticles> cuda_;
  bool cuda_copy_in_ = false;
  // A written frame's RGBA vector, kept for the next frame's pixels (render_sort_last's
  // rgba_storage); the writer thread hands it back, so it is declared before writer_.
  std::mutex spare_rgba_mutex_;
  std::vector<uint32_t> spare_rgba_;
  std::optional<BackgroundJob> writer_;     // write_in_background: encodes the root's PNGs
  std::exception_ptr pending_write_error_;  // a background write's, not yet reported
  std::string attach_error_;                // why nothing is attached, after a failed attach
  Particles particles_;                     // reused between frames
};

}  // namespace vki::insitu
