#pragma once
// Setting up a DEM run: the contact model and the walls of a case, the released particles
// (the cap filled by insertion and settling, or a particles file), the settled-state cache.
#include <atomic>
#include <filesystem>
#include <string>

#include "core/case.hpp"
#include "core/progress.hpp"
#include "dem/settings.hpp"
#include "dem/system.hpp"

namespace cf::dem {

// Particle-particle (mu = tan phi) and particle-wall (mu = tan delta) contacts, gravity, rotation.
Model make_model(const Case& c, const Settings& s);
// The thresholds of sleeping (docs/physics.md §2 "Sleeping"), switched off: the flow switches it
// on with dem.sleep (the settling never sleeps).
Sleep make_sleep(const Case& c, double dt, double contact_time);
// The walls of the flowing phase at t = 0: surface, side walls, dam; the cap if it lifts.
Walls make_walls(const Chute& chute, const Case& c);

// Particles from a CSV file x,y,z,vx,vy,vz,wx,wy,wz,diameter (lab frame, header line
// optional). InputError naming the file and line for a missing column, a bad number, a
// non-positive diameter, or two overlapping particles.
void read_particles_file(const std::filesystem::path& file, double density, Particles& p);
// release.kind = "particles": the file read (read_particles_file), InputError naming it if a
// particle lies off the chute (off_chute), where the first step would remove it. The DEM's
// release and `chuteflow check` both read it so.
void read_released_particles(const Case& c, const Chute& chute, Particles& p);

// Fill the closed cap: N = release.particles or the estimate at fill_solid_fraction; spheres on
// a jittered lattice at reduced size in random order (release.seed). InputError if N cannot fit.
// Returns the initial size factor (final radius x factor).
double insert_in_cap(const Case& c, const Chute& chute, long count, Particles& p);

struct SettleReport {
  long particles = 0;
  double simulated_time = 0;    // s
  double kinetic_energy = 0;    // J at the end
  double threshold = 0;         // J
  double packing_fraction = 0;  // inside the inner half of the cap
  bool converged = false;
  bool interrupted = false;  // stopped by the stop flag before the end
  std::string text() const;
};

// Insert and settle under gravity with the cap closed: the spheres grow to full size during
// grow_time with friction off, then settle with friction until the mean kinetic energy is below
// settle_energy x m g d (means). s must hold the model; its walls are set here. Polls `stop`
// (SIGINT, SIGTERM) every 50 steps: when it is set, returns at once with `interrupted`.
SettleReport settle_cap(const Case& c, const Settings& st, const Chute& chute, System& s, const Log& log,
                        const std::atomic<bool>* stop = nullptr);

// Solid fraction of the particles whose centres lie in a sphere around the cap's centre.
double packing_fraction(const Particles& p, const Chute& chute, double region_radius);

// The key of the settled state: release, material, chute, cap, and the [dem] keys.
std::string settled_key(const Case& c);

}  // namespace cf::dem
