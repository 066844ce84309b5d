#pragma once
// The contact law of the DEM (paper §3, §4; REFERENCE.md §2), one function for particle-
// particle and particle-wall contacts: only the geometry differs (for a wall m* = m_i and
// R* = r_i; mu = tan delta instead of tan phi).
//
// Linear Kelvin-Voigt, never tensile:
//   F_n = max(0, k_n delta + c_n d(delta)/dt),   c_n = 2 eta_n sqrt(m* k_n)          (P1)
// Hertz-Mindlin (P3):
//   F_n = max(0, 4/3 E* sqrt(R*) delta^(3/2) + 2 sqrt(5/6) beta sqrt(S_n m*) d(delta)/dt),
//   S_n = 2 E* sqrt(R* delta), k_t = 8 G* sqrt(R* delta)
// Tangential: incremental spring xi kept in the tangent plane as the contact turns,
//   F_t = -k_s xi - c_s v_t,  |F_t| <= mu F_n (P2); on slip xi = -F_t / k_s, so k_s |xi| = mu F_n.
#include "dem/vec.hpp"

namespace cf::dem {

enum class Law { linear, hertz_mindlin };

// Geometry and kinematics of one contact as seen from body i.
struct ContactGeometry {
  V3 normal;              // unit, from the partner (or wall) towards i
  double overlap;         // > 0 in contact, m
  V3 velocity;            // velocity of i's contact point relative to the partner's, m/s
  double reduced_mass;    // m*, kg
  double reduced_radius;  // R*, m (Hertz-Mindlin)
  // Fraction of the step that the dashpot acts, 1 but for a contact that began in the last step
  // (see first_step_fraction in dem/step.cpp). Without this the jump of
  // c_n v_n at first touch makes the restitution depend on where the touch falls between steps
  // (an O(dt) error of up to 2 % at e = 0.3 and t_c / 20).
  double first_step_fraction = 1.0;
};

// Parameters of one kind of contact (particle-particle or particle-wall).
struct ContactParams {
  Law law = Law::linear;
  double normal_stiffness = 1200.0;      // k_n, N/m (linear)
  double shear_stiffness = 1200.0;       // k_s, N/m (linear)
  double normal_damping_ratio = 0.0;     // eta_n (linear) or beta (Hertz-Mindlin)
  double shear_damping_ratio = 0.0;      // eta_s
  double friction = 0.5;                 // mu
  double effective_modulus = 0.0;        // E*, Pa (Hertz-Mindlin)
  double effective_shear_modulus = 0.0;  // G*, Pa (Hertz-Mindlin)
};

struct ContactForce {
  V3 force;       // on i, at the contact point
  double normal;  // F_n >= 0, N
  bool sliding;   // the Coulomb cap (P2) is active
};

// Force on body i; `spring` is the tangential spring xi of this contact (updated in place).
ContactForce contact_force(const ContactGeometry& g, const ContactParams& p, V3& spring, double dt);

// Torque on i from a force applied at its contact point -r_i n: (-r_i n) x F.
inline V3 contact_torque(double radius, V3 normal, V3 force) { return cross((-radius) * normal, force); }

}  // namespace cf::dem
