// Tests of the LAMMPS text dump reader: unscaled, unwrapped and scaled coordinates, diameter,
// triclinic boxes, scalar selection, first-frame-only reading, and every rejected case.
#include <gtest/gtest.h>

#include <string>

#include "io/lammps_reader.hpp"
#include "tests/io/io_test_support.hpp"

namespace vki::test {
namespace {

// A one-frame dump with an orthogonal box [0,10] x [-2,2] x [1,3] unless told otherwise.
std::string dump(const std::string& columns, const std::string& atoms,
                 const std::string& count = "2",
                 const std::string& box = "BOX BOUNDS pp pp pp\n0 10\n-2 2\n1 3\n") {
  return "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n" + count + "\nITEM: " + box +
         "ITEM: ATOMS " + columns + "\n" + atoms;
}

using LammpsTest = IoTest;

TEST_F(LammpsTest, ReadsUnscaledFirstFrameOnly) {
  const std::string frame = dump("id type x y z radius", "1 1 0.5 1.5 2.5 0.1\n2 2 3 4 5 0.2\n");
  const std::string file = write("a.dump", frame + frame);
  const Particles p = read_lammps_dump(file);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p.source, file);
  EXPECT_FALSE(p.has_scalar());
  EXPECT_EQ(p.spheres[0].x, 0.5);
  EXPECT_EQ(p.spheres[0].z, 2.5);
  EXPECT_EQ(p.spheres[1].y, 4);
  EXPECT_EQ(p.spheres[1].radius, 0.2);
}

TEST_F(LammpsTest, MapsScaledCoordinatesThroughTheBox) {
  const std::string file = write("s.dump", dump("id xs ys zs radius", "1 0.5 0.25 1 0.1\n", "1"));
  const Particles p = read_lammps_dump(file);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p.spheres[0].x, 5);
  EXPECT_EQ(p.spheres[0].y, -1);
  EXPECT_EQ(p.spheres[0].z, 3);
}

TEST_F(LammpsTest, ReadsUnwrappedCoordinatesAndHalvesDiameter) {
  const std::string file =
      write("u.lammpstrj", dump("id xu yu zu diameter", "1 -12 0 30 0.5\n", "1"));
  const Particles p = read_lammps_dump(file);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p.spheres[0].x, -12);
  EXPECT_EQ(p.spheres[0].z, 30);
  EXPECT_EQ(p.spheres[0].radius, 0.25);
}

TEST_F(LammpsTest, AcceptsTriclinicBoxWithUnscaledCoordinates) {
  const std::string box = "BOX BOUNDS xy xz yz pp pp pp\n0 10 1\n0 10 0\n0 10 0\n";
  const std::string file =
      write("t.dump", "ITEM: UNITS\nlj\n" + dump("x y z radius", "1 2 3 0.5\n", "1", box));
  EXPECT_EQ(read_lammps_dump(file).spheres[0].y, 2);
}

TEST_F(LammpsTest, ReadsChosenScalarColumnOnly) {
  const std::string file =
      write("c.dump", dump("id x y z radius scalar c_speed", "1 0 0 0 1 9 0.5\n2 0 0 0 1 9 2\n"));
  EXPECT_FALSE(read_lammps_dump(file).has_scalar());
  const Particles p = read_lammps_dump(file, "c_speed");
  ASSERT_EQ(p.scalar.size(), 2u);
  EXPECT_EQ(p.scalar[1], 2);
}

TEST_F(LammpsTest, RejectsTriclinicScaledCoordinates) {
  const std::string box = "BOX BOUNDS xy xz yz pp pp pp\n0 10 1\n0 10 0\n0 10 0\n";
  const std::string file = write("ts.dump", dump("xs ys zs radius", "0 0 0 1\n", "1", box));
  EXPECT_TRUE(throws_usage_error([&] { read_lammps_dump(file); },
                                 {file + ":9", "triclinic scaled coordinates are unsupported"}));
}

TEST_F(LammpsTest, RejectsMissingRadiusAndPositionColumns) {
  const std::string no_radius = write("nr.dump", dump("id x y z mass", "1 0 0 0 1\n", "1"));
  EXPECT_TRUE(
      throws_usage_error([&] { read_lammps_dump(no_radius); },
                         {no_radius + ":9", "'radius' or 'diameter'", "id, x, y, z, mass"}));
  const std::string no_position = write("np.dump", dump("id x y zs radius", "1 0 0 0 1\n", "1"));
  EXPECT_TRUE(throws_usage_error([&] { read_lammps_dump(no_position); },
                                 {no_position + ":9", "no position columns"}));
}

TEST_F(LammpsTest, RejectsUnknownScalarColumn) {
  const std::string file = write("us.dump", dump("x y z radius", "0 0 0 1\n", "1"));
  EXPECT_TRUE(throws_usage_error([&] { read_lammps_dump(file, "c_ke"); },
                                 {file, "unknown column 'c_ke'", "x, y, z, radius"}));
}

TEST_F(LammpsTest, RejectsFewerAtomsThanAnnounced) {
  const std::string file = write("few.dump", dump("x y z radius", "0 0 0 1\n", "3"));
  EXPECT_TRUE(throws_usage_error([&] { read_lammps_dump(file); },
                                 {file + ":10", "ends after 1 of the 3 atoms"}));
}

TEST_F(LammpsTest, RejectsBadRows) {
  const std::string count = write("fc.dump", dump("x y z radius", "0 0 0 1\n0 0 1\n"));
  EXPECT_TRUE(throws_usage_error([&] { read_lammps_dump(count); },
                                 {count + ":11", "wrong number of fields", "expected 4, found 3"}));
  const std::string number = write("bn.dump", dump("x y z radius", "0 0 0 1\n0.5.1 0 1 1\n"));
  EXPECT_TRUE(throws_usage_error([&] { read_lammps_dump(number); },
                                 {number + ":11", "column 'x'", "'0.5.1' is not a number"}));
}

TEST_F(LammpsTest, RejectsBadSections) {
  const std::string atoms = write("na.dump", dump("x y z radius", "", "-1"));
  EXPECT_TRUE(throws_usage_error([&] { read_lammps_dump(atoms); },
                                 {atoms + ":4", "NUMBER OF ATOMS", "'-1'"}));
  const std::string bounds =
      write("bb.dump", dump("x y z radius", "", "0", "BOX BOUNDS pp pp pp\n0 10\n0 ten\n0 1\n"));
  EXPECT_TRUE(throws_usage_error([&] { read_lammps_dump(bounds); },
                                 {bounds + ":7", "BOX BOUNDS", "'ten' is not a number"}));
  const std::string cut = write("cut.dump", "ITEM: TIMESTEP\n0\nITEM: BOX BOUNDS pp pp pp\n0 1\n");
  EXPECT_TRUE(throws_usage_error([&] { read_lammps_dump(cut); }, {cut, "file ends inside"}));
  const std::string order = write("o.dump", "ITEM: TIMESTEP\n0\nITEM: ATOMS x y z radius\n");
  EXPECT_TRUE(throws_usage_error([&] { read_lammps_dump(order); },
                                 {order + ":3", "before ITEM: NUMBER OF ATOMS"}));
  const std::string none = write("none.dump", "hello\nworld\n");
  EXPECT_TRUE(throws_usage_error([&] { read_lammps_dump(none); }, {none, "no 'ITEM: ATOMS'"}));
  const std::string missing = path("missing.dump");
  EXPECT_TRUE(throws_usage_error([&] { read_lammps_dump(missing); }, {missing, "cannot open"}));
}

}  // namespace
}  // namespace vki::test
