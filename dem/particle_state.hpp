// The particles of one rank as structure-of-arrays, the layout a CUDA backend uses unchanged:
// the first local_count entries are owned here, the rest are ghost copies of neighbours'
// particles near the slab boundaries (positions, velocities, radius and id only). Each owned
// particle carries kMaxContacts slots of tangential spring history keyed by the partner's global
// id (particle ids, or kFirstWallId + wall for the six walls).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace vki::dem {

// Twelve is the kissing number of equal spheres; a contact beyond it keeps no spring history.
inline constexpr int kMaxContacts = 12;
inline constexpr uint32_t kNoPartner = 0xFFFFFFFFu;
inline constexpr uint32_t kFirstWallId = 0xFFFFFFF0u;  // walls -x, +x, -y, +y, -z, +z follow

struct ParticleState {
  // Owned and ghost particles.
  std::vector<double> x, y, z, vx, vy, vz, wx, wy, wz, radius;
  std::vector<uint32_t> id;
  // Owned particles only.
  std::vector<double> fx, fy, fz, tx, ty, tz;  // force and torque of the current step
  std::vector<uint32_t> contact_partner;       // kMaxContacts per particle
  std::vector<double> spring_x, spring_y, spring_z;
  std::size_t local_count = 0;

  std::size_t total_count() const { return id.size(); }
  // Drops the ghosts.
  void drop_ghosts();
  // Appends an owned particle with no contact history; call before any ghost is added.
  void add_local(double px, double py, double pz, double pvx, double pvy, double pvz, double r,
                 uint32_t global_id);
  // Removes the owned particles whose flag is set, keeping the others' order; no ghosts allowed.
  void remove_locals(const std::vector<char>& remove);
  // Sizes the force arrays for the owned particles.
  void size_forces();

  // Flat records of doubles for messages between ranks (ids and partners are exact in a double).
  // A ghost record is what a neighbour's force loop reads; a migrant record is the whole particle.
  static constexpr std::size_t kGhostRecord = 11;
  static constexpr std::size_t kMigrantRecord = kGhostRecord + 4 * kMaxContacts;
  void pack_ghost(std::size_t i, std::vector<double>& out) const;
  void pack_migrant(std::size_t i, std::vector<double>& out) const;
  // Appends a ghost; any number may follow the owned particles.
  void unpack_ghost(const double* record);
  // Appends an owned particle with its history; no ghosts allowed.
  void unpack_migrant(const double* record);
};

}  // namespace vki::dem
