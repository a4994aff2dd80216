// Where a rank's key image lives while it is composited, and how regions of it are read, min-
// combined and overwritten: the combine backend. CpuKeyImage keeps the keys in host memory
// (the reference, and GCC's CPU combine); VulkanKeyImage (vulkan_key_image.hpp) keeps them in the
// device buffer they were rendered into, so only the regions a round sends are read back.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "composite/codec.hpp"
#include "composite/schedule.hpp"

namespace vki::composite {

// How one combine backend makes and consumes a round's messages. The executor encodes host
// messages itself; a backend whose keys live in device memory provides a store of device
// messages for the GPU transports (Transport::memory() == Device), so keys never cross to the
// host. Buffers stay valid until end_round(); each receive buffer is its own device allocation,
// because cuda-ipc exports it by handle (cudaIpcGetMemHandle names whole allocations).
class MessageStore {
 public:
  virtual ~MessageStore() = default;
  // Room for one received message of at most `bytes`.
  virtual std::span<std::byte> receive_buffer(size_t bytes) = 0;
  // The message that sends `region`: empty when `skip_background` and it is all background.
  virtual std::span<const std::byte> encode(Region region, const PixelCodec& codec,
                                            bool skip_background) = 0;
  // Decodes a received message (in a receive_buffer) into `region`: min-combined or copied.
  virtual void receive(Region region, std::span<const std::byte> message, const PixelCodec& codec,
                       ReceiveMode mode) = 0;
  virtual void end_round() = 0;  // the round's buffers may be reused
};

class KeyImage {
 public:
  virtual ~KeyImage() = default;
  virtual uint32_t width() const = 0;
  virtual uint32_t height() const = 0;
  virtual const char* backend() const = 0;

  // Copies the keys of `region` out (to be encoded and sent).
  virtual void read(Region region, std::span<uint64_t> out) = 0;
  // Decodes one received message into `region`: min-combined or overwritten (gather).
  virtual void receive(Region region, std::span<const std::byte> message, const PixelCodec& codec,
                       ReceiveMode mode) = 0;
  // Applies the codec's lossy projection to the whole image (compact only).
  virtual void quantize(const PixelCodec& codec) = 0;
  // All finite depths, for the compact codec's agreed range.
  virtual DepthRange depth_range() = 0;
  // Messages in the image's device memory, for GPU transports; nullptr where the keys do not
  // live in device memory (cpu, vulkan).
  virtual std::unique_ptr<MessageStore> device_messages() { return nullptr; }

  uint64_t pixels(Region region) const { return uint64_t{region.rows()} * width(); }
};

class CpuKeyImage : public KeyImage {
 public:
  CpuKeyImage(uint32_t width, uint32_t height, std::vector<uint64_t> keys);
  uint32_t width() const override { return width_; }
  uint32_t height() const override { return height_; }
  const char* backend() const override { return "cpu"; }
  void read(Region region, std::span<uint64_t> out) override;
  void receive(Region region, std::span<const std::byte> message, const PixelCodec& codec,
               ReceiveMode mode) override;
  void quantize(const PixelCodec& codec) override;
  DepthRange depth_range() override;

  const std::vector<uint64_t>& keys() const { return keys_; }
  std::vector<uint64_t> release_keys() { return std::move(keys_); }  // leaves the image unusable

 private:
  std::span<uint64_t> span(Region region);
  uint32_t width_, height_;
  std::vector<uint64_t> keys_;
};

}  // namespace vki::composite
