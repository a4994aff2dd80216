// The cell list for the neighbour search: a grid of cubes at least one largest diameter wide,
// aligned to the box origin so that every rank's grid is a window of the same global grid. Each
// cell lists its particles in ascending global id, so a particle's contacts are always summed in
// the same order, whatever the rank count or local ordering: 1 rank and N ranks agree bit for bit.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "dem/particle_state.hpp"
#include "dem/portable.hpp"

namespace vki::dem {

// What the force loop reads; plain pointers so a CUDA backend can use it as is.
struct CellView {
  double inv_cell_size;
  int global_n[3];          // cells of the whole box per axis
  int x_offset;             // global x index of this window's first cell
  int n[3];                 // cells of this window
  const uint32_t* start;    // n[0] * n[1] * n[2] + 1 offsets into entries
  const uint32_t* entries;  // particle indices, cell by cell, ascending id within a cell
};

// Global cell coordinate of a position along one axis; outside the box clamps to the edge cell
// (walls are soft, so particles poke out a little), NaN to the first.
VKI_DEM_HD inline int cell_coordinate(double position, double inv_cell_size, int cells) {
  const double c = floor(position * inv_cell_size);
  if (!(c >= 0.0)) return 0;
  if (c > cells - 1) return cells - 1;
  return static_cast<int>(c);
}

// Index of the window cell that holds global cell (gx, gy, gz); gx must lie in the window.
VKI_DEM_HD inline int window_cell(const CellView& v, int gx, int gy, int gz) {
  return ((gz * v.n[1]) + gy) * v.n[0] + (gx - v.x_offset);
}

// Window cell of a position, as build() sorts particles: x outside the window clamps to its edge.
VKI_DEM_HD inline int cell_of_position(const CellView& v, double x, double y, double z) {
  const int x_last = v.x_offset + v.n[0] - 1;
  int gx = cell_coordinate(x, v.inv_cell_size, v.global_n[0]);
  gx = gx < v.x_offset ? v.x_offset : (gx > x_last ? x_last : gx);
  return window_cell(v, gx, cell_coordinate(y, v.inv_cell_size, v.global_n[1]),
                     cell_coordinate(z, v.inv_cell_size, v.global_n[2]));
}

class CellList {
 public:
  // A window covering global x cells [first_x, last_x] and the whole box in y and z.
  CellList(const std::array<double, 3>& box, double cell_size, double window_lo, double window_hi);
  // Sorts all particles (owned and ghosts) into cells; x outside the window clamps to its edge.
  void build(const ParticleState& state);
  CellView view() const;

 private:
  CellView view_{};
  std::vector<uint32_t> start_, entries_, cell_of_, fill_;
};

}  // namespace vki::dem
