// Buffers created by intent. Every buffer carries a device address (shaders reach buffers through
// addresses in push constants, never through descriptor sets), and memory is chosen for how the
// buffer is used:
//   DeviceLocal  — GPU-only working memory (key images, particle arrays);
//   Upload       — host-visible, written by the CPU and read once by the GPU;
//   Readback     — host-visible and host-cached, written by the GPU and read by the CPU;
//   Exportable   — device-local and exportable as an opaque fd for CUDA to import.
// On unified-memory devices (lavapipe) DeviceLocal memory is host-visible too, and upload() and
// read() skip the staging copy.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <span>

namespace vki::vk {

class Context;

enum class MemoryIntent { DeviceLocal, Upload, Readback, Exportable };

class Buffer {
 public:
  Buffer() = default;
  Buffer(Context& context, VkDeviceSize size, MemoryIntent intent);
  ~Buffer();
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&& other) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  VkDeviceAddress address() const { return address_; }
  bool host_visible() const { return mapped_ != nullptr; }
  void* mapped() const { return mapped_; }  // null unless host-visible
  explicit operator bool() const { return buffer_ != VK_NULL_HANDLE; }

  // Copies bytes into / out of the buffer at `offset`, through a staging buffer if needed.
  void upload(std::span<const std::byte> bytes, VkDeviceSize offset = 0);
  // The same through `staging`, an Upload buffer the caller keeps between uploads (replaced
  // when it is not one, or too small), as `read` below.
  void upload(std::span<const std::byte> bytes, Buffer& staging, VkDeviceSize offset = 0);
  // Writes `size` bytes from `offset` on by calling fill(chunk, offset of the chunk in those
  // bytes) over consecutive chunks that lie straight in mapped memory or in `staging` (kept as
  // above), so large arrays are produced in place, never copied whole first.
  using Fill = std::function<void(std::span<std::byte> chunk, VkDeviceSize offset)>;
  void upload_generated(VkDeviceSize size, const Fill& fill, Buffer& staging,
                        VkDeviceSize offset = 0);
  void read(std::span<std::byte> bytes, VkDeviceSize offset = 0) const;
  // The same through `staging`, kept by the caller between reads (replaced when it is not a
  // large enough Readback buffer): allocating pinned host memory per frame costs more than the
  // copy.
  void read(std::span<std::byte> bytes, Buffer& staging, VkDeviceSize offset = 0) const;

  // A new fd for the memory (the caller owns it); Exportable buffers only.
  int export_fd() const;
  VkDeviceSize allocation_size() const { return allocation_size_; }

 private:
  void release();
  // Fills `staging` chunk by chunk and copies each to `offset` onwards on the GPU.
  void copy_through(Buffer& staging, VkDeviceSize offset, VkDeviceSize size, const Fill& fill);

  Context* context_ = nullptr;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  VkDeviceSize allocation_size_ = 0;
  VkDeviceAddress address_ = 0;
  void* mapped_ = nullptr;
  MemoryIntent intent_ = MemoryIntent::DeviceLocal;
};

// Grows `buffer` to hold at least `bytes`, replacing it; its contents are not kept.
inline void reserve(Context& context, Buffer& buffer, VkDeviceSize bytes, MemoryIntent intent) {
  if (!buffer || buffer.size() < bytes) buffer = Buffer(context, bytes, intent);
}

// Orders transfer writes (fills, copies) before compute reads and writes, and compute writes
// before later compute or transfer work: the only hazards vkinsitu's passes have.
void barrier(VkCommandBuffer cb, VkPipelineStageFlags src, VkAccessFlags src_access,
             VkPipelineStageFlags dst, VkAccessFlags dst_access);
void compute_to_compute_barrier(VkCommandBuffer cb);

}  // namespace vki::vk
