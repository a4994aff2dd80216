// How keys get their colour: the lighting model, what the base colour follows, the scalar range
// for colour mapping, the background, and how exactly spheres are drawn. Parsed from the render
// flags.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "io/particles.hpp"

namespace vki {

enum class Shading : uint32_t { Flat = 0, Lambert = 1, Phong = 2 };  // shading.glsl kShading*
enum class ColorBy : uint32_t { Uniform = 0, Id = 1, Scalar = 2 };   // shading.glsl kColor*

struct RenderStyle {
  Shading shading = Shading::Phong;
  ColorBy color_by = ColorBy::Uniform;
  uint32_t uniform_rgba = 0xff3c96e6;  // RGBA8, red in the low byte: (230, 150, 60)
  std::optional<std::pair<double, double>> scalar_range;  // nullopt: the data's finite min..max
  uint32_t background_rgba = 0xff1a1a1a;
};

// exact: every sphere ray cast. fast: spheres of projected radius below `splat_below_px` pixels
// (radius / forward distance * height / (2 tan(fov/2))) are one-pixel splats at the pixel that
// holds the projected center, with the center's distance as depth, lit as if facing the eye.
enum class Quality { Exact, Fast };
Quality parse_quality(const std::string& text);

Shading parse_shading(const std::string& text);
// "auto" picks scalar when the particles carry one, else uniform.
ColorBy parse_color_by(const std::string& text, const Particles& particles);
// "r,g,b" with integers 0..255, as RGBA8 with alpha 255.
uint32_t parse_rgb(const std::string& text, const std::string& what);
std::pair<double, double> parse_range(const std::string& text, const std::string& what);

// The min..max of the finite values; lo > hi (infinite) when there is none.
std::pair<double, double> finite_range(const std::vector<double>& values);
// The range colour mapping uses: the given one, else the finite scalars' (0..1 if none is).
std::pair<double, double> scalar_range(const RenderStyle& style, const Particles& particles);

}  // namespace vki
