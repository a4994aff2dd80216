// Spec dispatch for load_particles; see particle_source.hpp.
#include "io/particle_source.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string_view>
#include <vector>

#include "io/csv_reader.hpp"
#include "io/generators.hpp"
#include "io/lammps_reader.hpp"
#include "io/npy.hpp"
#include "io/text_fields.hpp"
#include "util/error.hpp"

namespace vki {

namespace {

std::uint64_t parse_count(std::string_view text, std::string_view what, std::uint64_t min,
                          std::uint64_t max) {
  const auto value = parse_uint(text);
  VKI_REQUIRE(
      value && *value >= min && *value <= max, UsageError,
      what << " must be a whole number from " << min << " to " << max << ", got '" << text << "'");
  return *value;
}

// The arguments after "kind:" of a generator spec, split on `separator`.
std::vector<std::string_view> arguments(std::string_view spec, char separator) {
  std::vector<std::string_view> parts;
  split(spec.substr(spec.find(':') + 1), separator, parts);
  return parts;
}

Particles generate(std::string_view spec) {
  if (spec == "sample") return sample_particles();
  if (spec.starts_with("random:")) {
    const auto parts = arguments(spec, ':');
    VKI_REQUIRE(parts.size() <= 2, UsageError, "expected random:N or random:N:SEED");
    const std::uint64_t n = parse_count(parts[0], "N", 0, kMaxGeneratedParticles);
    const std::uint64_t seed =
        parts.size() == 2
            ? parse_count(parts[1], "SEED", 0, std::numeric_limits<std::uint64_t>::max())
            : 1;
    return random_particles(n, seed);
  }
  const auto parts = arguments(spec, ',');
  VKI_REQUIRE(parts.size() == 3, UsageError,
              "expected lattice:NX,NY,NZ, got " << parts.size() << " dimension"
                                                << (parts.size() == 1 ? "" : "s"));
  std::size_t n[3];
  for (int axis = 0; axis < 3; ++axis) {
    n[axis] = parse_count(parts[axis], std::string("N") + "XYZ"[axis], 1, kMaxGeneratedParticles);
  }
  return lattice_particles(n[0], n[1], n[2]);
}

bool first_line_is_lammps_timestep(const std::string& path) {
  LineReader reader(path);
  std::string line;
  return reader.next(line) && trim(line) == "ITEM: TIMESTEP";
}

Particles read_file(const std::string& path, const std::string& scalar_column) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  VKI_REQUIRE(fs::exists(status), UsageError,
              path << ": no such file (a spec is random:N[:SEED], lattice:NX,NY,NZ, sample, or "
                      "the path of a .npy, .csv or LAMMPS dump file)");
  VKI_REQUIRE(!fs::is_directory(status), UsageError,
              path << ": is a directory, not a particle file");
  std::string extension = fs::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".npy") {
    VKI_REQUIRE(scalar_column.empty(), UsageError,
                path << ": .npy files have no named columns to pick scalar column '"
                     << scalar_column << "' from (the scalar is column 5 of an (N, 5) array)");
    return read_npy_particles(path);
  }
  if (extension == ".csv") return read_csv_particles(path, scalar_column);
  if (extension == ".dump" || extension == ".lammpstrj" || first_line_is_lammps_timestep(path)) {
    return read_lammps_dump(path, scalar_column);
  }
  throw UsageError(path + ": unknown file type '" + extension +
                   "' (expected .npy, .csv, .dump, .lammpstrj, or a LAMMPS dump whose first line "
                   "is 'ITEM: TIMESTEP')");
}

}  // namespace

Particles load_particles(const std::string& spec, const std::string& scalar_column) {
  Particles particles;
  if (spec == "sample" || spec.starts_with("random:") || spec.starts_with("lattice:")) {
    try {
      VKI_REQUIRE(scalar_column.empty(), UsageError,
                  "generated particles have no columns to pick scalar column '" << scalar_column
                                                                                << "' from");
      particles = generate(spec);
    } catch (const UsageError& e) {
      // One place to name the spec, whichever check failed.
      throw UsageError("particle spec '" + spec + "': " + e.what());
    }
  } else {
    particles = read_file(spec, scalar_column);
  }
  particles.source = spec;
  return particles;
}

}  // namespace vki
