// The soft-sphere contact law for one contact, seen from particle i: a linear spring-dashpot
// along the normal (damping chosen from the restitution coefficient and the pair's effective
// mass) and a tangential spring with Coulomb friction (Cundall-Strack). The normal force is not
// clipped at zero, so the set restitution holds exactly for the continuous model (the
// damping formula assumes it); the slight pull at the end of a contact is the price.
#pragma once

#include "dem/portable.hpp"

namespace vki::dem {

struct ContactParameters {
  double kn, kt, friction;
  double damping_factor;  // gamma_n = damping_factor * sqrt(m_eff * kn)
  double dt;
};

// One contact's geometry and motion: n is the unit normal pointing from the partner to i,
// overlap = r_i + r_j - distance > 0, v_rel = v_i - v_j, w_sum = r_i w_i + r_j w_j (a wall has
// r_j w_j = 0 and v_j = 0).
struct ContactKinematics {
  Vec3 n;
  double overlap;
  double m_eff;
  double r_i;
  Vec3 v_rel, w_sum;
};

// Adds the contact's force and torque on i to force and torque, and advances spring (the
// tangential displacement, kept in the tangent plane and capped at the Coulomb limit).
VKI_DEM_HD inline void add_contact(const ContactParameters& p, const ContactKinematics& c,
                                   Vec3& spring, Vec3& force, Vec3& torque) {
  const Vec3 n = c.n;
  const double gamma_n = p.damping_factor * sqrt(c.m_eff * p.kn);
  const double normal = p.kn * c.overlap - gamma_n * dot(c.v_rel, n);

  // Velocity of i's surface relative to the partner's at the contact point, tangential part.
  const Vec3 v_contact = c.v_rel - cross(c.w_sum, n);
  const Vec3 v_t = v_contact - n * dot(v_contact, n);

  // The old spring follows the contact plane as the pair rolls: project it, keep its length.
  const double old_length = length(spring);
  Vec3 s = spring - n * dot(spring, n);
  const double projected_length = length(s);
  if (projected_length > 0.0) s = s * (old_length / projected_length);
  s = s + v_t * p.dt;

  Vec3 tangential = s * (-p.kt);
  const double limit = p.friction * fabs(normal);
  const double magnitude = length(tangential);
  if (magnitude > limit) {
    // Sliding: the force sits on the Coulomb cone and the spring shrinks to match it.
    tangential = tangential * (limit / magnitude);
    s = tangential * (-1.0 / p.kt);
  }
  spring = s;
  force = force + n * normal + tangential;
  torque = torque + cross(tangential, n) * c.r_i;  // (-r_i n) x F_t
}

}  // namespace vki::dem
