// Tests of the .npy particle reader and the .npy array writers: good files of every accepted
// kind, each rejected kind with its message, and the writers' exact header layout.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "io/npy.hpp"
#include "tests/io/io_test_support.hpp"

namespace vki::test {
namespace {

template <class T>
std::string bytes_of(const std::vector<T>& values) {
  std::string bytes(values.size() * sizeof(T), '\0');
  if (!values.empty()) std::memcpy(bytes.data(), values.data(), bytes.size());
  return bytes;
}

// A .npy file with the given header dict, padded as numpy pads it, and data.
std::string npy_bytes(const std::string& dict, const std::string& data, int major = 1) {
  const std::size_t length_size = major == 1 ? 2 : 4;
  std::string header = dict;
  while ((6 + 2 + length_size + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string bytes = std::string("\x93NUMPY", 6) + static_cast<char>(major) + '\0';
  for (std::size_t i = 0; i < length_size; ++i) {
    bytes += static_cast<char>((header.size() >> (8 * i)) & 0xff);
  }
  return bytes + header + data;
}

std::string dict(const std::string& descr, const std::string& shape,
                 const std::string& fortran = "False") {
  return "{'descr': '" + descr + "', 'fortran_order': " + fortran + ", 'shape': " + shape + ", }";
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

using NpyTest = IoTest;

TEST_F(NpyTest, ReadsFloat32WrittenByTheWriter) {
  const std::vector<float> rows = {0.5f, 1.5f, 2.5f, 0.25f, -1, -2, -3, 0.125f};
  const std::string file = path("f4.npy");
  write_npy_f32(file, rows.data(), 2, 4);
  const Particles p = read_npy_particles(file);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_TRUE(p.input_was_float32);
  EXPECT_FALSE(p.has_scalar());
  EXPECT_EQ(p.source, file);
  EXPECT_EQ(p.spheres[0].x, 0.5);
  EXPECT_EQ(p.spheres[0].radius, 0.25);
  EXPECT_EQ(p.spheres[1].z, -3);
  EXPECT_EQ(p.spheres[1].radius, 0.125);
}

TEST_F(NpyTest, ReadsFloat64WithScalarInEveryVersion) {
  const std::vector<double> rows = {0.1, 0.2, 0.3, 0.01, 7.5, 1.1, 1.2, 1.3, 0.02, -2.25};
  for (int major = 1; major <= 3; ++major) {
    const std::string file =
        write("f8.npy", npy_bytes(dict("<f8", "(2, 5)"), bytes_of(rows), major));
    const Particles p = read_npy_particles(file);
    ASSERT_EQ(p.size(), 2u) << "version " << major;
    EXPECT_FALSE(p.input_was_float32);
    ASSERT_TRUE(p.has_scalar());
    EXPECT_EQ(p.spheres[0].x, 0.1);
    EXPECT_EQ(p.spheres[1].radius, 0.02);
    EXPECT_EQ(p.scalar[0], 7.5);
    EXPECT_EQ(p.scalar[1], -2.25);
  }
}

TEST_F(NpyTest, ReadsEmptyArrays) {
  const std::string written = path("empty.npy");
  write_npy_f32(written, nullptr, 0, 4);
  EXPECT_EQ(read_npy_particles(written).size(), 0u);
  const std::string built = write("empty5.npy", npy_bytes(dict("<f8", "(0, 5)"), ""));
  EXPECT_EQ(read_npy_particles(built).size(), 0u);
}

TEST_F(NpyTest, AcceptsPythonTwoLongsAndDoubleQuotes) {
  const std::vector<float> row = {1, 2, 3, 4};
  const std::string file = write(
      "py2.npy", npy_bytes("{\"descr\": \"<f4\", \"fortran_order\": False, \"shape\": (1L, 4L)}",
                           bytes_of(row)));
  EXPECT_EQ(read_npy_particles(file).spheres[0].radius, 4);
}

TEST_F(NpyTest, WriterHeaderMatchesNumpy) {
  const std::vector<float> values = {1, 2, 3, 4, 5, 6};
  const std::string file = path("a.npy");
  write_npy_f32(file, values.data(), 2, 3);
  const std::string bytes = read_all(file);
  // numpy.save(file, numpy.arange(1, 7, dtype=numpy.float32).reshape(2, 3)) writes exactly this.
  const std::string dict_text = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }";
  const std::string expected_header = std::string("\x93NUMPY\x01\x00\x76\x00", 10) + dict_text +
                                      std::string(128 - 10 - dict_text.size() - 1, ' ') + "\n";
  ASSERT_EQ(bytes.size(), 128 + values.size() * 4);
  EXPECT_EQ(bytes.substr(0, 128), expected_header);
  EXPECT_EQ(bytes.substr(128), bytes_of(values));

  const std::vector<std::int64_t> ids = {-1, 0, 1LL << 40};
  write_npy_i64(file, ids.data(), 3, 1);
  const std::string id_bytes = read_all(file);
  EXPECT_NE(id_bytes.find("'descr': '<i8'"), std::string::npos);
  EXPECT_NE(id_bytes.find("'shape': (3, 1)"), std::string::npos);
  EXPECT_EQ(id_bytes.substr(128), bytes_of(ids));
}

TEST_F(NpyTest, WriterAlignsDataTo64BytesForAnyShape) {
  // Zero columns means no data, so huge row counts exercise long headers without huge files.
  for (std::size_t rows : {0ULL, 9ULL, 12345678901234ULL, 18446744073709551615ULL}) {
    const std::string file = path("shape.npy");
    write_npy_f32(file, nullptr, rows, 0);
    const std::string bytes = read_all(file);
    const std::size_t header = static_cast<unsigned char>(bytes[8]) |
                               static_cast<std::size_t>(static_cast<unsigned char>(bytes[9])) << 8;
    EXPECT_EQ((10 + header) % 64, 0u) << rows;
    EXPECT_EQ(bytes.size(), 10 + header);
    EXPECT_EQ(bytes.back(), '\n');
  }
}

TEST_F(NpyTest, RejectsMissingFile) {
  const std::string file = path("missing.npy");
  EXPECT_TRUE(throws_usage_error([&] { read_npy_particles(file); }, {file, "cannot open"}));
}

TEST_F(NpyTest, RejectsBadMagic) {
  const std::string file = write("bad.npy", "PK\x03\x04 this is a zip file");
  EXPECT_TRUE(throws_usage_error([&] { read_npy_particles(file); }, {file, "magic"}));
  const std::string tiny = write("tiny.npy", "\x93N");
  EXPECT_TRUE(throws_usage_error([&] { read_npy_particles(tiny); }, {tiny, "magic"}));
}

TEST_F(NpyTest, RejectsTruncatedHeader) {
  const std::string whole = npy_bytes(dict("<f4", "(1, 4)"), std::string(16, '\0'));
  for (std::size_t size : {7u, 9u, 40u}) {
    const std::string file = write("short.npy", whole.substr(0, size));
    EXPECT_TRUE(throws_usage_error([&] { read_npy_particles(file); }, {file, "truncated header"}))
        << size;
  }
}

TEST_F(NpyTest, RejectsUnsupportedVersion) {
  std::string bytes = npy_bytes(dict("<f4", "(0, 4)"), "");
  bytes[6] = 4;
  const std::string file = write("v4.npy", bytes);
  EXPECT_TRUE(throws_usage_error([&] { read_npy_particles(file); }, {file, "version 4.0"}));
}

TEST_F(NpyTest, RejectsMalformedHeader) {
  for (const std::string& text :
       {std::string("{'descr': '<f4', 'shape': (0, 4)}"), std::string("{'descr': '<f4'"),
        dict("<f4", "(0, 4)", "Maybe"), dict("<f4", "(-1, 4)"), std::string("not a dict")}) {
    const std::string file = write("malformed.npy", npy_bytes(text, ""));
    EXPECT_TRUE(throws_usage_error([&] { read_npy_particles(file); }, {file, "malformed"})) << text;
  }
}

TEST_F(NpyTest, RejectsUnsupportedDtypeNamingItAndTheAcceptedOnes) {
  for (const std::string descr : {">f4", "<i8", "|u1", "<f2"}) {
    const std::string file = write("dtype.npy", npy_bytes(dict(descr, "(0, 4)"), ""));
    EXPECT_TRUE(throws_usage_error([&] { read_npy_particles(file); },
                                   {file, "unsupported dtype '" + descr + "'", "'<f4'", "'<f8'"}));
  }
  const std::string structured =
      write("structured.npy",
            npy_bytes("{'descr': [('x', '<f4')], 'fortran_order': False, 'shape': (0,), }", ""));
  EXPECT_TRUE(throws_usage_error([&] { read_npy_particles(structured); },
                                 {structured, "unsupported dtype", "structured"}));
}

TEST_F(NpyTest, RejectsFortranOrder) {
  const std::string file = write("f.npy", npy_bytes(dict("<f4", "(0, 4)", "True"), ""));
  EXPECT_TRUE(throws_usage_error([&] { read_npy_particles(file); }, {file, "fortran_order"}));
}

TEST_F(NpyTest, RejectsWrongShapeNamingIt) {
  for (const std::string shape : {"(10, 3)", "(10,)", "(2, 4, 1)", "()", "(4, 6)"}) {
    const std::string file = write("shape.npy", npy_bytes(dict("<f4", shape), ""));
    EXPECT_TRUE(
        throws_usage_error([&] { read_npy_particles(file); }, {file, "wrong shape " + shape}));
  }
}

TEST_F(NpyTest, RejectsFileShorterThanItsShape) {
  const std::vector<float> two_rows(8, 1.0f);
  const std::string file = write("cut.npy", npy_bytes(dict("<f4", "(3, 4)"), bytes_of(two_rows)));
  EXPECT_TRUE(throws_usage_error([&] { read_npy_particles(file); }, {file, "truncated", "(3, 4)"}));
  const std::string huge =
      write("huge.npy", npy_bytes(dict("<f8", "(18446744073709551615, 5)"), ""));
  EXPECT_TRUE(throws_usage_error([&] { read_npy_particles(huge); }, {huge, "truncated"}));
}

}  // namespace
}  // namespace vki::test
