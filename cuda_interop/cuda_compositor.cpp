#include "cuda_interop/cuda_compositor.hpp"

#include <map>
#include <memory>
#include <mutex>

#include "cuda_interop/cuda_key_image.hpp"
#include "cuda_interop/shared_keys.hpp"

namespace vki::cuda {

namespace {

// One shared key buffer per rendered key buffer: virtual ranks (threads of the local transport)
// share the compositor but each renders into its own keys.
struct SharedBuffers {
  std::mutex mutex;
  std::map<const vk::Buffer*, std::unique_ptr<SharedKeyBuffer>> by_keys;
};

}  // namespace

composite::KeyCompositor cuda_compositor(vk::Context& context) {
  auto shared = std::make_shared<SharedBuffers>();
  composite::KeyCompositor compositor;
  compositor.name = "cuda";
  compositor.run = [&context, shared](composite::Transport& transport, vk::Buffer& keys,
                                      uint32_t width, uint32_t height,
                                      const composite::CompositeOptions& options,
                                      composite::CompositeBuffers& buffers, bool empty) {
    std::unique_ptr<SharedKeyBuffer>* slot;
    {
      std::lock_guard lock(shared->mutex);
      slot = &shared->by_keys[&keys];
    }
    std::unique_ptr<SharedKeyBuffer>& buffer = *slot;  // only this rank touches it
    if (!buffer || buffer->width() != width || buffer->height() != height)
      buffer = std::make_unique<SharedKeyBuffer>(context, width, height);
    buffer->copy_from(keys);
    composite::CompositeStats stats;
    {
      CudaKeyImage image(buffer->keys(), width, height);  // synchronizes its work when done
      stats = composite::run_composite(transport, image, options, buffers, empty);
    }
    buffer->copy_to(keys);
    return stats;
  };
  return compositor;
}

}  // namespace vki::cuda
