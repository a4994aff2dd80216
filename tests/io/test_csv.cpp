// Tests of the CSV particle reader: accepted layouts (diameter, extra and reordered columns,
// comments, CRLF, scalar selection, nan/inf) and every rejected case with its message.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "io/csv_reader.hpp"
#include "tests/io/io_test_support.hpp"

namespace vki::test {
namespace {

using CsvTest = IoTest;

TEST_F(CsvTest, ReadsBasicFile) {
  const std::string file = write("p.csv", "x,y,z,radius\n1,2,3,0.5\n-1.5e-3,+2,3.25,1e-2\n");
  const Particles p = read_csv_particles(file);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p.source, file);
  EXPECT_FALSE(p.input_was_float32);
  EXPECT_FALSE(p.has_scalar());
  EXPECT_EQ(p.spheres[0].y, 2);
  EXPECT_EQ(p.spheres[0].radius, 0.5);
  EXPECT_EQ(p.spheres[1].x, -1.5e-3);
  EXPECT_EQ(p.spheres[1].y, 2);
  EXPECT_EQ(p.spheres[1].radius, 1e-2);
}

TEST_F(CsvTest, HalvesDiameterAndIgnoresOtherColumns) {
  const std::string file = write("d.csv",
                                 "# written by a test\n\n"
                                 " id , element, z, diameter ,y,x\r\n"
                                 "7, Fe, 3, 0.5, 2, 1\r\n"
                                 "\r\n"
                                 "# a comment between rows\n"
                                 "8, not-a-number-but-unused, 6, 1, 5, 4\n");
  const Particles p = read_csv_particles(file);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p.spheres[0].x, 1);
  EXPECT_EQ(p.spheres[0].y, 2);
  EXPECT_EQ(p.spheres[0].z, 3);
  EXPECT_EQ(p.spheres[0].radius, 0.25);
  EXPECT_EQ(p.spheres[1].x, 4);
  EXPECT_EQ(p.spheres[1].radius, 0.5);
}

TEST_F(CsvTest, PrefersRadiusOverDiameter) {
  const std::string file = write("rd.csv", "x,y,z,diameter,radius\n0,0,0,8,3\n");
  EXPECT_EQ(read_csv_particles(file).spheres[0].radius, 3);
}

TEST_F(CsvTest, PicksScalarColumn) {
  const std::string file =
      write("s.csv", "x,y,z,radius,scalar,temperature\n0,0,0,1,0.5,300\n0,0,0,1,0.75,310\n");
  const Particles by_default = read_csv_particles(file);
  ASSERT_TRUE(by_default.has_scalar());
  EXPECT_EQ(by_default.scalar[1], 0.75);
  const Particles chosen = read_csv_particles(file, "temperature");
  ASSERT_EQ(chosen.scalar.size(), 2u);
  EXPECT_EQ(chosen.scalar[0], 300);
}

TEST_F(CsvTest, ReadsNanAndInfAsNumbers) {
  const std::string file = write("nan.csv", "x,y,z,radius\nnan,inf,-inf,1\nNaN,0,0,-infinity\n");
  const Particles p = read_csv_particles(file);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_TRUE(std::isnan(p.spheres[0].x));
  EXPECT_EQ(p.spheres[0].y, INFINITY);
  EXPECT_EQ(p.spheres[0].z, -INFINITY);
  EXPECT_TRUE(std::isnan(p.spheres[1].x));
  EXPECT_EQ(p.spheres[1].radius, -INFINITY);
}

TEST_F(CsvTest, ReadsHeaderOnlyFileAsEmpty) {
  EXPECT_EQ(read_csv_particles(write("h.csv", "x,y,z,radius\n")).size(), 0u);
}

TEST_F(CsvTest, RejectsMissingOrEmptyFile) {
  const std::string missing = path("missing.csv");
  EXPECT_TRUE(throws_usage_error([&] { read_csv_particles(missing); }, {missing, "cannot open"}));
  const std::string empty = write("empty.csv", "\n# only a comment\n");
  EXPECT_TRUE(throws_usage_error([&] { read_csv_particles(empty); }, {empty, "no header"}));
}

TEST_F(CsvTest, RejectsMissingRequiredColumn) {
  const std::string no_z = write("noz.csv", "\nx,y,Z,radius\n");
  EXPECT_TRUE(
      throws_usage_error([&] { read_csv_particles(no_z); },
                         {no_z + ":2", "missing column 'z'", "header has: x, y, Z, radius"}));
  const std::string no_radius = write("nor.csv", "x,y,z,r\n");
  EXPECT_TRUE(throws_usage_error([&] { read_csv_particles(no_radius); },
                                 {no_radius + ":1", "'radius' or 'diameter'"}));
}

TEST_F(CsvTest, RejectsUnknownScalarColumn) {
  const std::string file = write("u.csv", "x,y,z,radius,scalar\n");
  EXPECT_TRUE(
      throws_usage_error([&] { read_csv_particles(file, "speed"); },
                         {file, "unknown column 'speed' (header has: x, y, z, radius, scalar)"}));
}

TEST_F(CsvTest, RejectsWrongFieldCount) {
  const std::string file = write("n.csv", "x,y,z,radius\n1,2,3,4\n\n1,2,3\n");
  EXPECT_TRUE(throws_usage_error([&] { read_csv_particles(file); },
                                 {file + ":4", "wrong number of fields", "expected 4, found 3"}));
  const std::string extra = write("e.csv", "x,y,z,radius\n1,2,3,4,\n");
  EXPECT_TRUE(throws_usage_error([&] { read_csv_particles(extra); }, {extra + ":2", "found 5"}));
}

TEST_F(CsvTest, RejectsFieldThatIsNotANumber) {
  for (const std::string bad : {"abc", "1.5abc", "", "0x10", "--1", "+-1", "1 2", "\"1\""}) {
    const std::string file = write("bad.csv", "x,y,z,radius\n1,2,3,4\n1," + bad + ",3,4\n");
    EXPECT_TRUE(throws_usage_error([&] { read_csv_particles(file); },
                                   {file + ":3", "column 'y'", "'" + bad + "' is not a number"}))
        << bad;
  }
  const std::string file = write("word.csv", "x,y,z,radius\n1,2,3,big\n");
  EXPECT_TRUE(throws_usage_error([&] { read_csv_particles(file); },
                                 {file + ":2", "column 'radius'", "'big' is not a number"}));
}

}  // namespace
}  // namespace vki::test
