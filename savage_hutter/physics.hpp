#pragma once
// Savage-Hutter physics in chute coordinates (docs/physics.md §3; Gray, Wieland & Hutter 1999;
// Wang, Hutter & Pudasaini 2004), written once and shared by both schemes. Unknowns per cell:
// w = (h, hu, hv), h the depth along the surface normal, (u, v) the depth-averaged velocity
// along s (downslope) and y (across).
//
//   d_t h    + d_s(h u)                    + d_y(h v)                    = 0
//   d_t (hu) + d_s(h u^2 + beta_s h^2 / 2) + d_y(h u v)                  = h S_s
//   d_t (hv) + d_s(h u v)                  + d_y(h v^2 + beta_y h^2 / 2) = h S_y
//
//   beta_s = K_s g cos(zeta),  beta_y = K_y g cos(zeta)
//   S_s = g sin(zeta) - (u/|U|) mu (g cos(zeta) + kappa u^2)
//   S_y =             - (v/|U|) mu (g cos(zeta) + kappa u^2)
//
// mu the basal friction law (friction.hpp). The bed is the chute's surface except on the dam's
// footprint, a step of the dam's height handled at the faces (dam.hpp), not as a source.
//
// The basal friction is applied as its own phase (friction.hpp `apply_friction`, the law chosen
// by sh.friction), in a form that can only reduce |U| and stops the flow exactly; the rest of S
// is `driving_source`.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/constants.hpp"

namespace cf::sh {

using cf::gravity;  // core/constants.hpp

struct State {
  double h = 0, hu = 0, hv = 0;
};

// Per column of the grid (the profile depends on s only).
struct Column {
  double cos_zeta = 1, sin_zeta = 0, kappa = 0;
};

struct Velocity {
  double u = 0, v = 0;
};

// The wet/dry test: a cell carries a velocity only above the dry depth.
inline bool wet(double h, double dry_depth) { return h > dry_depth; }

// Velocity of a cell; zero below the wet/dry threshold.
inline Velocity velocity(const State& w, double dry_depth) {
  if (!wet(w.h, dry_depth)) return {};
  return {w.hu / w.h, w.hv / w.h};
}

// No material at a cell and its four neighbours (k -+ 1, k -+ nx): nothing to reconstruct.
inline bool dry_neighbourhood(const double* h, std::size_t k, std::size_t nx) {
  return h[k] == 0.0 && h[k - 1] == 0.0 && h[k + 1] == 0.0 && h[k - nx] == 0.0 && h[k + nx] == 0.0;
}

// Earth pressure coefficients (Savage & Hutter 1989; docs/physics.md §3), need delta <= phi:
//   K_s(act/pass) = 2 sec^2(phi) (1 -/+ sqrt(1 - cos^2(phi) sec^2(delta))) - 1
//   K_y(act/pass) = (K_s + 1 -/+ sqrt((K_s - 1)^2 + 4 tan^2(delta))) / 2
// active where the flow expands (d_s u >= 0, d_y v >= 0), passive where it contracts.
inline double earth_pressure_s(double phi, double delta, bool expanding) {
  const double c = std::cos(phi) / std::cos(delta);
  const double root = std::sqrt(std::max(0.0, 1.0 - c * c));
  const double sec2 = 1.0 / (std::cos(phi) * std::cos(phi));
  return 2.0 * sec2 * (expanding ? 1.0 - root : 1.0 + root) - 1.0;
}

inline double earth_pressure_y(double k_s, double delta, bool expanding) {
  const double t = std::tan(delta);
  const double root = std::sqrt((k_s - 1.0) * (k_s - 1.0) + 4.0 * t * t);
  return 0.5 * (k_s + 1.0 + (expanding ? -root : root));
}

// The six coefficients of a model: K active/passive along s and across (K = 1 if isotropic).
struct EarthPressureTable {
  double s_active = 1, s_passive = 1;
  double y_active[2] = {1, 1};   // [s active, s passive] x (y active)
  double y_passive[2] = {1, 1};  // [s active, s passive] x (y passive)
};

inline EarthPressureTable earth_pressure_table(double phi, double delta, bool isotropic) {
  EarthPressureTable k;
  if (isotropic) return k;
  k.s_active = earth_pressure_s(phi, delta, true);
  k.s_passive = earth_pressure_s(phi, delta, false);
  for (int p = 0; p < 2; ++p) {
    const double ks = p == 0 ? k.s_active : k.s_passive;
    k.y_active[p] = earth_pressure_y(ks, delta, true);
    k.y_passive[p] = earth_pressure_y(ks, delta, false);
  }
  return k;
}

// The sign of d_s u (or d_y v) at a cell from its neighbours; a dry (or solid) neighbour has
// no velocity, so its side uses the cell's own value (one-sided difference).
inline double spreading(double u_minus, bool wet_minus, double u, double u_plus, bool wet_plus) {
  return (wet_plus ? u_plus : u) - (wet_minus ? u_minus : u);
}

struct Pressure {
  double beta_s, beta_y;  // K_s g cos(zeta), K_y g cos(zeta)
};

// At rest K is indeterminate between K_act and K_pass (docs/physics.md §6): the Savage-Hutter
// coefficients are those of a yielding material, expanding or contracting. K follows a
// threshold on the strain rate e = d_s u (d_y v across) where the material moves: K_act for
// e >= 0 (a held cell at rest takes the K its balance needs: rest.hpp), K_pass for
// e <= -rest_strain_rate, linear between. The scale is that of the stopping projection
// (docs/physics.md §6, "K of the moving material"): a cell it has just stopped next to one still moving makes
// e of up to CFL mu g cos(zeta) / (2 a), 0.4 - 1.6 /s in the default case (a the wave speed),
// which must not switch K by its factor of about 5 between neighbours.
inline constexpr double rest_strain_rate = 1.0;  // 1/s

// The passive weight in [0, 1] of a velocity difference du over two cells of length dx:
// -e / rest_strain_rate clamped, e = du / (2 dx); `band` = 1 / (2 dx rest_strain_rate).
inline double passive_weight(double du, double band) { return std::clamp(-du * band, 0.0, 1.0); }

// K from d_s u and d_y v at a cell (differences of the neighbours' velocities, `spreading`).
inline Pressure pressure_coefficients(const EarthPressureTable& k, double du_s, double dv_y, double band_s,
                                      double band_y, double cos_zeta) {
  const double a = passive_weight(du_s, band_s), b = passive_weight(dv_y, band_y);
  const double ks = k.s_active + a * (k.s_passive - k.s_active);
  const double ya = k.y_active[0] + a * (k.y_active[1] - k.y_active[0]);
  const double yp = k.y_passive[0] + a * (k.y_passive[1] - k.y_passive[0]);
  const double ky = ya + b * (yp - ya);
  return {ks * gravity * cos_zeta, ky * gravity * cos_zeta};
}

// Physical fluxes along s and across y; `pressure` is the hydrostatic part beta h^2 / 2.
inline State flux_s(const State& w, const Velocity& U, double beta_s) {
  return {w.h * U.u, w.h * U.u * U.u + 0.5 * beta_s * w.h * w.h, w.h * U.u * U.v};
}
inline State flux_y(const State& w, const Velocity& U, double beta_y) {
  return {w.h * U.v, w.h * U.u * U.v, w.h * U.v * U.v + 0.5 * beta_y * w.h * w.h};
}
inline double pressure(double h, double beta) { return 0.5 * beta * h * h; }

// The flux Jacobians times a change D of the state: A(w) D = df/dw D along s, B(w) D across,
//   A = [0 1 0; beta_s h - u^2, 2u, 0; -u v, v, u],  B = [0 0 1; -u v, v, u; beta_y h - v^2, 0, 2v].
inline State jacobian_s(const State& w, const Velocity& U, double beta_s, const State& D) {
  return {D.hu, -U.u * U.u * D.h + 2.0 * U.u * D.hu + beta_s * w.h * D.h, -U.u * U.v * D.h + U.v * D.hu + U.u * D.hv};
}
inline State jacobian_y(const State& w, const Velocity& U, double beta_y, const State& D) {
  return {D.hv, -U.u * U.v * D.h + U.v * D.hu + U.u * D.hv, -U.v * U.v * D.h + 2.0 * U.v * D.hv + beta_y * w.h * D.h};
}

// Largest characteristic speeds: |u| + sqrt(beta_s h) along s, |v| + sqrt(beta_y h) across.
inline double wave_speed(double velocity, double beta, double h) { return std::abs(velocity) + std::sqrt(beta * h); }

// Gravity along the slope, h g sin(zeta); the mass equation and the y momentum have no source.
inline State driving_source(double h, const Column& c) { return {0.0, h * gravity * c.sin_zeta, 0.0}; }

}  // namespace cf::sh
