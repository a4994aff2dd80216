#include "render/raster_options.hpp"

#include "util/error.hpp"

namespace vki {
namespace {

// `flag auto|on|off` into an enum with those three values.
template <class Choice>
Choice parse_auto_on_off(const std::string& text, const char* flag) {
  if (text == "auto") return Choice::Auto;
  if (text == "on") return Choice::On;
  if (text == "off") return Choice::Off;
  throw UsageError(std::string(flag) + ": expected auto, on or off, got '" + text + "'");
}

}  // namespace

Renderer parse_renderer(const std::string& text) {
  if (text == "compute") return Renderer::Compute;
  if (text == "graphics") return Renderer::Graphics;
  throw UsageError("--renderer: expected compute or graphics, got '" + text + "'");
}

ScreenBins parse_screen_bins(const std::string& text) {
  return parse_auto_on_off<ScreenBins>(text, "--screen-bins");
}

SharedTiles parse_shared_tiles(const std::string& text) {
  return parse_auto_on_off<SharedTiles>(text, "--shared-tiles");
}

OcclusionCulling parse_occlusion_culling(const std::string& text) {
  return parse_auto_on_off<OcclusionCulling>(text, "--occlusion-culling");
}

OcclusionSurvivors parse_occlusion_survivors(const std::string& text) {
  if (text == "auto") return OcclusionSurvivors::Auto;
  if (text == "workgroup") return OcclusionSurvivors::Workgroup;
  if (text == "list") return OcclusionSurvivors::List;
  if (text == "binned") return OcclusionSurvivors::Binned;
  throw UsageError("--occlusion-survivors: expected auto, workgroup, list or binned, got '" + text +
                   "'");
}

OccluderHistory parse_occluder_history(const std::string& text) {
  return parse_auto_on_off<OccluderHistory>(text, "--occluder-history");
}

PixelBatch parse_pixel_batch(const std::string& text) {
  return parse_auto_on_off<PixelBatch>(text, "--pixel-batch");
}

DeferredShading parse_deferred_shading(const std::string& text) {
  return parse_auto_on_off<DeferredShading>(text, "--deferred-shading");
}

}  // namespace vki
