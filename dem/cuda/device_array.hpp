// A typed array in CUDA device memory with one owner (move-only), and the stream-ordered copies
// between it and a host vector that the CUDA backend needs to upload and download its state;
// grow() enlarges it keeping a prefix, for a rank's particle count that changes with migration.
#pragma once

#include <cuda_runtime.h>

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "cuda_interop/cuda_check.hpp"

namespace vki::dem {

template <typename T>
class DeviceArray {
 public:
  DeviceArray() = default;
  explicit DeviceArray(std::size_t count) : count_(count) {
    if (count > 0) VKI_CUDA_CHECK(cudaMalloc(reinterpret_cast<void**>(&data_), bytes()));
  }
  DeviceArray(const DeviceArray&) = delete;
  DeviceArray& operator=(const DeviceArray&) = delete;
  DeviceArray(DeviceArray&& other) noexcept
      : data_(std::exchange(other.data_, nullptr)), count_(std::exchange(other.count_, 0)) {}
  DeviceArray& operator=(DeviceArray&& other) noexcept {
    std::swap(data_, other.data_);
    std::swap(count_, other.count_);
    return *this;
  }
  ~DeviceArray() {
    if (data_ != nullptr) cudaFree(data_);  // nothing to report from a destructor
  }

  T* data() const { return data_; }
  std::size_t size() const { return count_; }
  std::size_t bytes() const { return count_ * sizeof(T); }

  // The host vector must hold size() values.
  void upload(const std::vector<T>& host, cudaStream_t stream) {
    VKI_REQUIRE(host.size() == count_, Error,
                "dem: uploading " << host.size() << " values into a device array of " << count_);
    if (count_ == 0) return;
    VKI_CUDA_CHECK(cudaMemcpyAsync(data_, host.data(), bytes(), cudaMemcpyHostToDevice, stream));
  }
  // The first `count` values into host (resized); there once the stream has synchronized.
  void download(std::vector<T>& host, std::size_t count, cudaStream_t stream) const {
    VKI_REQUIRE(count <= count_, Error,
                "dem: downloading " << count << " values from a device array of " << count_);
    host.resize(count);
    if (count == 0) return;  // an empty rank: no copy from a possibly null array
    VKI_CUDA_CHECK(
        cudaMemcpyAsync(host.data(), data_, count * sizeof(T), cudaMemcpyDeviceToHost, stream));
  }
  void download(std::vector<T>& host, cudaStream_t stream) const { download(host, count_, stream); }
  // Reallocates for `count` values (not fewer than now) keeping the first `keep`; the rest of
  // the new array is undefined. Stream-ordered copy; the old memory is freed after it.
  void grow(std::size_t count, std::size_t keep, cudaStream_t stream) {
    if (count <= count_) return;
    DeviceArray bigger(count);
    if (const std::size_t kept = std::min(keep, count_); kept > 0) {
      VKI_CUDA_CHECK(
          cudaMemcpyAsync(bigger.data_, data_, kept * sizeof(T), cudaMemcpyDeviceToDevice, stream));
    }
    VKI_CUDA_CHECK(cudaStreamSynchronize(stream));  // before cudaFree of the old array
    *this = std::move(bigger);
  }

 private:
  T* data_ = nullptr;
  std::size_t count_ = 0;
};

}  // namespace vki::dem
