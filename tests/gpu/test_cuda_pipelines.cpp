// The pipeline modes on virtual ranks sharing the GPU: GCG (the CUDA compositor) and GCC (CPU
// combine) give the same image as the single-rank render, bit for bit, for every codec that is
// lossless, and the same image as each other for compact. Skipped without a CUDA device.
#include <mutex>

#include "composite/local_transport.hpp"
#include "composite/partition.hpp"
#include "composite/sort_last.hpp"
#include "cuda_interop/cuda_compositor.hpp"
#include "io/generators.hpp"
#include "tests/gpu/gpu_test.hpp"

namespace vki::test {
namespace {

using namespace composite;

FrameRequest make_request(const Particles& p) {
  FrameRequest r;
  r.width = 67;
  r.height = 45;
  r.camera = fit_view(View::Iso, particle_bounds(p), r.width, r.height);
  r.want_rgba = r.want_depth = r.want_ids = true;
  r.style.color_by = ColorBy::Id;
  return r;
}

Frame composite_frame(const Particles& all, const FrameRequest& request, int ranks,
                      const SortLastOptions& options) {
  Frame root;
  std::mutex mutex;
  run_local_ranks(ranks, [&](Transport& t) {
    ComputeRasterizer rasterizer(cuda_vulkan_context());
    Particles share = take_share(all, Partition::SlabX, t.rank(), ranks);
    SortLastWorkspace workspace;
    SortLastFrame out =
        render_sort_last(t, cuda_vulkan_context(), rasterizer, share, request, options, workspace);
    std::lock_guard lock(mutex);
    if (t.rank() == 0) root = out.frame;
  });
  return root;
}

class CudaPipelines : public ::testing::TestWithParam<Codec> {
 protected:
  void SetUp() override { VKI_SKIP_WITHOUT_CUDA(); }
};

TEST_P(CudaPipelines, GcgAndGccMatchEachOtherAndTheSingleRankRender) {
  const Particles all = random_particles(600, 23);
  const FrameRequest request = make_request(all);
  const Frame single = ComputeRasterizer(cuda_vulkan_context()).render(all, request);
  for (int ranks : {1, 2, 3, 5, 8}) {
    SortLastOptions gcc, gcg;
    gcc.composite.codec = gcg.composite.codec = GetParam();
    gcc.composite.strategy = gcg.composite.strategy = Strategy::BinarySwap;
    gcc.backend = CombineBackend::Cpu;
    gcg.compositor = cuda::cuda_compositor(cuda_vulkan_context());
    const Frame a = composite_frame(all, request, ranks, gcc);
    const Frame b = composite_frame(all, request, ranks, gcg);
    EXPECT_TRUE(a.rgba == b.rgba && a.depth == b.depth && a.ids == b.ids)
        << "P=" << ranks << ": GCG and GCC differ";
    if (GetParam() != Codec::Compact) {
      EXPECT_TRUE(b.rgba == single.rgba && b.ids == single.ids)
          << "P=" << ranks << ": GCG differs from the single-rank render";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Codecs, CudaPipelines,
                         ::testing::Values(Codec::Exact, Codec::Sparse, Codec::Compact),
                         [](const auto& info) { return codec_name(info.param); });

}  // namespace
}  // namespace vki::test
