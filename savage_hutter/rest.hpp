#pragma once
// Rest as a constraint in the TVD-NOC scheme (docs/physics.md §6).
//
// A primary cell is *held* at the start of a double step (2 dt) when it carries no velocity
// (h at most the dry depth) or when the friction stops it within the step: its momentum and the
// driving impulse are within what the friction holds,
//   |h U| + 2 dt |D| <= 2 dt mu_s(h) g cos(zeta) h,   D = (h g sin(zeta) - d_s p_s, -d_y p_y),
// p = K g cos(zeta) h^2 / 2, for some K_s in [K_act, K_pass] and K_y within its four values (at
// rest K is indeterminate: the balance takes the K it needs), d_s p the difference of p at the
// two faces over ds (face depth the mean of the two cells, at a wall the depth of the linear
// profile: phases.hpp wall_slope). For U = 0 this is the static balance |D| <= mu_s g cos h.
// A held cell's momentum is set to zero (the friction's work). Within the double step:
//   - a held source predicts no velocity, so it carries no mass flux;
//   - a target whose open sources are all held is at rest (its momentum is zero): the staggered
//     cell built from rest cells is at rest too;
//   - the mass the staggered averaging moves between two held primary cells (through the
//     quarters of a staggered cell, primary -> staggered -> primary) is given back: primary i
//     gives the volume g_i to staggered t, t gives n_j of its N_t to primary j, so i's share
//     reaching j is g_i n_j / N_t; for every pair of held neighbours i != j around t the two
//     shares are exchanged back. Pairwise, so the scheme stays conservative; with every source
//     of t held N_t = sum g and a held cell among held cells gets its depth back to round-off.
// Mass between a held cell and a moving one is exchanged as the scheme does (deposition).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "savage_hutter/fields.hpp"
#include "savage_hutter/model.hpp"
#include "savage_hutter/phases.hpp"

namespace cf::sh {

// The depths at the two faces of cell k along `stride` (the mean with an open neighbour, the
// linear profile's depth at a wall).
inline void face_depths(const Model& m, const double* h, std::size_t k, std::size_t stride, double& minus,
                        double& plus) {
  const int side = wall_side(m, k, stride);
  const double wall = h[k] + 0.5 * side * wall_slope(h, k, stride, side);
  minus = m.kind[k - stride] == cell_solid ? wall : 0.5 * (h[k] + h[k - stride]);
  plus = m.kind[k + stride] == cell_solid ? wall : 0.5 * (h[k] + h[k + stride]);
}

// The driving force per area along one direction, f - K G (f gravity along the bed, G the
// pressure difference per unit K), with K chosen within [lo, hi] as the balance needs: the one
// nearest to f / G (docs/physics.md §6, "Rest as a constraint").
inline double least_drive(double f, double G, double lo, double hi) {
  if (G == 0.0) return f;
  return f - std::clamp(f / G, lo, hi) * G;
}

// The static balance above at primary cell k (storage column ix): |D| with K where the balance
// needs it, and the most the basal friction holds, mu_s(h) g cos(zeta) h (both per area).
struct Balance {
  double drive = 0, hold = 0;
};

template <class Law>
inline Balance static_balance(const Model& m, const Law& law, const double* h, std::size_t ix, std::size_t k) {
  const Column& c = m.primary.column[ix];
  const double g_cos = gravity * c.cos_zeta;
  const EarthPressureTable& K = m.p.k;
  double sm, sp, ym, yp;
  face_depths(m, h, k, 1, sm, sp);
  face_depths(m, h, k, m.nx, ym, yp);
  const double gs = (pressure(sp, g_cos) - pressure(sm, g_cos)) / m.grid.ds;  // per unit K
  const double gy = (pressure(yp, g_cos) - pressure(ym, g_cos)) / m.grid.dy;
  const double ds = least_drive(h[k] * gravity * c.sin_zeta, gs, std::min(K.s_active, K.s_passive),
                                std::max(K.s_active, K.s_passive));
  const double dy = least_drive(0.0, gy, std::min({K.y_active[0], K.y_active[1], K.y_passive[0], K.y_passive[1]}),
                                std::max({K.y_active[0], K.y_active[1], K.y_passive[0], K.y_passive[1]}));
  return {std::hypot(ds, dy), law.static_limit(h[k]) * g_cos * h[k]};
}

// Whether a wet cell with momentum (hu, hv) comes to rest within dt, the stopping projection
// with K where the balance needs it: its momentum and the driving impulse within the friction's,
// |h U| + dt |D| <= dt mu_s(h) g cos(zeta) h (at rest: |D| <= mu_s g cos(zeta) h).
template <class Law>
inline bool stops(const Model& m, const Law& law, const double* h, double hu, double hv, std::size_t ix, std::size_t k,
                  double dt) {
  const Balance b = static_balance(m, law, h, ix, k);
  return std::hypot(hu, hv) + dt * b.drive <= dt * b.hold;
}

// Sets sc.held on the primary grid from w: the fluid cells without velocity (h below the dry
// depth) and those that `stop` within dt (a double step); sets their momentum to zero. Returns
// whether a cell with material is held (else the rest constraint has nothing to do).
bool mark_held(const Model& m, Fields& w, Scratch& sc, double dt);
// After the first corrector (the primary predictor's slopes still in sc): the quarter volumes
// each primary source gives each staggered target.
void record_given(const Model& m, const Fields& primary, Scratch& sc);
// After the second predictor (the staggered slopes in sc): the quarter volumes each staggered
// source gives each primary target.
void record_taken(const Model& m, const Fields& staggered, Scratch& sc);
// After the second corrector: the exchanges between held primary cells given back.
void return_exchanges(const Model& m, Fields& w, const Scratch& sc);

}  // namespace cf::sh
