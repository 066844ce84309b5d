#pragma once
// The DEM time step as named phases (velocity Verlet for translation and rotation):
//   A: half kick, drift, force velocities, displacement check -> move walls -> (remove_outflow)
//   -> (spatial sort) -> (rebuild neighbours) -> B: pair forces by rows, walls -> C: reverse
//   rows, half kick, rotation resistance.
// The passes are free functions over the structure of arrays, parallel over particles; the
// kernels below are the same physics one at a time, for the tests.
#include <cmath>

#include "dem/system.hpp"

namespace cf::dem {

// Per-particle kernels, exposed for the tests.
void compute_forces(System& s);
// The second half kick, then the spin model (dem/rolling_*.hpp).
void kick_rotate(Particles& p, const Model& m);
// Removes active particles past the chute end or fallen off it; returns the count removed.
long remove_outflow(System& s);
// Whether a sphere of `radius` at chute coordinates c is past the chute's end or off it (5 cm
// below the bed or beside it): what remove_outflow removes.
inline bool off_chute(const Chute& ch, const ChutePoint& c, double radius) {
  return c.s > ch.length() + radius || c.n < -0.05 || std::abs(c.y) > 0.5 * ch.width() + 0.05;
}

// The largest radius of an active particle.
double max_radius(const Particles& p);

// Particles past the chute end are removed on every outflow_interval-th step (the check maps
// every particle to the chute frame; a removed particle only leaves the bookkeeping).
inline constexpr long outflow_interval = 8;

// One whole step; throws RunError when a particle's speed exceeds max_speed or is NaN.
void step(System& s, double max_speed = 50.0);
// Total energy: kinetic (translation and rotation), gravitational and elastic (linear springs).
struct Energy {
  double kinetic, potential, elastic;
};
Energy energy(const System& s);

}  // namespace cf::dem
