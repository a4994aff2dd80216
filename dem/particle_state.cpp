#include "dem/particle_state.hpp"

#include <cassert>
#include <initializer_list>
#include <utility>

namespace vki::dem {
namespace {

template <typename T>
void keep_flagged_out(std::vector<T>& values, const std::vector<char>& remove, std::size_t stride) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < remove.size(); ++i) {
    if (remove[i]) continue;
    for (std::size_t s = 0; s < stride; ++s) values[kept * stride + s] = values[i * stride + s];
    ++kept;
  }
  values.resize(kept * stride);
}

}  // namespace

void ParticleState::drop_ghosts() {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &radius}) v->resize(local_count);
  id.resize(local_count);
}

void ParticleState::add_local(double px, double py, double pz, double pvx, double pvy, double pvz,
                              double r, uint32_t global_id) {
  const double record[kGhostRecord] = {
      px, py, pz, pvx, pvy, pvz, 0.0, 0.0, 0.0, r, static_cast<double>(global_id)};
  double migrant[kMigrantRecord];
  for (std::size_t k = 0; k < kGhostRecord; ++k) migrant[k] = record[k];
  for (int s = 0; s < kMaxContacts; ++s) {
    migrant[kGhostRecord + 4 * s] = static_cast<double>(kNoPartner);
    for (int c = 1; c < 4; ++c) migrant[kGhostRecord + 4 * s + c] = 0.0;
  }
  unpack_migrant(migrant);
}

void ParticleState::remove_locals(const std::vector<char>& remove) {
  assert(remove.size() == local_count && total_count() == local_count);
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &radius})
    keep_flagged_out(*v, remove, 1);
  keep_flagged_out(id, remove, 1);
  keep_flagged_out(contact_partner, remove, kMaxContacts);
  for (auto* v : {&spring_x, &spring_y, &spring_z}) keep_flagged_out(*v, remove, kMaxContacts);
  local_count = id.size();
}

void ParticleState::size_forces() {
  for (auto* v : {&fx, &fy, &fz, &tx, &ty, &tz}) v->assign(local_count, 0.0);
}

void ParticleState::pack_ghost(std::size_t i, std::vector<double>& out) const {
  out.insert(out.end(), {x[i], y[i], z[i], vx[i], vy[i], vz[i], wx[i], wy[i], wz[i], radius[i],
                         static_cast<double>(id[i])});
}

void ParticleState::pack_migrant(std::size_t i, std::vector<double>& out) const {
  pack_ghost(i, out);
  for (std::size_t s = i * kMaxContacts; s < (i + 1) * kMaxContacts; ++s) {
    out.insert(out.end(),
               {static_cast<double>(contact_partner[s]), spring_x[s], spring_y[s], spring_z[s]});
  }
}

void ParticleState::unpack_ghost(const double* r) {
  for (auto [v, k] : {std::pair{&x, 0},
                      {&y, 1},
                      {&z, 2},
                      {&vx, 3},
                      {&vy, 4},
                      {&vz, 5},
                      {&wx, 6},
                      {&wy, 7},
                      {&wz, 8},
                      {&radius, 9}}) {
    v->push_back(r[k]);
  }
  id.push_back(static_cast<uint32_t>(r[10]));
}

void ParticleState::unpack_migrant(const double* r) {
  assert(total_count() == local_count);
  unpack_ghost(r);
  for (int s = 0; s < kMaxContacts; ++s) {
    const double* slot = r + kGhostRecord + 4 * s;
    contact_partner.push_back(static_cast<uint32_t>(slot[0]));
    spring_x.push_back(slot[1]);
    spring_y.push_back(slot[2]);
    spring_z.push_back(slot[3]);
  }
  local_count = id.size();
}

}  // namespace vki::dem
