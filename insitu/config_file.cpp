#include "insitu/config_file.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "insitu/api_error.hpp"
#include "insitu/config.hpp"

namespace vki::insitu {
namespace {

using nlohmann::json;

[[noreturn]] void bad(const std::string& key, const std::string& problem) {
  throw UsageError("'" + key + "' " + problem);
}

template <class Enum, size_t N>
Enum enum_value(const std::string& key, const json& v, const std::array<const char*, N>& names) {
  if (v.is_string())
    for (size_t i = 0; i < N; ++i)
      if (v.get<std::string>() == names[i]) return static_cast<Enum>(i);
  bad(key, "must be one of " + alternatives(names));
}

double number(const std::string& key, const json& v) {
  if (!v.is_number()) bad(key, "must be a number");
  return v.get<double>();
}

uint32_t positive_integer(const std::string& key, const json& v) {
  if (!v.is_number_integer() || v.get<int64_t>() < 1 || v.get<int64_t>() > UINT32_MAX)
    bad(key, "must be a positive integer");
  return static_cast<uint32_t>(v.get<int64_t>());
}

int flag(const std::string& key, const json& v) {
  if (!v.is_boolean()) bad(key, "must be true or false");
  return v.get<bool>() ? 1 : 0;
}

void triple(const std::string& key, const json& v, double (&out)[3]) {
  if (!v.is_array() || v.size() != 3) bad(key, "must be [x, y, z]");
  for (size_t i = 0; i < 3; ++i) out[i] = number(key, v[i]);
}

void rgb(const std::string& key, const json& v, uint8_t (&out)[3]) {
  if (!v.is_array() || v.size() != 3) bad(key, "must be [r, g, b] with integers 0..255");
  for (size_t i = 0; i < 3; ++i) {
    if (!v[i].is_number_integer() || v[i].get<int64_t>() < 0 || v[i].get<int64_t>() > 255)
      bad(key, "must be [r, g, b] with integers 0..255");
    out[i] = static_cast<uint8_t>(v[i].get<int64_t>());
  }
}

template <size_t N>
void text(const std::string& key, const json& v, char (&out)[N]) {
  if (!v.is_string()) bad(key, "must be a string");
  const std::string s = v.get<std::string>();
  if (s.size() >= N) bad(key, "is longer than " + std::to_string(N - 1) + " bytes");
  std::memcpy(out, s.c_str(), s.size() + 1);
}

void camera(const json& v, vki_config& c) {
  if (!v.is_object()) bad("camera", "must be an object with eye, target and optional up");
  if (!v.contains("eye") || !v.contains("target")) bad("camera", "needs both eye and target");
  for (const auto& [key, value] : v.items()) {
    if (key == "eye")
      triple("camera.eye", value, c.camera_eye);
    else if (key == "target")
      triple("camera.target", value, c.camera_target);
    else if (key == "up")
      triple("camera.up", value, c.camera_up);
    else
      throw UsageError("unknown key 'camera." + key + "' (expected eye, target, up)");
  }
  c.view = VKI_VIEW_CAMERA;
}

using Reader = std::function<void(const json&, vki_config&)>;

// One reader per key, in the order docs/api.md lists them.
const std::map<std::string, Reader>& readers() {
  static const std::map<std::string, Reader> table = {
      {"image_size",
       [](const json& v, vki_config& c) {
         if (!v.is_array() || v.size() != 2) bad("image_size", "must be [width, height]");
         c.width = positive_integer("image_size", v[0]);
         c.height = positive_integer("image_size", v[1]);
       }},
      {"view",
       [](const json& v, vki_config& c) { c.view = enum_value<vki_view>("view", v, kViewNames); }},
      {"camera", camera},
      {"fov", [](const json& v, vki_config& c) { c.fov_deg = number("fov", v); }},
      {"shading",
       [](const json& v, vki_config& c) {
         c.shading = enum_value<vki_shading>("shading", v, kShadingNames);
       }},
      {"color_by",
       [](const json& v, vki_config& c) {
         c.color_by = enum_value<vki_color_by>("color_by", v, kColorByNames);
       }},
      {"color", [](const json& v, vki_config& c) { rgb("color", v, c.color); }},
      {"background", [](const json& v, vki_config& c) { rgb("background", v, c.background); }},
      {"scalar_range",
       [](const json& v, vki_config& c) {
         if (v == "auto") {
           c.fixed_scalar_range = 0;
           return;
         }
         if (!v.is_array() || v.size() != 2) bad("scalar_range", "must be [lo, hi] or \"auto\"");
         c.scalar_range[0] = number("scalar_range", v[0]);
         c.scalar_range[1] = number("scalar_range", v[1]);
         c.fixed_scalar_range = 1;
       }},
      {"strategy",
       [](const json& v, vki_config& c) {
         c.strategy = enum_value<vki_strategy>("strategy", v, kStrategyNames);
       }},
      {"codec", [](const json& v,
                   vki_config& c) { c.codec = enum_value<vki_codec>("codec", v, kCodecNames); }},
      {"pipeline",
       [](const json& v, vki_config& c) {
         c.pipeline = enum_value<vki_pipeline>("pipeline", v, kPipelineNames);
       }},
      {"output", [](const json& v, vki_config& c) { text("output", v, c.output); }},
      {"every", [](const json& v, vki_config& c) { c.every = positive_integer("every", v); }},
      {"device", [](const json& v, vki_config& c) { text("device", v, c.device); }},
      {"validation", [](const json& v, vki_config& c) { c.validation = flag("validation", v); }},
      {"write_in_background",
       [](const json& v, vki_config& c) {
         c.write_in_background = flag("write_in_background", v);
       }},
  };
  return table;
}

}  // namespace

vki_config default_config() {
  vki_config c{};
  c.width = c.height = 1024;
  c.view = VKI_VIEW_ISO;
  c.camera_up[2] = 1;
  c.camera_target[0] = c.camera_target[1] = c.camera_target[2] = 0;
  c.fov_deg = 40;
  c.shading = VKI_SHADING_PHONG;
  c.color_by = VKI_COLOR_AUTO;
  c.color[0] = 230, c.color[1] = 150, c.color[2] = 60;
  c.background[0] = c.background[1] = c.background[2] = 26;
  c.scalar_range[1] = 1;
  c.strategy = VKI_STRATEGY_AUTO;
  c.codec = VKI_CODEC_EXACT;
  c.pipeline = VKI_PIPELINE_AUTO;
  std::strcpy(c.output, "frame_{step:06}.png");
  c.every = 1;
  std::strcpy(c.device, "auto");
  return c;
}

vki_config load_config_file(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw ApiError(VKI_ERROR_IO, path + ": cannot be read");
  vki_config c = default_config();
  try {
    json root;
    try {
      root = json::parse(file);
    } catch (const json::parse_error& e) {
      throw UsageError(std::string("not valid JSON: ") + e.what());
    }
    if (!root.is_object()) throw UsageError("the top level must be an object");
    if (root.contains("view") && root.contains("camera") && root["view"] != "camera")
      throw UsageError("'view' and 'camera' are alternatives; give one");
    for (const auto& [key, value] : root.items()) {
      auto reader = readers().find(key);
      if (reader == readers().end()) throw UsageError("unknown key '" + key + "'");
      reader->second(value, c);
    }
    check_config(c);  // ranges and combinations, named by the same keys
  } catch (const ApiError& e) {
    throw ApiError(e.status(), path + ": " + e.what());
  } catch (const std::exception& e) {
    throw ApiError(VKI_ERROR_INVALID_ARGUMENT, path + ": " + e.what());
  }
  return c;
}

std::string describe_config(const vki_config& c) {
  auto rgb_json = [](const uint8_t(&v)[3]) { return json::array({v[0], v[1], v[2]}); };
  auto triple_json = [](const double(&v)[3]) { return json::array({v[0], v[1], v[2]}); };
  json j = {
      {"image_size", {c.width, c.height}},
      {"view", kViewNames[c.view]},
      {"fov", c.fov_deg},
      {"shading", kShadingNames[c.shading]},
      {"color_by", kColorByNames[c.color_by]},
      {"color", rgb_json(c.color)},
      {"background", rgb_json(c.background)},
      {"strategy", kStrategyNames[c.strategy]},
      {"codec", kCodecNames[c.codec]},
      {"pipeline", kPipelineNames[c.pipeline]},
      {"output", c.output},
      {"every", c.every},
      {"device", c.device},
      {"validation", c.validation != 0},
      {"write_in_background", c.write_in_background != 0},
  };
  j["scalar_range"] =
      c.fixed_scalar_range ? json::array({c.scalar_range[0], c.scalar_range[1]}) : json("auto");
  if (c.view == VKI_VIEW_CAMERA)
    j["camera"] = {{"eye", triple_json(c.camera_eye)},
                   {"target", triple_json(c.camera_target)},
                   {"up", triple_json(c.camera_up)}};
  return j.dump();
}

}  // namespace vki::insitu
