#include "composite/sort_last.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>

#include "composite/vulkan_key_image.hpp"
#include "util/error.hpp"

namespace vki::composite {
namespace {

// Composites the keys now in the rasterizer's key buffer.
CompositeStats composite_keys(Transport& transport, vk::Context& context,
                              ComputeRasterizer& rasterizer, const FrameRequest& request,
                              const SortLastOptions& options, const CompositeOptions& composite,
                              SortLastWorkspace& workspace, bool empty) {
  if (options.compositor.run)
    return options.compositor.run(transport, rasterizer.key_buffer(), request.width, request.height,
                                  composite, workspace.messages, empty);
  // One rank and a lossless codec: no message and nothing to combine, so the CPU backend need
  // not bring the keys to the host and back; the device image runs the empty schedule.
  const bool nothing_to_combine = transport.size() == 1 && composite.codec != Codec::Compact;
  if (options.backend == CombineBackend::Vulkan || nothing_to_combine) {
    VulkanKeyImage image(context, rasterizer.key_buffer(), request.width, request.height,
                         workspace.vulkan);
    return run_composite(transport, image, composite, workspace.messages, empty);
  }
  std::vector<uint64_t>& keys = workspace.host_keys;
  keys.resize(uint64_t{request.width} * request.height);
  rasterizer.key_buffer().read(std::as_writable_bytes(std::span(keys)), workspace.vulkan.readback);
  CpuKeyImage image(request.width, request.height, std::move(keys));
  CompositeStats stats = run_composite(transport, image, composite, workspace.messages, empty);
  rasterizer.key_buffer().upload(std::as_bytes(std::span(image.keys())), workspace.vulkan.upload);
  keys = image.release_keys();
  return stats;
}

std::string encode_report(const RankReport& r) {
  std::ostringstream s;
  s.precision(17);
  s << r.counts.input << ' ' << r.counts.skipped << ' ' << r.counts.culled << ' ' << r.counts.large
    << ' ' << r.counts.splats << ' ' << r.counts.occluded << ' ' << r.render_ms << ' '
    << r.composite_ms << ' ' << r.bytes_sent << ' ' << r.bytes_received;
  return s.str();
}

RankReport decode_report(const std::string& text) {
  RankReport r;
  std::istringstream s(text);
  s >> r.counts.input >> r.counts.skipped >> r.counts.culled >> r.counts.large >> r.counts.splats >>
      r.counts.occluded >> r.render_ms >> r.composite_ms >> r.bytes_sent >> r.bytes_received;
  VKI_REQUIRE(!s.fail(), Error, "malformed rank report '" << text << "'");
  return r;
}

}  // namespace

std::string frame_settings(const FrameRequest& r, const SortLastOptions& o) {
  // %a prints doubles exactly, so "the same camera" means the same bits.
  char camera[400];
  const Camera& c = r.camera;
  std::snprintf(camera, sizeof camera, "eye=%a,%a,%a target=%a,%a,%a up=%a,%a,%a fov=%a", c.eye.x,
                c.eye.y, c.eye.z, c.target.x, c.target.y, c.target.z, c.up.x, c.up.y, c.up.z,
                c.fov_y_deg);
  std::ostringstream s;
  s << r.width << "x" << r.height << " " << camera << " shading=" << int(r.style.shading)
    << " color_by=" << int(r.style.color_by) << " color=" << r.style.uniform_rgba
    << " background=" << r.style.background_rgba << " quality=" << int(r.quality);
  char splat[60];
  std::snprintf(splat, sizeof splat, " splat_below=%a", r.splat_below_px);
  s << splat;
  if (r.style.scalar_range) {
    char range[100];
    std::snprintf(range, sizeof range, " range=%a,%a", r.style.scalar_range->first,
                  r.style.scalar_range->second);
    s << range;
  }
  s << " strategy=" << strategy_name(o.composite.strategy) << " radix=";
  for (uint32_t k : o.composite.strategy_options.radix) s << k << ",";
  s << " codec=" << codec_name(o.composite.codec) << " gather=" << o.composite.gather
    << " backend=" << (o.compositor.run ? o.compositor.name : combine_backend_name(o.backend))
    << " rgba=" << r.want_rgba << " depth=" << r.want_depth << " ids=" << r.want_ids;
  return s.str();
}

CombineBackend parse_combine_backend(const std::string& text) {
  if (text == "cpu") return CombineBackend::Cpu;
  if (text == "vulkan") return CombineBackend::Vulkan;
  throw UsageError("--combine: expected cpu or vulkan, got '" + text + "'");
}

const char* combine_backend_name(CombineBackend backend) {
  return backend == CombineBackend::Cpu ? "cpu" : "vulkan";
}

namespace {

// The frame once `load` has given the rasterizer this rank's particles.
SortLastFrame render_loaded(Transport& transport, vk::Context& context,
                            ComputeRasterizer& rasterizer, const FrameRequest& request,
                            const SortLastOptions& options, SortLastWorkspace& workspace,
                            std::vector<uint32_t> rgba_storage,
                            const std::function<void(Frame&)>& load) {
  agree_same(transport, "the frame settings", frame_settings(request, options));
  SortLastFrame out;
  Frame& frame = out.frame;
  const bool root = transport.rank() == options.composite.root;
  const bool decode_here = options.decode && (!options.composite.gather || root);
  // Kept at its size, so resolve's resize neither zero-fills nor faults it in: the readback
  // then overwrites every pixel. A rank that decodes no colour has none.
  frame.rgba = std::move(rgba_storage);
  if (!decode_here || !request.want_rgba || options.rgba_readback == Readback::Later)
    frame.rgba.clear();
  collectively(transport, "upload", [&] { load(frame); });

  if (request.want_rgba || request.want_depth) {
    rasterizer.render_keys(request, Payload::Color, frame);
    out.color = composite_keys(transport, context, rasterizer, request, options, options.composite,
                               workspace, frame.counts.in_view() == 0);
    if (decode_here) rasterizer.resolve(request, frame, options.rgba_readback);
  }
  if (request.want_ids) {
    CompositeOptions ids = options.composite;
    if (ids.codec == Codec::Compact) ids.codec = Codec::Sparse;
    rasterizer.render_keys(request, Payload::Id, frame);
    out.ids = composite_keys(transport, context, rasterizer, request, options, ids, workspace,
                             frame.counts.in_view() == 0);
    if (decode_here) rasterizer.read_ids(frame);
  }
  out.final_region =
      (request.want_rgba || request.want_depth) ? out.color.final_region : out.ids.final_region;

  RankReport mine;
  mine.counts = frame.counts;
  mine.render_ms = frame.timings.render_ms.value_or(0);
  mine.composite_ms = out.color.total_ms + out.ids.total_ms;
  mine.bytes_sent = out.color.bytes_sent() + out.ids.bytes_sent();
  mine.bytes_received = out.color.bytes_received() + out.ids.bytes_received();
  for (const std::string& report : transport.all_gather(encode_report(mine))) {
    out.ranks.push_back(decode_report(report));
    const FrameCounts& c = out.ranks.back().counts;
    out.totals.input += c.input;
    out.totals.skipped += c.skipped;
    out.totals.culled += c.culled;
    out.totals.large += c.large;
    out.totals.splats += c.splats;
    out.totals.occluded += c.occluded;
  }
  return out;
}

}  // namespace

SortLastFrame render_sort_last(Transport& transport, vk::Context& context,
                               ComputeRasterizer& rasterizer, const Particles& share,
                               const FrameRequest& request, const SortLastOptions& options,
                               SortLastWorkspace& workspace, std::vector<uint32_t> rgba_storage) {
  return render_loaded(transport, context, rasterizer, request, options, workspace,
                       std::move(rgba_storage),
                       [&](Frame& frame) { rasterizer.upload(share, request, frame); });
}

SortLastFrame render_sort_last(Transport& transport, vk::Context& context,
                               ComputeRasterizer& rasterizer, const SharedSpheres& share,
                               const FrameRequest& request, const SortLastOptions& options,
                               SortLastWorkspace& workspace, std::vector<uint32_t> rgba_storage) {
  return render_loaded(transport, context, rasterizer, request, options, workspace,
                       std::move(rgba_storage),
                       [&](Frame& frame) { rasterizer.use_shared(share, request, frame); });
}

}  // namespace vki::composite
