// Tests of the PNG writer and reader and of write_file_atomically: round trips, and that failed
// writes of any kind leave neither a partial output nor a temporary file behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/png_encoder.hpp"
#include "io/png_writer.hpp"
#include "tests/io/io_test_support.hpp"

namespace vki::test {
namespace {

class AtomicTest : public IoTest {
 protected:
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
      names.push_back(entry.path().filename().string());
    }
    return names;
  }
  std::string contents(const std::string& file) const {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
};

TEST_F(AtomicTest, PngRoundTrip) {
  const std::uint32_t width = 3, height = 2;
  std::vector<std::uint8_t> rgba(width * height * 4);
  for (std::size_t i = 0; i < rgba.size(); ++i) rgba[i] = static_cast<std::uint8_t>(i * 37 + 5);
  const std::string file = path("image.png");
  write_png_rgba8(file, rgba.data(), width, height);
  std::uint32_t w = 0, h = 0;
  EXPECT_EQ(read_png_rgba8(file, w, h), rgba);
  EXPECT_EQ(w, width);
  EXPECT_EQ(h, height);
  EXPECT_EQ(entries(), std::vector<std::string>{"image.png"});
}

// The band-parallel encoder: libpng decodes exactly what went in, for one band and for many
// (tall images, and rows wider than a band), with noise and with flat areas.
TEST_F(AtomicTest, PngBandsRoundTrip) {
  struct Size {
    std::uint32_t width, height;
  };
  for (Size size : {Size{1, 1}, Size{2, 1}, Size{1023, 767}, Size{700, 1500}, Size{300000, 3}}) {
    const std::uint64_t stride = std::uint64_t{size.width} * 4;
    const std::uint64_t rows_per_band = std::max<std::uint64_t>(1, kPngBandBytes / (stride + 1));
    if (size.height >= 767) {
      EXPECT_GT(size.height, rows_per_band);  // several bands
    }
    std::vector<std::uint8_t> rgba(stride * size.height);
    std::uint32_t state = 12345;
    for (std::size_t i = 0; i < rgba.size(); ++i) {
      state = state * 1664525u + 1013904223u;
      const bool flat = (i / stride) % 3 == 0;  // every third row a flat background
      rgba[i] = flat ? 200 : static_cast<std::uint8_t>(state >> 24);
    }
    const std::string file = path("bands.png");
    write_png_rgba8(file, rgba.data(), size.width, size.height);
    std::uint32_t w = 0, h = 0;
    EXPECT_EQ(read_png_rgba8(file, w, h), rgba) << size.width << "x" << size.height;
    EXPECT_EQ(w, size.width);
    EXPECT_EQ(h, size.height);
  }
}

TEST_F(AtomicTest, PngErrors) {
  const std::uint8_t pixel[4] = {1, 2, 3, 4};
  const std::string empty = path("empty.png");
  EXPECT_TRUE(throws_usage_error([&] { write_png_rgba8(empty, pixel, 0, 1); }, {empty, "empty"}));
  const std::string nowhere = path("no/such/dir/image.png");
  EXPECT_TRUE(
      throws_usage_error([&] { write_png_rgba8(nowhere, pixel, 1, 1); }, {nowhere, "cannot open"}));
  EXPECT_TRUE(entries().empty());
  std::uint32_t w = 0, h = 0;
  const std::string missing = path("missing.png");
  EXPECT_TRUE(throws_usage_error([&] { read_png_rgba8(missing, w, h); }, {missing, "PNG"}));
  const std::string text = write("text.png", "not a png at all");
  EXPECT_TRUE(throws_usage_error([&] { read_png_rgba8(text, w, h); }, {text, "PNG"}));
}

TEST_F(AtomicTest, WritesAndReplaces) {
  const std::string file = path("out.bin");
  write_file_atomically(file, [](std::FILE* f) { std::fputs("first", f); });
  write_file_atomically(file, [](std::FILE* f) { std::fputs("second", f); });
  EXPECT_EQ(contents(file), "second");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.bin"});
}

TEST_F(AtomicTest, ThrowingWriterLeavesNothingBehind) {
  const auto throwing = [](std::FILE* f) {
    std::fputs("partial", f);
    throw std::runtime_error("renderer failed");
  };
  const std::string file = path("out.bin");
  EXPECT_THROW(write_file_atomically(file, throwing), std::runtime_error);
  EXPECT_TRUE(entries().empty());
  // An existing file survives a failed replacement untouched.
  write_file_atomically(file, [](std::FILE* f) { std::fputs("old", f); });
  EXPECT_THROW(write_file_atomically(file, throwing), std::runtime_error);
  EXPECT_EQ(contents(file), "old");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.bin"});
}

TEST_F(AtomicTest, StreamErrorIsReportedAndLeavesNothingBehind) {
  const std::string file = path("out.bin");
  // Reading a write-only stream sets its error flag, as a failed fwrite would.
  try {
    write_file_atomically(file, [](std::FILE* f) {
      std::fputs("data", f);
      std::fgetc(f);
    });
    ADD_FAILURE() << "no error";
  } catch (const UsageError& e) {
    ADD_FAILURE() << "a write failure is not a usage error: " << e.what();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(file + ": write failed"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicTest, MissingDirectoryIsUsageError) {
  const std::string file = path("missing/out.bin");
  EXPECT_TRUE(throws_usage_error([&] { write_file_atomically(file, [](std::FILE*) {}); },
                                 {file, "cannot open for writing", "No such file or directory"}));
  EXPECT_TRUE(entries().empty());
}

}  // namespace
}  // namespace vki::test
