#include "dem/cell_list.hpp"

#include <algorithm>
#include <cmath>

namespace vki::dem {

CellList::CellList(const std::array<double, 3>& box, double cell_size, double window_lo,
                   double window_hi) {
  view_.inv_cell_size = 1.0 / cell_size;
  for (int axis = 0; axis < 3; ++axis) {
    view_.global_n[axis] = std::max(1, static_cast<int>(std::ceil(box[axis] / cell_size)));
    view_.n[axis] = view_.global_n[axis];
  }
  const int first = cell_coordinate(window_lo, view_.inv_cell_size, view_.global_n[0]);
  const int last = cell_coordinate(window_hi, view_.inv_cell_size, view_.global_n[0]);
  view_.x_offset = first;
  view_.n[0] = last - first + 1;
  start_.assign(static_cast<std::size_t>(view_.n[0]) * view_.n[1] * view_.n[2] + 1, 0);
  view_.start = start_.data();
}

void CellList::build(const ParticleState& s) {
  const std::size_t count = s.total_count();
  cell_of_.resize(count);
  std::fill(start_.begin(), start_.end(), 0u);
  for (std::size_t i = 0; i < count; ++i) {
    cell_of_[i] = static_cast<uint32_t>(cell_of_position(view_, s.x[i], s.y[i], s.z[i]));
    ++start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  entries_.resize(count);
  fill_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < count; ++i) entries_[fill_[cell_of_[i]]++] = static_cast<uint32_t>(i);
  // Cells hold a handful of particles: insertion sort by id is the cheapest stable order.
  for (std::size_t c = 0; c + 1 < start_.size(); ++c) {
    for (uint32_t a = start_[c] + 1; a < start_[c + 1]; ++a) {
      const uint32_t moving = entries_[a];
      uint32_t b = a;
      for (; b > start_[c] && s.id[entries_[b - 1]] > s.id[moving]; --b)
        entries_[b] = entries_[b - 1];
      entries_[b] = moving;
    }
  }
  view_.entries = entries_.data();
}

CellView CellList::view() const { return view_; }

}  // namespace vki::dem
