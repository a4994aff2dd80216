// Turns rows of named text columns into particles; shared by the CSV and LAMMPS readers so both
// resolve radius/diameter and the scalar column the same way and report bad rows the same way.
// A row gives x y z from three position columns (optionally mapped from box-scaled to absolute
// coordinates), the radius from 'radius' or else 'diameter' (halved), and an optional scalar.
// Columns that are not used are never parsed, so they may hold anything (element names, say).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/particles.hpp"
#include "io/text_fields.hpp"

namespace vki {

class ParticleRowParser {
 public:
  // `where` ("path:line" of the header) prefixes errors about the header itself. A non-empty
  // scalar_column must be among the columns; an empty one picks default_scalar if present
  // (an empty default_scalar means no scalar).
  ParticleRowParser(std::vector<std::string> columns, const std::array<std::string, 3>& position,
                    const std::string& scalar_column, std::string_view default_scalar,
                    const std::string& where);

  // Makes position column `axis` box-scaled: the value v stands for lo + v * (hi - lo).
  void set_scaled_axis(int axis, double lo, double hi);

  // Appends the particle of one row; errors name at.where() and the offending column.
  void append(const std::vector<std::string_view>& fields, const LineReader& at,
              Particles& out) const;

 private:
  double field(const std::vector<std::string_view>& fields, std::size_t column,
               const LineReader& at) const;

  std::vector<std::string> columns_;
  std::array<std::size_t, 3> position_{};
  std::array<double, 3> offset_{0, 0, 0};
  std::array<double, 3> scale_{1, 1, 1};
  std::size_t size_column_ = 0;
  double size_to_radius_ = 1;
  std::optional<std::size_t> scalar_column_;
};

// Index of `name` among `columns`, if present.
std::optional<std::size_t> find_column(const std::vector<std::string>& columns,
                                       std::string_view name);

}  // namespace vki
