// Tests of load_particles: generator specs, dispatch to the readers by extension and content,
// and every rejected spec, whose message must name the spec.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/generators.hpp"
#include "io/npy.hpp"
#include "io/particle_source.hpp"
#include "tests/io/io_test_support.hpp"

namespace vki::test {
namespace {

using SourceTest = IoTest;

const char kCsv[] = "x,y,z,radius,c\n1,2,3,4,5\n";
const char kDump[] =
    "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
    "ITEM: ATOMS x y z radius c\n1 2 3 4 5\n";

TEST_F(SourceTest, Generators) {
  const Particles random = load_particles("random:100");
  EXPECT_EQ(random.source, "random:100");
  EXPECT_EQ(random.spheres[99].x, random_particles(100, 1).spheres[99].x);
  EXPECT_EQ(load_particles("random:100:7").spheres[5].z, random_particles(100, 7).spheres[5].z);
  EXPECT_EQ(load_particles("random:0").size(), 0u);
  EXPECT_EQ(load_particles("lattice:2,3,4").size(), 24u);
  EXPECT_EQ(load_particles("sample").size(), 40000u);
}

TEST_F(SourceTest, FilesByExtensionAndContent) {
  const std::vector<float> row = {1, 2, 3, 4};
  const std::string npy = path("p.npy");
  write_npy_f32(npy, row.data(), 1, 4);
  for (const std::string& file :
       {npy, write("p.csv", kCsv), write("P.CSV", kCsv), write("p.dump", kDump),
        write("p.lammpstrj", kDump), write("frame.txt", kDump)}) {
    const Particles p = load_particles(file);
    ASSERT_EQ(p.size(), 1u) << file;
    EXPECT_EQ(p.spheres[0].radius, 4) << file;
    EXPECT_EQ(p.source, file);
  }
  EXPECT_EQ(load_particles(path("p.csv"), "c").scalar.at(0), 5);
  EXPECT_EQ(load_particles(path("p.dump"), "c").scalar.at(0), 5);
}

TEST_F(SourceTest, RejectsBadGeneratorSpecs) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"random:abc", "whole number"},
      {"random:-5", "whole number"},
      {"random:10x", "whole number"},
      {"random:", "whole number"},
      {"random:1e3", "whole number"},
      {"random:5:x", "SEED"},
      {"random:1:2:3", "random:N"},
      {"random:3000000000", "2147483647"},
      {"lattice:2,3", "2 dimensions"},
      {"lattice:", "lattice:NX,NY,NZ"},
      {"lattice:0,1,1", "NX"},
      {"lattice:1,b,1", "NY"},
      {"lattice:2000,2000,2000", "limit"}};
  for (const auto& [spec, word] : cases) {
    EXPECT_TRUE(throws_usage_error([&] { load_particles(spec); }, {"'" + spec + "'", word}));
  }
  EXPECT_TRUE(throws_usage_error([] { load_particles("sample", "speed"); },
                                 {"'sample'", "scalar column 'speed'"}));
}

TEST_F(SourceTest, RejectsBadFiles) {
  const std::string missing = path("missing.csv");
  EXPECT_TRUE(throws_usage_error([&] { load_particles(missing); }, {missing, "no such file"}));
  const std::string unknown = write("p.xyz", "3\n");
  EXPECT_TRUE(
      throws_usage_error([&] { load_particles(unknown); }, {unknown, "unknown file type '.xyz'"}));
  EXPECT_TRUE(throws_usage_error([&] { load_particles(dir_.string()); }, {"directory"}));
  const std::string npy = path("p.npy");
  write_npy_f32(npy, nullptr, 0, 4);
  EXPECT_TRUE(throws_usage_error([&] { load_particles(npy, "c"); }, {npy, "scalar column 'c'"}));
}

}  // namespace
}  // namespace vki::test
