// The JSON configuration file (docs/api.md): one key per vki_config setting, every key optional
// (defaults from vki_config_default), unknown keys and bad values reported by name, e.g.
// "config.json: unknown key 'imge_size'", "config.json: 'codec' must be one of
// exact|sparse|compact".
#pragma once

#include <string>

#include "vkinsitu/vkinsitu.h"

namespace vki::insitu {

vki_config default_config();

// Throws ApiError: VKI_ERROR_IO when the file cannot be read, VKI_ERROR_INVALID_ARGUMENT for
// malformed JSON, an unknown key or a bad value (the message starts with the file name).
vki_config load_config_file(const std::string& path);

// The config as the JSON the file would hold (a checked config: enum values in range).
std::string describe_config(const vki_config& config);

}  // namespace vki::insitu
