// LAMMPS text dump reader; see lammps_reader.hpp for the accepted format.
#include "io/lammps_reader.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "io/particle_rows.hpp"
#include "io/text_fields.hpp"
#include "util/error.hpp"

namespace vki {

namespace {

struct Box {
  std::array<double, 3> lo{}, hi{};
  bool triclinic = false;
};

struct PositionColumns {
  std::array<std::string, 3> names;
  bool scaled;
};

const PositionColumns kPositionChoices[] = {
    {{"x", "y", "z"}, false},
    {{"xu", "yu", "zu"}, false},
    {{"xs", "ys", "zs"}, true},
    {{"xsu", "ysu", "zsu"}, true},
};

void read_section_line(LineReader& reader, std::string& line, std::string_view section) {
  VKI_REQUIRE(reader.next(line), UsageError,
              reader.where() << ": file ends inside ITEM: " << section);
}

std::uint64_t read_atom_count(LineReader& reader) {
  std::string line;
  read_section_line(reader, line, "NUMBER OF ATOMS");
  const auto count = parse_uint(trim(line));
  VKI_REQUIRE(count, UsageError,
              reader.where() << ": NUMBER OF ATOMS: '" << trim(line) << "' is not a whole number");
  return *count;
}

// `item` is the text after "ITEM: ", e.g. "BOX BOUNDS xy xz yz pp pp pp".
Box read_box(LineReader& reader, std::string_view item) {
  std::vector<std::string_view> fields;
  split_blanks(item, fields);
  Box box;
  for (std::string_view field : fields) box.triclinic = box.triclinic || field == "xy";
  const std::size_t expected = box.triclinic ? 3 : 2;
  std::string line;
  for (int axis = 0; axis < 3; ++axis) {
    read_section_line(reader, line, "BOX BOUNDS");
    split_blanks(line, fields);
    VKI_REQUIRE(fields.size() == expected, UsageError,
                reader.where() << ": BOX BOUNDS: expected " << expected << " numbers, found "
                               << fields.size());
    double* const bounds[2] = {&box.lo[axis], &box.hi[axis]};
    for (int i = 0; i < 2; ++i) {
      const auto value = parse_double(fields[i]);
      VKI_REQUIRE(value, UsageError,
                  reader.where() << ": BOX BOUNDS: '" << fields[i] << "' is not a number");
      *bounds[i] = *value;
    }
  }
  return box;
}

Particles read_atoms(LineReader& reader, std::string_view item,
                     std::optional<std::uint64_t> atom_count, const std::optional<Box>& box,
                     const std::string& scalar_column) {
  const std::string header = reader.where();
  VKI_REQUIRE(atom_count, UsageError, header << ": ITEM: ATOMS comes before ITEM: NUMBER OF ATOMS");
  std::vector<std::string_view> fields;
  split_blanks(item, fields);
  const std::vector<std::string> columns(fields.begin() + 1, fields.end());  // after "ATOMS"

  const PositionColumns* position = nullptr;
  for (const PositionColumns& choice : kPositionChoices) {
    bool complete = true;
    for (const std::string& name : choice.names) complete = complete && find_column(columns, name);
    if (complete) {
      position = &choice;
      break;
    }
  }
  VKI_REQUIRE(position, UsageError,
              header << ": no position columns: need x y z, xu yu zu, xs ys zs or xsu ysu zsu"
                     << " (header has: " << join_names(columns) << ")");
  ParticleRowParser rows(columns, position->names, scalar_column, "", header);
  if (position->scaled) {
    VKI_REQUIRE(box, UsageError, header << ": scaled coordinates need ITEM: BOX BOUNDS first");
    VKI_REQUIRE(!box->triclinic, UsageError,
                header << ": triclinic scaled coordinates are unsupported; dump x y z or xu yu zu");
    for (int axis = 0; axis < 3; ++axis) rows.set_scaled_axis(axis, box->lo[axis], box->hi[axis]);
  }

  Particles particles;
  particles.source = reader.path();
  std::string line;
  for (std::uint64_t i = 0; i < *atom_count; ++i) {
    VKI_REQUIRE(reader.next(line), UsageError,
                reader.where() << ": file ends after " << i << " of the " << *atom_count
                               << " atoms that NUMBER OF ATOMS announces");
    split_blanks(line, fields);
    rows.append(fields, reader, particles);
  }
  return particles;
}

}  // namespace

Particles read_lammps_dump(const std::string& path, const std::string& scalar_column) {
  LineReader reader(path);
  std::optional<std::uint64_t> atom_count;
  std::optional<Box> box;
  std::string line;
  while (reader.next(line)) {
    const std::string_view text = trim(line);
    // Lines outside the sections read below (the timestep value, say) need no checking.
    if (!text.starts_with("ITEM:")) continue;
    const std::string_view item = trim(text.substr(5));
    if (item == "NUMBER OF ATOMS") {
      atom_count = read_atom_count(reader);
    } else if (item.starts_with("BOX BOUNDS")) {
      box = read_box(reader, item);
    } else if (item == "ATOMS" || item.starts_with("ATOMS ")) {
      return read_atoms(reader, item, atom_count, box, scalar_column);
    }
  }
  throw UsageError(path + ": no 'ITEM: ATOMS' section; is this a LAMMPS text dump?");
}

}  // namespace vki
