#include "cuda_interop/cuda_aware_mpi.hpp"

#include <mpi.h>
#if __has_include(<mpi-ext.h>)
#include <mpi-ext.h>
#endif

#include <cstring>

#include "cuda_interop/device_transport.hpp"
#include "util/error.hpp"

namespace vki::cuda {
namespace {

std::string mpi_library() {
  char version[MPI_MAX_LIBRARY_VERSION_STRING];
  int length = 0;
  MPI_Get_library_version(version, &length);
  std::string text(version, static_cast<size_t>(length));
  return text.substr(0, text.find_first_of(",\n"));
}

// host-mpi with device pointers: MPI does the device transfers itself.
class CudaAwareMpiTransport : public DeviceTransport {
 public:
  using DeviceTransport::DeviceTransport;
  const char* name() const override { return "cuda-aware-mpi"; }
  composite::Request send(int peer, int tag, std::span<const std::byte> bytes) override {
    return control_.send(peer, tag, bytes);
  }
  composite::Request receive(int peer, int tag, std::span<std::byte> bytes) override {
    return control_.receive(peer, tag, bytes);
  }
  composite::Completion wait_any(std::span<composite::Request> requests) override {
    return control_.wait_any(requests);
  }
};

}  // namespace

std::string mpi_cuda_unsupported_reason() {
#if defined(OMPI_HAVE_MPI_EXT_CUDA)
  if (MPIX_Query_cuda_support() == 1) return "";
  return mpi_library() + " is not CUDA-aware (MPIX_Query_cuda_support() = 0)";
#else
  return mpi_library() + " cannot say whether it is CUDA-aware (no MPIX_Query_cuda_support)";
#endif
}

std::unique_ptr<composite::Transport> open_cuda_aware_mpi_transport(composite::Transport& control) {
  composite::collectively(control, "opening --transport cuda-aware-mpi", [&] {
    VKI_REQUIRE(std::strcmp(control.name(), "host-mpi") == 0, UsageError,
                "cuda-aware-mpi runs over host-mpi, not " << control.name());
    const std::string reason = mpi_cuda_unsupported_reason();
    VKI_REQUIRE(reason.empty(), UsageError,
                "--transport cuda-aware-mpi needs an MPI library that takes device pointers: "
                    << reason << "; use --transport cuda-ipc or nccl");
  });
  return std::make_unique<CudaAwareMpiTransport>(control);
}

}  // namespace vki::cuda
