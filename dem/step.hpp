#pragma once
// The DEM time step as named phases (velocity Verlet for translation and rotation):
//   kick_drift (half kick, drift) -> move walls -> remove_outflow -> (spatial sort) ->
//   (rebuild neighbours) -> compute_forces -> kick_rotate (half kick, rotation resistance)
// Each phase is a free function over the structure of arrays, parallel over particles.
#include "dem/system.hpp"

namespace cf::dem {

// Per-particle kernels, exposed for the tests.
void compute_forces(System& s);
// v += dt/2 F/m, omega += dt/2 T/I, x += dt v; returns the largest squared speed of an active
// particle (NaN if any is NaN).
double kick_drift(Particles& p, double dt);
// The second half kick, then the rotation resistance:
// (P7, P8): omega <- k_lambda^(dt / lambda) omega, k_lambda = 1 / (1 + c^n), 1 without contacts;
// (P9): |omega| reduced by mu_r sum|F_n| dt / I, never reversed; "free": nothing.
void kick_rotate(Particles& p, const Model& m);
double rolling_factor(int contacts, double exponent, double dt, double retarding_time);  // k_lambda^(dt/lambda)
// Removes active particles past the chute end or fallen off it; returns the count removed.
long remove_outflow(System& s);

// The largest radius of an active particle.
double max_radius(const Particles& p);

// One whole step; throws RunError when a particle's speed exceeds max_speed or is NaN.
void step(System& s, double max_speed = 50.0);
// Total energy: kinetic (translation and rotation), gravitational and elastic (linear springs).
struct Energy {
  double kinetic, potential, elastic;
};
Energy energy(const System& s);

}  // namespace cf::dem
