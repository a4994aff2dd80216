// Tests of the PNG writer and reader and of write_file_atomically: round trips, and that failed
// writes of any kind leave neither a partial output nor a temporary file behind.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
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
