// PNG writing through our band-parallel encoder (io/png_encoder.hpp) and reading with libpng's
// "simplified" png_image API. That API does its setjmp and longjmp inside libpng and reports
// failure by return value, so no longjmp ever crosses a C++ frame here.
#include "io/png_writer.hpp"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "io/atomic_file.hpp"
#include "io/png_encoder.hpp"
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
  std::vector<std::uint8_t> png;
  try {
    png = encode_png_rgba8(rgba, width, height);
  } catch (const UsageError& e) {
    throw UsageError(path + ": " + e.what());
  }
  files.stage(path, [&](std::FILE* file) {
    VKI_REQUIRE(std::fwrite(png.data(), 1, png.size(), file) == png.size(), Error,
                path << ": cannot write PNG: " << std::strerror(errno));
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
