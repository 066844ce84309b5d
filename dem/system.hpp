#pragma once
// The DEM state: particles as a structure of arrays, their contact history in flat per-
// particle slots keyed by the partner's id (walls have negative ids), the neighbour list, the
// walls and the model parameters. Kernels are free functions over these (dem/step.hpp).
#include <climits>
#include <cstddef>
#include <vector>

#include "core/chute.hpp"
#include "dem/contact.hpp"
#include "dem/settings.hpp"
#include "dem/vec.hpp"

namespace cf::dem {

// History slots per particle (particles and walls); more contacts stop the run (RunError).
inline constexpr int max_contacts = 20;
inline constexpr int no_partner = INT_MIN;
enum WallId : int { wall_surface = -1, wall_side_plus = -2, wall_side_minus = -3, wall_dam = -4, wall_cap = -5 };

struct Particles {
  std::vector<V3> position, velocity, omega, force, torque;
  // Velocities at which the forces are evaluated: the half-step velocity of Verlet advanced by
  // the last force over half a step, v* = v(n+1/2) + dt/2 F(n)/m, so the dashpots see v(n+1)
  // to O(dt^2) (with v(n+1/2) the restitution of a strongly damped contact is off by 4 %).
  std::vector<V3> velocity_star, omega_star;
  std::vector<double> radius, mass, inv_mass, inv_inertia;  // inv_inertia = 0 blocks rotation
  std::vector<int> id;
  std::vector<signed char> active;  // 0 once removed at the chute end
  // From the last force evaluation:
  std::vector<int> contacts;        // coordination number, walls included
  std::vector<double> normal_load;  // sum of F_n over the contacts, N, for (P9)
  std::vector<V3> base_force;       // force from the chute surface, lab frame, N
  // Contact history: slots [i * max_contacts, i * max_contacts + used[i]).
  std::vector<int> partner;
  std::vector<V3> spring;
  std::vector<int> used;

  std::size_t size() const { return position.size(); }
  void resize(std::size_t n);
  // Append a sphere at rest; returns its index (= its id).
  std::size_t add(V3 x, double radius, double density);
};

// Full neighbour list (each particle lists every neighbour; each sums its own forces, so no
// two threads write the same particle): linked cells hashed into a table, a Verlet skin, and a
// rebuild when a particle has moved (or grown) by more than half the skin.
struct NeighbourList {
  double skin = 0.002;     // m
  std::vector<int> start;  // CSR, size + 1
  std::vector<int> index;  // neighbours of i sorted by id: the force sum order never depends on the build
  std::vector<V3> reference;
  std::vector<double> reference_radius;
  long builds = 0;
  // Scratch of the cell hash.
  std::vector<long long> cell;
  std::vector<int> bucket_start, bucket_particles;
  std::vector<int> count;
};

// The walls, all from the shared Chute.
struct Walls {
  const Chute* chute = nullptr;
  bool surface = true;
  bool side_walls = false;
  bool dam = false;
  bool cap = false;
  double cap_lift = 0.0;      // m along the normal
  double cap_speed = 0.0;     // m/s along the normal
  bool remove_at_end = true;  // particles past the chute end (or fallen off it) are removed
};

struct Model {
  ContactParams particle, wall;  // mu = tan phi and tan delta
  V3 gravity{0.0, 0.0, -9.81};
  RollingModel rolling = RollingModel::constraint;
  double rolling_exponent = 0.75;  // n (P7)
  double retarding_time = 0.01;    // lambda (P8), s
  double rolling_friction = 0.0;   // mu_r (P9), m
  double local_damping = 0.0;
  double dt = 3e-5;
};

struct System {
  Particles p;
  NeighbourList nl;
  Walls walls;
  Model model;
  double time = 0.0;
  long step = 0;
  double removed_mass = 0.0;
  long removed = 0;
};

}  // namespace cf::dem
