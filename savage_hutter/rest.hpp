#pragma once
// Rest as a constraint in the TVD-NOC scheme (docs/physics.md §6).
//
// A primary cell is *held* at the start of a double step when it is at rest (u = v = 0) and
// either carries no velocity at all (h at most the dry depth) or its static balance holds,
//   |(h g sin(zeta) - d_s p, -d_y p)| <= mu_s(h) g cos(zeta) h,   p = K_act g cos(zeta) h^2 / 2,
// d_s p the difference of p at the two faces over ds (face depth the mean of the two cells, at a
// wall the depth of the linear profile: phases.hpp wall_slope). Within the double step:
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
#include <cstdint>

#include "savage_hutter/fields.hpp"
#include "savage_hutter/model.hpp"

namespace cf::sh {

// Sets sc.held on the primary grid from w; returns whether a wet cell is held (else the rest
// constraint has nothing to do this double step).
bool mark_held(const Model& m, const Fields& w, Scratch& sc);
// After the first corrector (the primary predictor's slopes still in sc): the quarter volumes
// each primary source gives each staggered target.
void record_given(const Model& m, const Fields& primary, Scratch& sc);
// After the second predictor (the staggered slopes in sc): the quarter volumes each staggered
// source gives each primary target.
void record_taken(const Model& m, const Fields& staggered, Scratch& sc);
// After the second corrector: the exchanges between held primary cells given back.
void return_exchanges(const Model& m, Fields& w, const Scratch& sc);

}  // namespace cf::sh
