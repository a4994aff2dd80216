// PNG writing and reading with libpng's "simplified" png_image API. That API does its setjmp and
// longjmp inside libpng and reports failure by return value, so no longjmp ever crosses a C++
// frame here, and there is nothing for a setjmp to make unsafe.
#include "io/png_writer.hpp"

#include <png.h>

#include <cstring>
#include <limits>

#include "io/atomic_file.hpp"
#include "util/error.hpp"

namespace vki {

void write_png_rgba8(const std::string& path, const std::uint8_t* rgba, std::uint32_t width,
                     std::uint32_t height) {
  StagedFiles files;
  write_png_rgba8(files, path, rgba, width, height);
  files.commit();
}

void write_png_rgba8(StagedFiles& files, const std::string& path, const std::uint8_t* rgba,
                     std::uint32_t width, std::uint32_t height) {
  VKI_REQUIRE(width > 0 && height > 0, UsageError,
              path << ": cannot write an empty " << width << "x" << height << " PNG");
  // libpng takes the row stride as a png_int_32.
  VKI_REQUIRE(width <= std::numeric_limits<png_int_32>::max() / 4, UsageError,
              path << ": a PNG " << width << " pixels wide is too wide to write");
  files.stage(path, [&](std::FILE* file) {
    png_image image;
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    image.width = width;
    image.height = height;
    image.format = PNG_FORMAT_RGBA;
    const auto stride = static_cast<png_int_32>(width * 4);
    const bool ok = png_image_write_to_stdio(&image, file, 0, rgba, stride, nullptr) != 0;
    const std::string message = image.message;
    png_image_free(&image);
    VKI_REQUIRE(ok, Error, path << ": cannot write PNG: " << message);
  });
}

std::vector<std::uint8_t> read_png_rgba8(const std::string& path, std::uint32_t& width,
                                         std::uint32_t& height) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  std::vector<std::uint8_t> pixels;
  bool ok = png_image_begin_read_from_file(&image, path.c_str()) != 0;
  if (ok) {
    image.format = PNG_FORMAT_RGBA;
    pixels.resize(PNG_IMAGE_SIZE(image));
    ok = png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr) != 0;
  }
  const std::string message = image.message;
  png_image_free(&image);
  VKI_REQUIRE(ok, UsageError, path << ": cannot read PNG: " << message);
  width = image.width;
  height = image.height;
  return pixels;
}

}  // namespace vki
