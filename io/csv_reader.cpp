// CSV particle reader; see csv_reader.hpp for the accepted format.
#include "io/csv_reader.hpp"

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "io/particle_rows.hpp"
#include "io/text_fields.hpp"
#include "util/error.hpp"

namespace vki {

namespace {

bool is_skipped(std::string_view line) {
  line = trim(line);
  return line.empty() || line.front() == '#';
}

}  // namespace

Particles read_csv_particles(const std::string& path, const std::string& scalar_column) {
  LineReader reader(path);
  std::string line;
  std::vector<std::string_view> fields;
  std::optional<ParticleRowParser> rows;
  Particles particles;
  particles.source = path;
  while (reader.next(line)) {
    if (is_skipped(line)) continue;
    split(line, ',', fields);
    for (std::string_view& field : fields) field = trim(field);
    if (rows) {
      rows->append(fields, reader, particles);
    } else {
      rows.emplace(std::vector<std::string>(fields.begin(), fields.end()),
                   std::array<std::string, 3>{"x", "y", "z"}, scalar_column, "scalar",
                   reader.where());
    }
  }
  VKI_REQUIRE(rows, UsageError, path << ": no header line (the file is empty or only comments)");
  return particles;
}

}  // namespace vki
