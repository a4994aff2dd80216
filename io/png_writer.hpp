// 8-bit RGBA PNG output (and input, for tests that check rendered images). Pixels are
// row-major with row 0 at the top of the image, 4 bytes per pixel, no padding between rows. Files
// are written through write_file_atomically, so a failed write leaves no partial image.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"

namespace vki {

// Throws UsageError for an empty image or a path that cannot be written, Error if libpng fails.
void write_png_rgba8(const std::string& path, const std::uint8_t* rgba, std::uint32_t width,
                     std::uint32_t height);
// The same, staged into `files` to appear together with other outputs on files.commit().
void write_png_rgba8(StagedFiles& files, const std::string& path, const std::uint8_t* rgba,
                     std::uint32_t width, std::uint32_t height);

// Reads any PNG converted to 8-bit RGBA; throws UsageError naming the path if it cannot.
std::vector<std::uint8_t> read_png_rgba8(const std::string& path, std::uint32_t& width,
                                         std::uint32_t& height);

}  // namespace vki
