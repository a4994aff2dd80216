#include "vk/buffer.hpp"

#include <algorithm>
#include <cstring>
#include <utility>

#include "util/parallel.hpp"
#include "vk/check.hpp"
#include "vk/context.hpp"

namespace vki::vk {
namespace {

constexpr VkDeviceSize kStagingChunk = 64ull << 20;

// What new host-visible memory holds when validation is on: a pass that reads what no pass (nor
// the host) wrote then sees these bytes, as an index far outside any buffer, instead of the
// zeros that fresh pages happen to hold. On lavapipe, where CI runs, that is all memory.
constexpr int kPoisonByte = 0xa5;

constexpr VkMemoryPropertyFlags kVisible =
    VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;

// The first memory type allowed by `bits` that has all of `required` and none of `excluded`.
int find_type(const VkPhysicalDeviceMemoryProperties& memory, uint32_t bits,
              VkMemoryPropertyFlags required, VkMemoryPropertyFlags excluded = 0) {
  for (uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
    VkMemoryPropertyFlags flags = memory.memoryTypes[i].propertyFlags;
    if ((bits & (1u << i)) && (flags & required) == required && (flags & excluded) == 0)
      return static_cast<int>(i);
  }
  return -1;
}

int choose_type(const VkPhysicalDeviceMemoryProperties& memory, uint32_t bits,
                MemoryIntent intent) {
  int type = -1;
  switch (intent) {
    case MemoryIntent::DeviceLocal:
    case MemoryIntent::Exportable:
      // Prefer memory the host cannot see (real VRAM); unified devices only have visible memory.
      type = find_type(memory, bits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT,
                       VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT);
      if (type < 0) type = find_type(memory, bits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
      break;
    case MemoryIntent::Upload:
      type = find_type(memory, bits, kVisible);
      break;
    case MemoryIntent::Readback:
      type = find_type(memory, bits, kVisible | VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
      if (type < 0) type = find_type(memory, bits, kVisible);
      break;
  }
  if (type < 0) type = find_type(memory, bits, 0);
  return type;
}

}  // namespace

Buffer::Buffer(Context& context, VkDeviceSize size, MemoryIntent intent)
    : context_(&context), size_(size), intent_(intent) {
  VkDevice device = context.device();
  const DeviceInfo& info = context.info();
  VKI_REQUIRE(size <= info.max_memory_allocation_size, Error,
              "buffer of " << size << " bytes exceeds the device's largest allocation ("
                           << info.max_memory_allocation_size << " bytes)");
  bool exportable = intent == MemoryIntent::Exportable;
  VKI_REQUIRE(!exportable || info.external_memory_fd, Error,
              "exportable memory needs VK_KHR_external_memory_fd, which " << info.name << " lacks");
  try {
    auto external = make<VkExternalMemoryBufferCreateInfo>(
        VK_STRUCTURE_TYPE_EXTERNAL_MEMORY_BUFFER_CREATE_INFO);
    external.handleTypes = VK_EXTERNAL_MEMORY_HANDLE_TYPE_OPAQUE_FD_BIT;
    auto create = make<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO,
                                           exportable ? &external : nullptr);
    create.size = std::max<VkDeviceSize>(size, 16);  // Vulkan forbids empty buffers
    create.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                   VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                   VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;
    create.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    check(vkCreateBuffer(device, &create, nullptr, &buffer_), "vkCreateBuffer");

    VkMemoryRequirements requirements;
    vkGetBufferMemoryRequirements(device, buffer_, &requirements);
    int type = choose_type(context.memory_properties(), requirements.memoryTypeBits, intent);
    VKI_REQUIRE(type >= 0, Error, "no memory type fits a buffer of " << size << " bytes");

    auto export_info =
        make<VkExportMemoryAllocateInfo>(VK_STRUCTURE_TYPE_EXPORT_MEMORY_ALLOCATE_INFO);
    export_info.handleTypes = VK_EXTERNAL_MEMORY_HANDLE_TYPE_OPAQUE_FD_BIT;
    auto flags = make<VkMemoryAllocateFlagsInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO,
                                                 exportable ? &export_info : nullptr);
    flags.flags = VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT;
    auto allocate = make<VkMemoryAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, &flags);
    allocate.allocationSize = requirements.size;
    allocate.memoryTypeIndex = static_cast<uint32_t>(type);
    VkResult r = vkAllocateMemory(device, &allocate, nullptr, &memory_);
    VKI_REQUIRE(r == VK_SUCCESS, Error,
                "vkAllocateMemory of " << requirements.size << " bytes: " << result_name(r));
    allocation_size_ = requirements.size;
    check(vkBindBufferMemory(device, buffer_, memory_, 0), "vkBindBufferMemory");

    VkMemoryPropertyFlags props = context.memory_properties().memoryTypes[type].propertyFlags;
    if ((props & kVisible) == kVisible) {
      check(vkMapMemory(device, memory_, 0, VK_WHOLE_SIZE, 0, &mapped_), "vkMapMemory");
      if (context.validation_enabled()) std::memset(mapped_, kPoisonByte, allocation_size_);
    }

    auto address = make<VkBufferDeviceAddressInfo>(VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO);
    address.buffer = buffer_;
    address_ = vkGetBufferDeviceAddress(device, &address);
  } catch (...) {
    release();
    throw;
  }
}

Buffer::~Buffer() { release(); }

Buffer::Buffer(Buffer&& other) noexcept { *this = std::move(other); }

Buffer& Buffer::operator=(Buffer&& other) noexcept {
  if (this != &other) {
    release();
    context_ = std::exchange(other.context_, nullptr);
    buffer_ = std::exchange(other.buffer_, VK_NULL_HANDLE);
    memory_ = std::exchange(other.memory_, VK_NULL_HANDLE);
    size_ = std::exchange(other.size_, 0);
    allocation_size_ = std::exchange(other.allocation_size_, 0);
    address_ = std::exchange(other.address_, 0);
    mapped_ = std::exchange(other.mapped_, nullptr);
    intent_ = other.intent_;
  }
  return *this;
}

void Buffer::release() {
  if (!context_) return;
  VkDevice device = context_->device();
  if (buffer_) vkDestroyBuffer(device, buffer_, nullptr);
  if (memory_) vkFreeMemory(device, memory_, nullptr);  // unmaps implicitly
  buffer_ = VK_NULL_HANDLE;
  memory_ = VK_NULL_HANDLE;
  mapped_ = nullptr;
  context_ = nullptr;
}

void Buffer::upload(std::span<const std::byte> bytes, VkDeviceSize offset) {
  Buffer staging;
  upload(bytes, staging, offset);
}

void Buffer::upload(std::span<const std::byte> bytes, Buffer& staging, VkDeviceSize offset) {
  upload_generated(
      bytes.size(),
      [&](std::span<std::byte> chunk, VkDeviceSize at) {
        parallel_copy(chunk.data(), bytes.data() + at, chunk.size());
      },
      staging, offset);
}

void Buffer::upload_generated(VkDeviceSize size, const Fill& fill, Buffer& staging,
                              VkDeviceSize offset) {
  VKI_REQUIRE(offset + size <= size_, Error,
              "upload of " << size << " bytes at " << offset << " overruns a buffer of " << size_);
  if (size == 0) return;
  if (mapped_) {
    fill(std::span(static_cast<std::byte*>(mapped_) + offset, size), 0);
    return;
  }
  const VkDeviceSize chunk = std::min<VkDeviceSize>(size, kStagingChunk);
  if (!staging || staging.intent_ != MemoryIntent::Upload || staging.size() < chunk)
    staging = Buffer(*context_, chunk, MemoryIntent::Upload);
  copy_through(staging, offset, size, fill);
}

void Buffer::copy_through(Buffer& staging, VkDeviceSize offset, VkDeviceSize size,
                          const Fill& fill) {
  for (VkDeviceSize done = 0; done < size; done += staging.size()) {
    VkDeviceSize n = std::min<VkDeviceSize>(staging.size(), size - done);
    fill(std::span(static_cast<std::byte*>(staging.mapped()), n), done);
    context_->submit_and_wait([&](VkCommandBuffer cb) {
      VkBufferCopy region{0, offset + done, n};
      vkCmdCopyBuffer(cb, staging.handle(), buffer_, 1, &region);
    });
  }
}

void Buffer::read(std::span<std::byte> bytes, VkDeviceSize offset) const {
  Buffer staging;
  read(bytes, staging, offset);
}

void Buffer::read(std::span<std::byte> bytes, Buffer& staging, VkDeviceSize offset) const {
  VKI_REQUIRE(
      offset + bytes.size() <= size_, Error,
      "read of " << bytes.size() << " bytes at " << offset << " overruns a buffer of " << size_);
  if (bytes.empty()) return;
  if (mapped_) {
    parallel_copy(bytes.data(), static_cast<const std::byte*>(mapped_) + offset, bytes.size());
    return;
  }
  const VkDeviceSize chunk = std::min<VkDeviceSize>(bytes.size(), kStagingChunk);
  if (!staging || staging.intent_ != MemoryIntent::Readback || staging.size() < chunk)
    staging = Buffer(*context_, chunk, MemoryIntent::Readback);
  for (VkDeviceSize done = 0; done < bytes.size(); done += staging.size()) {
    VkDeviceSize n = std::min<VkDeviceSize>(staging.size(), bytes.size() - done);
    context_->submit_and_wait([&](VkCommandBuffer cb) {
      VkBufferCopy region{offset + done, 0, n};
      vkCmdCopyBuffer(cb, buffer_, staging.handle(), 1, &region);
      barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
              VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
    });
    parallel_copy(bytes.data() + done, static_cast<const std::byte*>(staging.mapped()), n);
  }
}

int Buffer::export_fd() const {
  VKI_REQUIRE(intent_ == MemoryIntent::Exportable, Error, "buffer was not created exportable");
  auto get_fd = reinterpret_cast<PFN_vkGetMemoryFdKHR>(
      vkGetDeviceProcAddr(context_->device(), "vkGetMemoryFdKHR"));
  VKI_REQUIRE(get_fd, Error, "vkGetMemoryFdKHR is not available");
  auto info = make<VkMemoryGetFdInfoKHR>(VK_STRUCTURE_TYPE_MEMORY_GET_FD_INFO_KHR);
  info.memory = memory_;
  info.handleType = VK_EXTERNAL_MEMORY_HANDLE_TYPE_OPAQUE_FD_BIT;
  int fd = -1;
  check(get_fd(context_->device(), &info, &fd), "vkGetMemoryFdKHR");
  return fd;
}

void barrier(VkCommandBuffer cb, VkPipelineStageFlags src, VkAccessFlags src_access,
             VkPipelineStageFlags dst, VkAccessFlags dst_access) {
  auto b = make<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
  b.srcAccessMask = src_access;
  b.dstAccessMask = dst_access;
  vkCmdPipelineBarrier(cb, src, dst, 0, 1, &b, 0, nullptr, 0, nullptr);
}

void compute_to_compute_barrier(VkCommandBuffer cb) {
  barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
          VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
          VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
}

}  // namespace vki::vk
