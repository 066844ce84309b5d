#include "dem/contact.hpp"

#include <algorithm>
#include <cmath>

namespace cf::dem {

namespace {

struct Stiffness {
  double normal_force;  // elastic part of F_n
  double c_n, k_t, c_t;
};

Stiffness stiffness(const ContactGeometry& g, const ContactParams& p) {
  if (p.law == Law::linear) {
    return {p.normal_stiffness * g.overlap,
            2.0 * p.normal_damping_ratio * std::sqrt(g.reduced_mass * p.normal_stiffness), p.shear_stiffness,
            2.0 * p.shear_damping_ratio * std::sqrt(g.reduced_mass * p.shear_stiffness)};
  }
  // (P3), damping after Tsuji et al. (1992) in the form of Antypov & Elliott (2011).
  const double a = std::sqrt(g.reduced_radius * g.overlap);  // contact radius
  const double s_n = 2.0 * p.effective_modulus * a;
  const double k_t = 8.0 * p.effective_shear_modulus * a;
  constexpr double f = 1.8257418583505538;  // 2 sqrt(5/6)
  return {4.0 / 3.0 * p.effective_modulus * a * g.overlap, f * p.normal_damping_ratio * std::sqrt(s_n * g.reduced_mass),
          k_t, f * p.shear_damping_ratio * std::sqrt(k_t * g.reduced_mass)};
}

}  // namespace

ContactForce contact_force(const ContactGeometry& g, const ContactParams& p, V3& spring, double dt) {
  const V3 n = g.normal;
  const Stiffness k = stiffness(g, p);
  const double v_n = dot(g.velocity, n);  // > 0 separating; d(delta)/dt = -v_n
  const double f_n = std::max(0.0, k.normal_force - g.first_step_fraction * k.c_n * v_n);
  const V3 v_t = g.velocity - v_n * n;

  // Keep the spring in the tangent plane of the turned contact, with its length.
  const double len = norm(spring);
  V3 xi = spring - dot(spring, n) * n;
  const double len_new = norm(xi);
  if (len_new > 0.0) xi = (len / len_new) * xi;
  xi += dt * v_t;

  V3 f_t = (-k.k_t) * xi - k.c_t * v_t;
  const double cap = p.friction * f_n;  // (P2)
  const double f_t_len = norm(f_t);
  bool sliding = false;
  if (f_t_len > cap) {
    sliding = true;
    f_t = f_t_len > 0.0 ? (cap / f_t_len) * f_t : V3{};
    xi = k.k_t > 0.0 ? (-1.0 / k.k_t) * f_t : V3{};
  }
  spring = xi;
  return {f_n * n + f_t, f_n, sliding};
}

}  // namespace cf::dem
