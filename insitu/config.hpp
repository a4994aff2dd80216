// A vki_config checked and turned into what a session renders with. The enum spellings here are
// the config file's (config_file.cpp) and the messages' names for each value, so a key reads the
// same in the file, in the struct's documentation and in an error.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "composite/sort_last.hpp"
#include "insitu/output_pattern.hpp"
#include "render/camera.hpp"
#include "render/style.hpp"
#include "vk/context.hpp"
#include "vkinsitu/vkinsitu.h"

namespace vki::insitu {

// Names in enum order: index i spells the enum value i.
inline constexpr std::array<const char*, 5> kViewNames = {"iso", "front", "top", "side", "camera"};
inline constexpr std::array<const char*, 3> kShadingNames = {"flat", "lambert", "phong"};
inline constexpr std::array<const char*, 4> kColorByNames = {"auto", "uniform", "id", "scalar"};
inline constexpr std::array<const char*, 5> kStrategyNames = {"auto", "direct-send", "binary-tree",
                                                              "binary-swap", "radix-k"};
inline constexpr std::array<const char*, 3> kCodecNames = {"exact", "sparse", "compact"};
inline constexpr std::array<const char*, 4> kPipelineNames = {"auto", "gcg", "gcc", "ggg"};

// "a|b|c", for messages.
std::string alternatives(std::span<const char* const> names);

struct Settings {
  uint32_t width = 0, height = 0;
  std::optional<View> auto_view;  // nullopt: `camera` as given
  Camera camera;                  // the explicit camera, or the fov of the auto view
  RenderStyle style;              // color_by is decided per frame when color_auto
  bool color_auto = false;
  composite::SortLastOptions sort_last;
  bool cuda_combine = false;  // pipeline ggg: CUDA combine over the cuda-ipc transport
  OutputPattern output;
  uint32_t every = 1;
  bool write_in_background = false;
  vk::ContextOptions device;
};

// Throws ApiError (VKI_ERROR_INVALID_ARGUMENT, or VKI_ERROR_UNSUPPORTED for the GGG pipeline in
// a build without CUDA) naming the config key, as in "'every' must be at least 1, got 0".
Settings check_config(const vki_config& config);

}  // namespace vki::insitu
