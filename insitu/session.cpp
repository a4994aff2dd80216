#include "insitu/session.hpp"

#include <chrono>
#include <cstring>
#include <numeric>
#include <utility>

#include "composite/scene_summary.hpp"
#include "composite/sort_last.hpp"
#include "insitu/config_file.hpp"
#include "io/png_writer.hpp"
#include "util/clock.hpp"
#ifdef VKINSITU_HAVE_CUDA
#include "cuda_interop/cuda_compositor.hpp"
#include "cuda_interop/cuda_ipc_transport.hpp"
#include "cuda_interop/rank_gpus.hpp"
#include "cuda_interop/vulkan_device.hpp"
#include "insitu/cuda_particles.hpp"
#endif

namespace vki::insitu {
namespace {

// agree_same, with a disagreement reported as the caller's bad argument on every rank.
void agree_same(composite::Transport& t, const std::string& call, const std::string& what,
                const std::string& description) {
  try {
    composite::agree_same(t, what, description);
  } catch (const composite::CollectiveError& e) {
    throw ApiError(VKI_ERROR_INVALID_ARGUMENT, call + ": " + e.what());
  }
}

void write_png(const std::string& path, const std::vector<uint32_t>& rgba, uint32_t width,
               uint32_t height) {
  write_png_rgba8(path, reinterpret_cast<const uint8_t*>(rgba.data()), width, height);
}

#ifdef VKINSITU_HAVE_CUDA
// Pipeline ggg combines on the CUDA device current at vki_initialize (the simulation's choice),
// and Vulkan renders on the same GPU: "auto" and "gpu" become its UUID (so VKINSITU_DEVICE does
// not apply), any other 'device' must name it.
int use_current_cuda_device(vk::ContextOptions& device) {
  if (cuda::cuda_device_count() == 0)
    throw ApiError(VKI_ERROR_UNSUPPORTED,
                   "'pipeline' ggg combines with CUDA, which finds no device here; use gcg or gcc");
  const int cuda_device = cuda::current_device();
  if (device.device == "auto" || device.device == "gpu")
    device.device = cuda::vulkan_device_request(cuda_device);
  return cuda_device;
}

void require_vulkan_on(const vk::Context& context, int cuda_device) {
  const std::string mismatch = cuda::vulkan_device_mismatch(context.info(), cuda_device);
  if (!mismatch.empty())
    throw ApiError(VKI_ERROR_UNSUPPORTED,
                   "'pipeline' ggg: " + mismatch + "; set 'device' to \"auto\"");
}

// The CUDA runtime's current device is per thread, and a frame's call may come from another.
void make_cuda_device_current(int device) {
  try {
    cuda::make_current(device);
  } catch (const std::exception& e) {
    throw ApiError(VKI_ERROR_DEVICE, e.what());
  }
}

#endif

void copy_text(char (&field)[VKI_PATH_MAX], const std::string& text) {
  std::strncpy(field, text.c_str(), VKI_PATH_MAX - 1);
  field[VKI_PATH_MAX - 1] = '\0';
}

}  // namespace

Session::Session(std::shared_ptr<composite::Transport> transport, const vki_config* config,
                 const ApiError* call_error)
    : transport_(std::move(transport)) {
  composite::Transport& t = *transport_;
  agreed_step(t, "vki_initialize: checking the configuration", VKI_ERROR_INVALID_ARGUMENT,
              VKI_ERROR_INTERNAL, [&] {
                if (call_error) throw *call_error;
                settings_ = check_config(*config);
              });
  // The device may differ between ranks (one GPU each); everything else must not.
  vki_config shared = *config;
  std::strcpy(shared.device, "");
  shared.validation = 0;
  agree_same(t, "vki_initialize", "the configuration", describe_config(shared));
  agreed_step(t, "vki_initialize: opening the devices", VKI_ERROR_DEVICE, VKI_ERROR_DEVICE, [&] {
    if (settings_.write_in_background) writer_.emplace();
#ifdef VKINSITU_HAVE_CUDA
    if (settings_.cuda_combine) cuda_device_ = use_current_cuda_device(settings_.device);
#endif
    context_ = std::make_unique<vk::Context>(settings_.device);
    rasterizer_ = std::make_unique<ComputeRasterizer>(*context_);
#ifdef VKINSITU_HAVE_CUDA
    if (settings_.cuda_combine) {
      require_vulkan_on(*context_, cuda_device_);
      cuda_compositor_ = cuda::cuda_compositor(*context_);
    }
#endif
    const uint64_t pixels = uint64_t{settings_.width} * settings_.height;
    if (pixels > rasterizer_->max_pixels())
      throw ApiError(VKI_ERROR_UNSUPPORTED,
                     "'image_size' " + std::to_string(settings_.width) + "x" +
                         std::to_string(settings_.height) + " exceeds what " +
                         context_->info().name + " renders in one key buffer (" +
                         std::to_string(rasterizer_->max_pixels()) + " pixels)");
  });
#ifdef VKINSITU_HAVE_CUDA
  if (settings_.cuda_combine) {
    const std::string nodes = cuda::ranks_on_several_nodes(t);
    if (!nodes.empty())
      throw ApiError(VKI_ERROR_UNSUPPORTED, "vki_initialize: 'pipeline' ggg runs over cuda-ipc: " +
                                                nodes + "; use gcg or gcc");
    const bool one_gpu = cuda::ranks_by_gpu(t).size() == 1;
    agreed_step(t, "vki_initialize: opening cuda-ipc", VKI_ERROR_DEVICE, VKI_ERROR_DEVICE,
                [&] { gpu_transport_ = cuda::make_cuda_ipc_transport(t, one_gpu); });
  }
#endif
}

Session::~Session() = default;

void Session::attach(const vki_particle_arrays* arrays) {
  buffers_.reset();
  arrays_.reset();
  allocated_ = 0;
  try {
    if (!arrays) throw ApiError(VKI_ERROR_INVALID_ARGUMENT, "arrays is NULL");
    check_arrays(*arrays);
    attach_cuda(*arrays);
    arrays_ = *arrays;
    attach_error_.clear();
  } catch (const std::exception& e) {
    cuda_.reset();
    attach_error_ = e.what();
    throw;
  }
}

// Copy-in: CUDA arrays are gathered into shared buffers, kept while they are big enough. A rank
// with no particles needs none (its arrays are never read).
void Session::attach_cuda(const vki_particle_arrays& arrays) {
  if (raw_enum(arrays.memory) != VKI_MEMORY_CUDA || arrays.count == 0) {
    cuda_.reset();
    return;
  }
#ifdef VKINSITU_HAVE_CUDA
  const bool scalar = arrays.scalar.data != nullptr;
  if (!cuda_ || cuda_->capacity() < arrays.count || cuda_->has_scalar() != scalar) {
    cuda_.reset();  // before the new one: device memory may not hold both
    cuda_ = std::make_shared<CudaParticles>(*context_, arrays.count, scalar);
  }
  check_cuda_arrays(arrays);  // after: without a CUDA device, that is the error to report
  cuda_copy_in_ = true;
#endif
}

vki_particle_buffers Session::allocate(uint64_t count, int type, int layout, int memory,
                                       bool with_scalar) {
  buffers_.reset();
  arrays_.reset();
  cuda_.reset();
  allocated_ = 0;
  try {
    check_allocation(count, type, layout, memory);
    if (memory == VKI_MEMORY_CUDA) {
#ifdef VKINSITU_HAVE_CUDA
      if (type != VKI_FLOAT32 || layout != VKI_LAYOUT_AOS)
        throw ApiError(VKI_ERROR_UNSUPPORTED,
                       "vki_allocate_particles: VKI_MEMORY_CUDA buffers are VKI_FLOAT32 "
                       "VKI_LAYOUT_AOS (x, y, z, radius as one float4 per particle, the layout "
                       "the renderer reads in place); for other types or layouts keep your own "
                       "device arrays and pass them to vki_attach_particles (copy-in)");
      cuda_ = std::make_shared<CudaParticles>(*context_, count, with_scalar);
      cuda_copy_in_ = false;
      arrays_ = vki_particle_arrays{};
      arrays_->count = count;
      arrays_->memory = VKI_MEMORY_CUDA;
      attach_error_.clear();
      allocated_ = count;
      return cuda_->pointers();
#endif
    }
    buffers_ = std::make_unique<ParticleBuffers>(count, type, layout, memory, with_scalar);
  } catch (const std::exception& e) {
    cuda_.reset();
    arrays_.reset();
    attach_error_ = e.what();
    throw;
  }
  arrays_ = buffers_->arrays();
  attach_error_.clear();
  allocated_ = count;
  return buffers_->pointers();
}

void Session::set_particle_count(uint64_t count) {
  if (allocated_ == 0 || !arrays_)
    throw ApiError(VKI_ERROR_INVALID_STATE,
                   "vki_set_particle_count: no allocated particles (it sets how many of "
                   "vki_allocate_particles' buffers are read; attached arrays carry their own "
                   "count)");
  if (count > allocated_)
    throw ApiError(VKI_ERROR_INVALID_ARGUMENT, "vki_set_particle_count: " + std::to_string(count) +
                                                   " particles, but the buffers hold " +
                                                   std::to_string(allocated_));
  arrays_->count = count;
}

void Session::visualize(int64_t step, const ApiError* call_error, vki_frame_stats& stats) {
  composite::Transport& t = *transport_;
  agreed_step(t, "vki_visualize: checking the call", VKI_ERROR_INVALID_ARGUMENT, VKI_ERROR_INTERNAL,
              [&] {
                if (call_error) throw *call_error;
                VKI_REQUIRE(step >= 0, UsageError, "step must be at least 0, got " << step);
#ifdef VKINSITU_HAVE_CUDA
                if (cuda_device_ >= 0) make_cuda_device_current(cuda_device_);
#endif
                if (arrays_) return;
                throw ApiError(
                    VKI_ERROR_INVALID_STATE,
                    attach_error_.empty()
                        ? "no particles attached: call vki_attach_particles or "
                          "vki_allocate_particles first"
                        : "no particles attached: the last attach failed (" + attach_error_ + ")");
              });
  agree_same(t, "vki_visualize", "the step", std::to_string(step));
  stats.step = step;
  stats.ranks = t.size();
  if (step % settings_.every == 0) render_frame(step, stats);
  stats.validation_messages = context_->validation_messages();
}

void Session::render_frame(int64_t step, vki_frame_stats& stats) {
  composite::Transport& t = *transport_;
  const Clock::time_point wait_start = Clock::now();
  if (writer_) finish_background_write();
  const double wait_ms = ms_since(wait_start);
#ifdef VKINSITU_HAVE_CUDA
  // The simulation's CUDA work is not vkinsitu's time: wait for it before the clock starts.
  if (cuda_)
    agreed_step(t, "vki_visualize: waiting for the CUDA device", VKI_ERROR_INVALID_ARGUMENT,
                VKI_ERROR_DEVICE, [&] { cuda_->wait_for_writes(); });
#endif
  const Clock::time_point prepare_start = Clock::now();
  composite::LocalSummary local;
  bool shared = false;  // render the CUDA buffers in place
  agreed_step(t, "vki_visualize: reading the particles", VKI_ERROR_INVALID_ARGUMENT,
              VKI_ERROR_INTERNAL, [&] {
#ifdef VKINSITU_HAVE_CUDA
                if (cuda_) {
                  local = cuda_->prepare(cuda_copy_in_ ? arrays_ : std::nullopt, arrays_->count);
                  shared = !ids_need_host_copy();
                  if (!shared) particles_ = cuda_->read(arrays_->count);
                }
#endif
                if (!cuda_) {
                  read_particles(*arrays_, particles_);
                  local = composite::summarize_local(particles_);
                }
                VKI_REQUIRE(settings_.color_auto || settings_.style.color_by != ColorBy::Scalar ||
                                local.count == 0 || local.has_scalar,
                            UsageError,
                            "'color_by' is scalar but the attached particles have no scalar");
              });
  const composite::SceneSummary scene = composite::agree_scene(t, local);
  FrameRequest request;
  agreed_step(t, "vki_visualize: setting up the frame", VKI_ERROR_INVALID_ARGUMENT,
              VKI_ERROR_INTERNAL, [&] {
                composite::require_32bit_numbering(scene);
                request.width = settings_.width;
                request.height = settings_.height;
                request.style = settings_.style;
                composite::resolve_colors(request.style, settings_.color_auto, scene);
                request.camera = settings_.auto_view
                                     ? fit_view(*settings_.auto_view, scene.bounds, request.width,
                                                request.height, settings_.camera.fov_y_deg)
                                     : settings_.camera;
                camera_basis(request.camera, request.width, request.height);
              });
  if (t.size() > 1 && !shared) {
    particles_.global_index.resize(particles_.size());
    std::iota(particles_.global_index.begin(), particles_.global_index.end(),
              static_cast<uint32_t>(scene.first_index));
  }
  stats.prepare_ms = ms_since(prepare_start);

  const bool writes = t.rank() == settings_.sort_last.composite.root && !settings_.output.empty();
  composite::SortLastOptions options = settings_.sort_last;
  if (cuda_compositor_.run) options.compositor = cuda_compositor_;
  // Pixels nobody writes are neither decoded nor read back; the background writer reads its
  // own off the device.
  options.decode = writes;
  if (writer_ || !writes) options.rgba_readback = Readback::Later;
  composite::Transport& messages = gpu_transport_ ? *gpu_transport_ : t;
  const auto rgba_storage = [&] {
    return options.rgba_readback == Readback::Now ? take_spare_rgba() : std::vector<uint32_t>{};
  };
  composite::SortLastFrame out;
  try {
#ifdef VKINSITU_HAVE_CUDA
    if (shared)
      cuda_->render(arrays_->count, request.style.scalar_range.value_or(std::pair{0.0, 1.0}),
                    [&](const SharedSpheres& spheres) {
                      out =
                          composite::render_sort_last(messages, *context_, *rasterizer_, spheres,
                                                      request, options, workspace_, rgba_storage());
                    });
    else
#endif
      out = composite::render_sort_last(messages, *context_, *rasterizer_, particles_, request,
                                        options, workspace_, rgba_storage());
  } catch (const std::exception& e) {
    // Agreed failures arrive as CollectiveError; anything else is this rank's device failing.
    throw ApiError(status_of(e, VKI_ERROR_INVALID_ARGUMENT, VKI_ERROR_DEVICE),
                   std::string("vki_visualize: rendering: ") + e.what());
  }
  const composite::RankReport& mine = out.ranks.at(size_t(t.rank()));
  stats.rendered = 1;
  stats.render_ms = mine.render_ms;
  stats.composite_ms = mine.composite_ms;
  stats.bytes_sent = mine.bytes_sent;
  stats.bytes_received = mine.bytes_received;
  stats.particles_input = out.totals.input;
  stats.particles_skipped = out.totals.skipped;
  stats.particles_in_view = out.totals.in_view();
  if (scene.float32) {
    stats.float32_position_step = scene.float32->position_step;
    stats.float32_step_per_radius = scene.float32->step_per_radius();
  }

  const Clock::time_point write_start = Clock::now();
  const std::string path = writes ? settings_.output.path(step) : "";
  agreed_step(t, "vki_visualize: writing the image", VKI_ERROR_IO, VKI_ERROR_IO, [&] {
    if (writes && !writer_) {
      write_png(path, out.frame.rgba, out.frame.width, out.frame.height);
      keep_spare_rgba(std::move(out.frame.rgba));
    }
    // The RGBA readback and the encoding both happen on the writer thread, while the
    // simulation steps on; the next frame waits for them before it decodes.
    if (writes && writer_)
      writer_->post([this, path, w = out.frame.width, h = out.frame.height] {
        std::vector<uint32_t> rgba = take_spare_rgba();
        rasterizer_->read_rgba(rgba);
        write_png(path, rgba, w, h);
        keep_spare_rgba(std::move(rgba));
      });
    if (pending_write_error_) std::rethrow_exception(std::exchange(pending_write_error_, nullptr));
  });
  stats.write_ms = writes ? wait_ms + ms_since(write_start) : 0;
  copy_text(stats.output, path);
}

// The previous frame's background write reads the device pixels the next frame decodes into:
// it ends first. Its failure is kept, and reported once the next frame is handed over, so one
// failed file costs one file.
void Session::finish_background_write() {
  try {
    writer_->wait();
  } catch (...) {
    pending_write_error_ = std::current_exception();
  }
}

std::vector<uint32_t> Session::take_spare_rgba() {
  std::lock_guard lock(spare_rgba_mutex_);
  return std::exchange(spare_rgba_, {});
}

void Session::keep_spare_rgba(std::vector<uint32_t> rgba) {
  std::lock_guard lock(spare_rgba_mutex_);
  if (rgba.capacity() > spare_rgba_.capacity()) spare_rgba_ = std::move(rgba);
}

// The shared path numbers particles by local index; ID colours under MPI need global ones, so
// those frames read the particles back and render them as host particles with global indices.
bool Session::ids_need_host_copy() const {
  return transport_->size() > 1 && !settings_.color_auto && settings_.style.color_by == ColorBy::Id;
}

void Session::agree_finalize(const ApiError* call_error) {
  agreed_step(*transport_, "vki_finalize", VKI_ERROR_INVALID_ARGUMENT, VKI_ERROR_INTERNAL, [&] {
    if (call_error) throw *call_error;
  });
}

std::optional<ApiError> Session::finish_writes() {
  try {
    agreed_step(*transport_, "vki_finalize: writing the last image", VKI_ERROR_IO, VKI_ERROR_IO,
                [&] {
                  if (writer_) writer_->wait();
                  if (pending_write_error_)
                    std::rethrow_exception(std::exchange(pending_write_error_, nullptr));
                });
  } catch (const ApiError& e) {
    return e;
  }
  return std::nullopt;
}

}  // namespace vki::insitu
