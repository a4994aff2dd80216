// Column resolution and row parsing shared by the CSV and LAMMPS readers; see particle_rows.hpp.
#include "io/particle_rows.hpp"

#include <algorithm>
#include <utility>

#include "util/error.hpp"

namespace vki {

std::optional<std::size_t> find_column(const std::vector<std::string>& columns,
                                       std::string_view name) {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) return std::nullopt;
  return static_cast<std::size_t>(it - columns.begin());
}

ParticleRowParser::ParticleRowParser(std::vector<std::string> columns,
                                     const std::array<std::string, 3>& position,
                                     const std::string& scalar_column,
                                     std::string_view default_scalar, const std::string& where)
    : columns_(std::move(columns)) {
  const std::string header = " (header has: " + join_names(columns_) + ")";
  for (int axis = 0; axis < 3; ++axis) {
    const auto column = find_column(columns_, position[axis]);
    VKI_REQUIRE(column, UsageError,
                where << ": missing column '" << position[axis] << "'" << header);
    position_[axis] = *column;
  }
  if (const auto radius = find_column(columns_, "radius")) {
    size_column_ = *radius;
  } else if (const auto diameter = find_column(columns_, "diameter")) {
    size_column_ = *diameter;
    size_to_radius_ = 0.5;
  } else {
    throw UsageError(where + ": missing column 'radius' or 'diameter'" + header);
  }
  if (!scalar_column.empty()) {
    scalar_column_ = find_column(columns_, scalar_column);
    VKI_REQUIRE(scalar_column_, UsageError,
                where << ": unknown column '" << scalar_column << "'" << header);
  } else if (!default_scalar.empty()) {
    scalar_column_ = find_column(columns_, default_scalar);
  }
}

void ParticleRowParser::set_scaled_axis(int axis, double lo, double hi) {
  offset_[axis] = lo;
  scale_[axis] = hi - lo;
}

double ParticleRowParser::field(const std::vector<std::string_view>& fields, std::size_t column,
                                const LineReader& at) const {
  const auto value = parse_double(fields[column]);
  VKI_REQUIRE(value, UsageError,
              at.where() << ": column '" << columns_[column] << "': '" << fields[column]
                         << "' is not a number");
  return *value;
}

void ParticleRowParser::append(const std::vector<std::string_view>& fields, const LineReader& at,
                               Particles& out) const {
  VKI_REQUIRE(fields.size() == columns_.size(), UsageError,
              at.where() << ": wrong number of fields: expected " << columns_.size() << ", found "
                         << fields.size());
  Sphere sphere{};
  double* const center[3] = {&sphere.x, &sphere.y, &sphere.z};
  for (int axis = 0; axis < 3; ++axis) {
    *center[axis] = offset_[axis] + scale_[axis] * field(fields, position_[axis], at);
  }
  sphere.radius = size_to_radius_ * field(fields, size_column_, at);
  out.spheres.push_back(sphere);
  if (scalar_column_) out.scalar.push_back(field(fields, *scalar_column_, at));
}

}  // namespace vki
