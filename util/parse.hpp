// Strict text-to-value parsing for flags and specs: the whole text must be the value, with no
// trailing characters, and failures throw UsageError naming `what` (the flag or field).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace vki {

double parse_double(std::string_view text, const std::string& what);
uint64_t parse_u64(std::string_view text, const std::string& what);
std::vector<std::string_view> split(std::string_view text, char separator);

// "x,y,z" as three finite doubles.
struct Triple {
  double x, y, z;
};
Triple parse_triple(std::string_view text, const std::string& what);

// "WxH" with 1 <= W, H <= 65536.
struct Extent {
  uint32_t width, height;
};
Extent parse_extent(std::string_view text, const std::string& what);

}  // namespace vki
