#pragma once
// What every DEM contact law shares (docs/physics.md §2; paper §3, §4): the geometry and
// kinematics of one contact, its parameters, the tangential spring with its Coulomb cap (P2),
// and the force. A law (dem/law_*.hpp, listed in dem/models.hpp) supplies only the normal force
// and the stiffnesses at the present overlap; the same law serves particle-particle and
// particle-wall contacts, only the geometry differs (for a wall m* = m_i, R* = r_i and mu =
// tan delta instead of tan phi).
//
// Tangential: incremental spring xi kept in the tangent plane as the contact turns,
//   F_t = -k_t xi - c_t v_t,  |F_t| <= mu F_n (P2); on slip xi = -F_t / k_t, so k_t |xi| = mu F_n.
#include <algorithm>
#include <cmath>

#include "dem/vec.hpp"

namespace cf::dem {

// Geometry and kinematics of one contact as seen from body i.
struct ContactGeometry {
  V3 normal;              // unit, from the partner (or wall) towards i
  double overlap;         // > 0 in contact, m
  V3 velocity;            // velocity of i's contact point relative to the partner's, m/s
  double reduced_mass;    // m*, kg
  double reduced_radius;  // R* = r_i r_j / (r_i + r_j), r_i at a wall, m
  // Fraction of the step that the dashpot acts, 1 but for a contact that began in the last step
  // (see first_step_fraction in dem/step.cpp). Without this the jump of
  // c_n v_n at first touch makes the restitution depend on where the touch falls between steps
  // (an O(dt) error of up to 2 % at e = 0.3 and t_c / 20).
  double first_step_fraction = 1.0;
  // For a rolling resistance (dem/rolling_*.hpp) only: omega_i - omega_j (omega_i at a wall),
  // rad/s, and the reduced moment of inertia I_r of the rolling pair, kg m^2 (set only when the
  // rolling dashpot acts, eta_r > 0: it enters nothing else).
  V3 spin{};
  double rolling_inertia = 0.0;
};

// The velocity of i's contact point relative to its partner's: i and the partner j move at v
// and spin at omega, their contact points at -r_i n and +r_j n; a wall is a partner with
// r_j = 0 and no spin. Pair and wall contacts both build their geometry from this.
inline V3 contact_velocity(V3 relative_velocity, V3 radius_spin_sum, V3 normal) {
  return relative_velocity - cross(radius_spin_sum, normal);  // (v_i - v_j) - (r_i w_i + r_j w_j) x n
}

// Parameters of one kind of contact (particle-particle or particle-wall).
struct ContactParams {
  double normal_stiffness = 1200.0;      // k_n, N/m (linear)
  double shear_stiffness = 1200.0;       // k_s, N/m (linear)
  double normal_damping_ratio = 0.0;     // eta_n (linear) or beta (Hertz-Mindlin)
  double shear_damping_ratio = 0.0;      // eta_s
  double friction = 0.5;                 // mu
  double effective_modulus = 0.0;        // E*, Pa (Hertz-Mindlin)
  double effective_shear_modulus = 0.0;  // G*, Pa (Hertz-Mindlin)
  double rolling_friction = 0.0;         // mu_r, dimensionless (rolling models)
  double rolling_damping = 0.0;          // eta_r (rolling resistance)
};

// What a law gives at the present overlap.
struct Stiffness {
  double normal_force;  // elastic part of F_n, N
  double c_n;           // normal dashpot, N s/m
  double k_t, c_t;      // tangential spring N/m and dashpot N s/m
  double k_n;           // normal contact stiffness dF_n/d(delta), N/m (for the rolling stiffness)
};

struct ContactForce {
  V3 force;       // on i, at the contact point
  double normal;  // F_n >= 0, N
  bool sliding;   // the Coulomb cap (P2) is active
  double k_n;     // the law's normal stiffness at this overlap, N/m
  V3 torque{};    // on i from a rolling resistance, N m (on j: the opposite)
};

// Torque on i from a force applied at its contact point -r_i n: (-r_i n) x F.
inline V3 contact_torque(double radius, V3 normal, V3 force) { return cross((-radius) * normal, force); }

// Keep a history vector in the tangent plane of the turned contact, with its length.
inline V3 in_tangent_plane(V3 spring, V3 n) {
  const double len2 = dot(spring, spring);
  if (len2 > 0.0) {
    const V3 xi = spring - dot(spring, n) * n;
    const double new2 = dot(xi, xi);
    return new2 > 0.0 ? std::sqrt(len2 / new2) * xi : xi;
  }
  return spring;
}

// Force on body i for the law `Law`; `spring` is the tangential spring xi of this contact
// (updated in place). Inline: it is the innermost call of the pair loop.
template <class Law>
inline ContactForce contact_force(const ContactGeometry& g, const ContactParams& p, V3& spring, double dt) {
  const V3 n = g.normal;
  const Stiffness k = Law::stiffness(g, p);
  const double v_n = dot(g.velocity, n);  // > 0 separating; d(delta)/dt = -v_n
  const double f_n = std::max(0.0, k.normal_force - g.first_step_fraction * k.c_n * v_n);
  const V3 v_t = g.velocity - v_n * n;

  V3 xi = in_tangent_plane(spring, n);
  xi += dt * v_t;

  V3 f_t = (-k.k_t) * xi - k.c_t * v_t;
  const double cap = p.friction * f_n;  // (P2)
  const double f_t2 = dot(f_t, f_t);
  bool sliding = false;
  if (f_t2 > cap * cap) {
    sliding = true;
    const double f_t_len = std::sqrt(f_t2);
    f_t = (cap / f_t_len) * f_t;
    xi = k.k_t > 0.0 ? (-1.0 / k.k_t) * f_t : V3{};
  }
  spring = xi;
  return {f_n * n + f_t, f_n, sliding, k.k_n};
}

}  // namespace cf::dem
