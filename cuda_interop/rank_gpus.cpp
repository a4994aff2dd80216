#include "cuda_interop/rank_gpus.hpp"

#include <array>
#include <cstring>

#include "cuda_interop/cuda_check.hpp"
#include "vk/device_info.hpp"

namespace vki::cuda {
namespace {

std::string current_device_uuid() {
  int device = 0;
  VKI_CUDA_CHECK(cudaGetDevice(&device));
  cudaDeviceProp prop{};
  VKI_CUDA_CHECK(cudaGetDeviceProperties(&prop, device));
  std::array<uint8_t, 16> uuid{};
  std::memcpy(uuid.data(), prop.uuid.bytes, uuid.size());
  return vk::uuid_string(uuid);
}

}  // namespace

std::map<std::string, std::vector<int>> ranks_by_gpu(composite::Transport& control) {
  std::string mine;
  composite::collectively(control, "finding each rank's GPU",
                          [&] { mine = current_device_uuid(); });
  std::map<std::string, std::vector<int>> ranks_of;
  const std::vector<std::string> all = control.all_gather(mine);
  for (size_t r = 0; r < all.size(); ++r) ranks_of[all[r]].push_back(static_cast<int>(r));
  return ranks_of;
}

}  // namespace vki::cuda
