#include "util/parse.hpp"

#include <charconv>
#include <cmath>

#include "util/error.hpp"

namespace vki {

double parse_double(std::string_view text, const std::string& what) {
  double value = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  VKI_REQUIRE(ec == std::errc() && end == text.data() + text.size() && !text.empty(), UsageError,
              what << ": '" << text << "' is not a number");
  return value;
}

uint64_t parse_u64(std::string_view text, const std::string& what) {
  uint64_t value = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  VKI_REQUIRE(ec != std::errc::result_out_of_range, UsageError,
              what << ": '" << text << "' is too large");
  VKI_REQUIRE(ec == std::errc() && end == text.data() + text.size() && !text.empty(), UsageError,
              what << ": '" << text << "' is not a non-negative integer");
  return value;
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  size_t start = 0;
  for (;;) {
    size_t end = text.find(separator, start);
    parts.push_back(text.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) return parts;
    start = end + 1;
  }
}

Triple parse_triple(std::string_view text, const std::string& what) {
  std::vector<std::string_view> parts = split(text, ',');
  VKI_REQUIRE(parts.size() == 3, UsageError,
              what << ": expected three numbers x,y,z, got '" << text << "'");
  Triple t{parse_double(parts[0], what), parse_double(parts[1], what),
           parse_double(parts[2], what)};
  VKI_REQUIRE(std::isfinite(t.x) && std::isfinite(t.y) && std::isfinite(t.z), UsageError,
              what << ": values must be finite, got '" << text << "'");
  return t;
}

Extent parse_extent(std::string_view text, const std::string& what) {
  size_t x = text.find('x');
  VKI_REQUIRE(x != std::string_view::npos, UsageError,
              what << ": expected WIDTHxHEIGHT, got '" << text << "'");
  uint64_t w = parse_u64(text.substr(0, x), what);
  uint64_t h = parse_u64(text.substr(x + 1), what);
  VKI_REQUIRE(w >= 1 && h >= 1, UsageError,
              what << ": width and height must be at least 1, got '" << text << "'");
  VKI_REQUIRE(w <= 65536 && h <= 65536, UsageError,
              what << ": width and height must be at most 65536, got '" << text << "'");
  return {static_cast<uint32_t>(w), static_cast<uint32_t>(h)};
}

}  // namespace vki
