// The per-particle kernel of a DEM step, written once for the CPU backend and a later CUDA one:
// particle_force() sums the contacts of one owned particle (neighbours through the cell list,
// then the six walls), gravity and gas drag, and rewrites that particle's spring history;
// integrate_particle() advances it by semi-implicit (symplectic) Euler. Each call writes only
// particle i's outputs, so any split of the particle range over threads is race free.
#pragma once

#include <cstdint>

#include "dem/cell_list.hpp"
#include "dem/contact_model.hpp"
#include "dem/gas_flow.hpp"
#include "dem/particle_state.hpp"
#include "dem/portable.hpp"

namespace vki::dem {

struct StepParameters {
  ContactParameters contact;
  double density;
  double box[3];
  double gravity[3];
  GasField gas;
  double time;  // of the state the forces are computed for
};

// Raw views of ParticleState: owned and ghost kinematics, owned forces and history.
struct ParticleArrays {
  double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz;
  const double* radius;
  const uint32_t* id;
  double *fx, *fy, *fz, *tx, *ty, *tz;
  uint32_t* partner;
  double *spring_x, *spring_y, *spring_z;
};

VKI_DEM_HD inline double mass_of(double density, double r) {
  return density * 4.18879020478639098 * r * r * r;  // 4/3 pi r^3
}

// The spring history of one particle during its force sum: the last step's slots are read by
// partner id, the contacts of this step are written in the order met (contacts that ended drop).
struct ContactHistory {
  uint32_t old_partner[kMaxContacts];
  Vec3 old_spring[kMaxContacts];
  uint32_t partner[kMaxContacts];
  Vec3 spring[kMaxContacts];
  int count;
};

VKI_DEM_HD inline Vec3 previous_spring(const ContactHistory& h, uint32_t partner) {
  for (int s = 0; s < kMaxContacts; ++s) {
    if (h.old_partner[s] == partner) return h.old_spring[s];
  }
  return {0.0, 0.0, 0.0};
}

VKI_DEM_HD inline void add_contact_with_history(const StepParameters& p, uint32_t partner,
                                                const ContactKinematics& c, ContactHistory& h,
                                                Vec3& force, Vec3& torque) {
  Vec3 spring = previous_spring(h, partner);
  add_contact(p.contact, c, spring, force, torque);
  if (h.count < kMaxContacts) {
    h.partner[h.count] = partner;
    h.spring[h.count] = spring;
    ++h.count;
  }
}

VKI_DEM_HD inline void particle_force(uint32_t i, const StepParameters& p, const ParticleArrays& a,
                                      const CellView& cells) {
  ContactHistory h;
  h.count = 0;
  for (int s = 0; s < kMaxContacts; ++s) {
    const uint32_t slot = i * kMaxContacts + s;
    h.old_partner[s] = a.partner[slot];
    h.old_spring[s] = {a.spring_x[slot], a.spring_y[slot], a.spring_z[slot]};
  }
  const Vec3 pi = {a.x[i], a.y[i], a.z[i]};
  const Vec3 vi = {a.vx[i], a.vy[i], a.vz[i]};
  const Vec3 wi = {a.wx[i], a.wy[i], a.wz[i]};
  const double ri = a.radius[i];
  const double mi = mass_of(p.density, ri);
  Vec3 force = {0.0, 0.0, 0.0}, torque = {0.0, 0.0, 0.0};

  const int cx = cell_coordinate(pi.x, cells.inv_cell_size, cells.global_n[0]);
  const int cy = cell_coordinate(pi.y, cells.inv_cell_size, cells.global_n[1]);
  const int cz = cell_coordinate(pi.z, cells.inv_cell_size, cells.global_n[2]);
  for (int gz = cz - 1; gz <= cz + 1; ++gz) {
    if (gz < 0 || gz >= cells.n[2]) continue;
    for (int gy = cy - 1; gy <= cy + 1; ++gy) {
      if (gy < 0 || gy >= cells.n[1]) continue;
      for (int gx = cx - 1; gx <= cx + 1; ++gx) {
        if (gx < cells.x_offset || gx >= cells.x_offset + cells.n[0]) continue;
        const int cell = window_cell(cells, gx, gy, gz);
        for (uint32_t e = cells.start[cell]; e < cells.start[cell + 1]; ++e) {
          const uint32_t j = cells.entries[e];
          if (j == i) continue;
          const Vec3 d = pi - Vec3{a.x[j], a.y[j], a.z[j]};
          const double rj = a.radius[j];
          const double reach = ri + rj;
          const double distance2 = dot(d, d);
          if (distance2 >= reach * reach || distance2 == 0.0) continue;
          const double distance = sqrt(distance2);
          const double mj = mass_of(p.density, rj);
          ContactKinematics c;
          c.n = d * (1.0 / distance);
          c.overlap = reach - distance;
          c.m_eff = mi * mj / (mi + mj);
          c.r_i = ri;
          c.v_rel = vi - Vec3{a.vx[j], a.vy[j], a.vz[j]};
          c.w_sum = wi * ri + Vec3{a.wx[j], a.wy[j], a.wz[j]} * rj;
          add_contact_with_history(p, a.id[j], c, h, force, torque);
        }
      }
    }
  }

  // Walls at 0 and box[axis]; a wall is a partner of infinite mass at rest.
  const double position[3] = {pi.x, pi.y, pi.z};
  for (int wall = 0; wall < 6; ++wall) {
    const int axis = wall / 2;
    const bool upper = wall % 2 == 1;
    const double gap = upper ? p.box[axis] - position[axis] : position[axis];
    if (gap >= ri) continue;
    ContactKinematics c;
    c.n = {0.0, 0.0, 0.0};
    (axis == 0 ? c.n.x : axis == 1 ? c.n.y : c.n.z) = upper ? -1.0 : 1.0;
    c.overlap = ri - gap;
    c.m_eff = mi;
    c.r_i = ri;
    c.v_rel = vi;
    c.w_sum = wi * ri;
    add_contact_with_history(p, kFirstWallId + wall, c, h, force, torque);
  }

  force = force + Vec3{p.gravity[0], p.gravity[1], p.gravity[2]} * mi +
          gas_drag(p.gas, mi, pi, vi, p.time);

  a.fx[i] = force.x;
  a.fy[i] = force.y;
  a.fz[i] = force.z;
  a.tx[i] = torque.x;
  a.ty[i] = torque.y;
  a.tz[i] = torque.z;
  for (int s = 0; s < kMaxContacts; ++s) {
    const uint32_t slot = i * kMaxContacts + s;
    const bool used = s < h.count;
    a.partner[slot] = used ? h.partner[s] : kNoPartner;
    a.spring_x[slot] = used ? h.spring[s].x : 0.0;
    a.spring_y[slot] = used ? h.spring[s].y : 0.0;
    a.spring_z[slot] = used ? h.spring[s].z : 0.0;
  }
}

// Semi-implicit Euler: velocities from this step's forces, then positions from the new
// velocities; solid spheres (moment of inertia 2/5 m r^2).
VKI_DEM_HD inline void integrate_particle(uint32_t i, double density, double dt,
                                          const ParticleArrays& a) {
  const double r = a.radius[i];
  const double m = mass_of(density, r);
  const double dv = dt / m, dw = dt / (0.4 * m * r * r);  // per unit force, torque
  a.vx[i] += a.fx[i] * dv;
  a.vy[i] += a.fy[i] * dv;
  a.vz[i] += a.fz[i] * dv;
  a.wx[i] += a.tx[i] * dw;
  a.wy[i] += a.ty[i] * dw;
  a.wz[i] += a.tz[i] * dw;
  a.x[i] += a.vx[i] * dt;
  a.y[i] += a.vy[i] * dt;
  a.z[i] += a.vz[i] * dt;
}

}  // namespace vki::dem
