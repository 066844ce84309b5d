#pragma once
// Phases shared by both schemes, each a loop over the cells of one grid (OpenMP over rows).
#include "savage_hutter/fields.hpp"
#include "savage_hutter/model.hpp"

namespace cf::sh {

struct WaveSpeeds {
  double s = 0, y = 0;  // max |u| + sqrt(beta_s h), max |v| + sqrt(beta_y h), m/s
};

// Over the open cells of the primary grid, with the larger (passive) K.
WaveSpeeds max_wave_speeds(const Model& m, const Fields& w);
// The CFL step: cfl / (a_s / ds + a_y / dy) (the y term absent in one dimension).
double cfl_step(const Model& m, const WaveSpeeds& a);
// Coulomb friction over dt on every updated cell of a grid (physics.hpp apply_friction), then
// no momentum below the dry depth.
void friction_phase(const Model& m, const Layer& L, Fields& w, double dt);
// Empty the sink cells of the primary grid; returns the volume they held (m3).
double collect_sinks(const Model& m, Fields& w);
// The central schemes carry a trace of mass ahead of every front, one cell per step, which
// would soon cover the grid with depths of 1e-300 m (and denormal arithmetic). Depths below
// `trace_depth` are set to zero; returns the volume removed (m3), which the solver accounts.
inline constexpr double trace_depth = 1e-18;  // m
double remove_traces(const Model& m, Fields& w);

// Diagnostics on the primary grid (volumes in m3).
double volume(const Model& m, const Fields& w);
double retained_volume(const Model& m, const Fields& w, double rest_speed);
double front_position(const Model& m, const Fields& w);  // largest s with h > dry depth; NaN if none
double min_depth(const Model& m, const Fields& w);
double max_speed(const Model& m, const Fields& w);

}  // namespace cf::sh
