#include "cuda_interop/gpu_transports.hpp"

#include "cuda_interop/cuda_devices.hpp"
#include "cuda_interop/cuda_ipc_transport.hpp"
#include "cuda_interop/rank_gpus.hpp"
#ifdef VKINSITU_GPU_NCCL
#include "cuda_interop/nccl_transport.hpp"
#endif
#ifdef VKINSITU_GPU_CUDA_AWARE_MPI
#include "cuda_interop/cuda_aware_mpi.hpp"
#endif

namespace vki::cuda {

const char* gpu_transport_names() { return "cuda-ipc | nccl | cuda-aware-mpi"; }

bool is_gpu_transport(const std::string& name) {
  return name == "cuda-ipc" || name == "nccl" || name == "cuda-aware-mpi";
}

std::unique_ptr<composite::Transport> open_gpu_transport(const std::string& name,
                                                         composite::Transport& control) {
  composite::collectively(control, "opening --transport " + name, [&] {
    VKI_REQUIRE(is_gpu_transport(name), UsageError,
                "--transport: expected " << gpu_transport_names() << ", got '" << name << "'");
    const CudaDevices found = cuda_devices();
    VKI_REQUIRE(!found.devices.empty(), UsageError,
                "--transport " << name << " needs a CUDA device: " << found.unavailable_reason);
#ifndef VKINSITU_GPU_NCCL
    VKI_REQUIRE(name != "nccl", UsageError,
                "--transport nccl: this vkinsitu was built without NCCL (nccl.h not found)");
#endif
#ifndef VKINSITU_GPU_CUDA_AWARE_MPI
    VKI_REQUIRE(name != "cuda-aware-mpi", UsageError,
                "--transport cuda-aware-mpi: this vkinsitu was built without MPI");
#endif
  });
#ifdef VKINSITU_GPU_NCCL
  if (name == "nccl") return open_nccl_transport(control);
#endif
#ifdef VKINSITU_GPU_CUDA_AWARE_MPI
  if (name == "cuda-aware-mpi") return open_cuda_aware_mpi_transport(control);
#endif
  const std::string nodes = ranks_on_several_nodes(control);
  if (!nodes.empty()) throw composite::CollectiveError("--transport cuda-ipc: " + nodes);
  const bool one_gpu = ranks_by_gpu(control).size() == 1;
  std::unique_ptr<composite::Transport> ipc;
  composite::collectively(control, "opening --transport cuda-ipc",
                          [&] { ipc = make_cuda_ipc_transport(control, one_gpu); });
  return ipc;
}

}  // namespace vki::cuda
