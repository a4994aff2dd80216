// Reads the first frame of a LAMMPS text dump ("dump ... atom" or "custom" style):
//   ITEM: TIMESTEP / ITEM: NUMBER OF ATOMS / ITEM: BOX BOUNDS ... (3 lines "lo hi", or
//   "lo hi tilt" when the line names "xy xz yz", i.e. a triclinic box) / ITEM: ATOMS <columns>.
// Positions come from the first complete set of x y z, xu yu zu, xs ys zs or xsu ysu zsu;
// scaled ones map to lo + s * (hi - lo), which only holds for orthogonal boxes, so triclinic boxes
// with scaled coordinates are rejected. The radius is 'radius', else 'diameter' halved. The scalar
// is scalar_column when given (it must be an ATOMS column); there is none by default. Other
// ITEM sections (TIME, UNITS, ...) are skipped.
#pragma once

#include <string>

#include "io/particles.hpp"

namespace vki {

// Throws UsageError naming path:line for malformed sections, missing columns, short files, rows
// with the wrong number of fields and fields that are not numbers.
Particles read_lammps_dump(const std::string& path, const std::string& scalar_column = "");

}  // namespace vki
