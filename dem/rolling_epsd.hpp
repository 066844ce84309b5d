#pragma once
// Elastic-plastic spring-dashpot rolling resistance (docs/physics.md §6): Iwashita & Oda (1998),
// "Rolling resistance at contacts in simulation of shear band development by DEM"; model C of
// Ai, Chen, Rotter & Ooi (2011), "Assessment of rolling resistance models in discrete element
// simulations", Powder Technology 206; LAMMPS `pair granular ... rolling sds`.
// With omega_r = omega_i - omega_j projected on the contact plane, per contact:
//   theta <- theta + omega_r dt (kept in the plane as the contact turns),  M_k = -k_r theta,
//   k_r = 2.25 k_n mu_r^2 R*^2,  |M_k| <= mu_r R* F_n (full mobilisation: theta follows the cap),
//   M = M_k - C_r omega_r while |M_k| < mu_r R* F_n, M = M_k at full mobilisation,
//   C_r = eta_r 2 sqrt(I_r k_r),  I_r = 1 / (1 / (I_i + m_i r_i^2) + 1 / (I_j + m_j r_j^2)),
// k_n the law's normal stiffness at the overlap, mu_r = `dem.rolling_friction`, eta_r =
// `dem.rolling_damping`. M acts on i, -M on j. A sphere on a plane rests while tan zeta <= mu_r
// and otherwise rolls at 5/7 g (sin zeta - mu_r cos zeta) (sliding prevented).
// History: theta, rad, as seen from i (from j it is -theta).
#include <fmt/format.h>

#include <cmath>
#include <string>
#include <string_view>

#include "dem/rolling.hpp"

namespace cf::dem {

struct EpsdRollingResistance {
  static constexpr std::string_view name = "epsd";
  static constexpr bool has_history = true;
  static constexpr bool has_torque = true;

  static std::string describe(const ContactParams& p) {
    return fmt::format("EPSD: k_r = 2.25 k_n mu_r^2 R*^2, |M| <= mu_r R* F_n, mu_r = {}, eta_r = {}",
                       p.rolling_friction, p.rolling_damping);
  }

  // Whether the contact needs I_r (ContactGeometry::rolling_inertia): for the dashpot only.
  static bool uses_inertia(const ContactParams& p) { return p.rolling_damping > 0.0; }

  static V3 torque(const ContactGeometry& g, const ContactParams& p, const ContactForce& f, V3& theta, double dt) {
    const V3 n = g.normal;
    const V3 w_r = g.spin - dot(g.spin, n) * n;
    const double mu = p.rolling_friction, r = g.reduced_radius;
    const double k_r = 2.25 * f.k_n * mu * mu * r * r;
    const double cap = mu * r * f.normal;
    V3 t = in_tangent_plane(theta, n);
    t += dt * w_r;
    V3 m = (-k_r) * t;
    const double m2 = dot(m, m);
    if (m2 > cap * cap) {  // fully mobilised: plastic, no damping
      m = (cap / std::sqrt(m2)) * m;
      theta = k_r > 0.0 ? (-1.0 / k_r) * m : V3{};
      return m;
    }
    theta = t;
    const double c_r = uses_inertia(p) ? 2.0 * p.rolling_damping * std::sqrt(g.rolling_inertia * k_r) : 0.0;
    return m - c_r * w_r;
  }
};

}  // namespace cf::dem
