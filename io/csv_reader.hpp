// Reads particles from a CSV file. The first line that is neither empty nor a '#' comment is the
// header: comma-separated, case-sensitive column names (blanks around them are trimmed). Columns
// x, y, z and one of radius or diameter (halved) are required; the scalar is scalar_column when
// given (which must exist), else a column named 'scalar' if there is one. Other columns are
// ignored. Empty lines and '#' lines are skipped everywhere. "nan" and "inf" are read as numbers;
// rejecting such particles is the renderer's business, not the reader's.
#pragma once

#include <string>

#include "io/particles.hpp"

namespace vki {

// Throws UsageError naming path:line for a missing column, a row with the wrong number of fields
// or a field that is not a number.
Particles read_csv_particles(const std::string& path, const std::string& scalar_column = "");

}  // namespace vki
