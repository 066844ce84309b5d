#pragma once
// The DEM state: particles as a structure of arrays, the half neighbour list that carries the
// particle-particle contact history (one entry per pair, moved to the new list by the pair's
// ids at a rebuild), the wall contact history in flat per-particle slots keyed by wall id, the
// walls and the model parameters. Kernels are free functions over these (dem/step.hpp).
#include <algorithm>
#include <climits>
#include <cstddef>
#include <vector>

#include "core/chute.hpp"
#include "core/constants.hpp"
#include "dem/models.hpp"
#include "dem/settings.hpp"
#include "dem/vec.hpp"

namespace cf::dem {

// Wall history slots per particle (a particle touches at most the surface and one more wall
// in this geometry); more wall contacts stop the run (RunError).
inline constexpr int max_wall_contacts = 3;
inline constexpr int no_partner = INT_MIN;
enum WallId : int { wall_surface = -1, wall_side_plus = -2, wall_side_minus = -3, wall_dam = -4, wall_cap = -5 };

// Velocities at which the forces are evaluated: the half-step velocities of velocity Verlet,
// v(n+1/2) and omega(n+1/2), as LAMMPS's gran/hooke/history takes them. The incremental springs
// then advance by dt v(n+1/2), as the positions do (second order, no numerical damping); the
// dashpots lag half a step (docs/physics.md §2 "Time step"). With them the mass and the motion
// |v|^2 + r^2 |omega|^2 (what the sleep test reads of a partner, docs/physics.md §2 "Sleeping"):
// all a pair needs of a touching partner in one 64-byte line.
struct alignas(64) StarMotion {
  V3 velocity, omega;
  double mass;
  double motion = 0.0;
};

struct Particles {
  std::vector<V3> position, velocity, omega, force, torque;
  std::vector<StarMotion> star;                             // v, omega at n+1/2 and mass, by the drift
  std::vector<double> radius, mass, inv_mass, inv_inertia;  // inv_inertia = 0 blocks rotation
  std::vector<int> id;
  std::vector<signed char> active;  // 0 once removed at the chute end
  // From the last force evaluation:
  std::vector<int> contacts;         // coordination number, walls included
  std::vector<double> rolling_load;  // sum of R* F_n over the contacts, N m (the torque model)
  std::vector<V3> base_force;        // force from the chute surface, lab frame, N
  std::vector<V3> dam_force;         // force from the dam, lab frame, N
  // Wall contact history: slots [i * max_wall_contacts, i * max_wall_contacts + wall_used[i]):
  // the tangential spring, and the rolling resistance's history (0 without one).
  std::vector<int> wall_partner;
  std::vector<V3> wall_spring, wall_rolling;
  std::vector<int> wall_used;
  // Sleeping (dem.sleep, docs/physics.md §2): the state (awake, asleep, or fell asleep in the
  // last step and its StarMotion not yet frozen) and the steps the sleep test has held in a row.
  std::vector<signed char> asleep;
  std::vector<int> calm;
  // A sleeper's load may have changed: bit 0, an awake partner touched it since the last audit
  // (set from any thread); bit 1, it had at the start of this audit (the sleepers audited).
  std::vector<signed char> loaded;
  // Per step: the largest motion of a touching partner, and a contact of a sleeper began or
  // ended (set from any thread, relaxed atomic).
  std::vector<double> stir;
  std::vector<unsigned char> wake;

  std::size_t size() const { return position.size(); }
  void resize(std::size_t n);
  // Append a sphere at rest; returns its index (= its id until the arrays are sorted).
  std::size_t add(V3 x, double radius, double density);
};

// The array index of each particle in increasing id (ids are 0..size-1).
std::vector<std::size_t> id_order(const Particles& p);

// Particle-particle contact history independent of the particle order: for each contact the
// pair's ids lo < hi, the tangential spring and the rolling resistance's history (empty without
// one) as seen from lo (seen from hi both change sign); CSR over lo.
struct ContactHistory {
  std::vector<int> start;  // size max id + 2
  std::vector<int> partner;
  std::vector<V3> spring, rolling;
  std::size_t size() const { return partner.size(); }
};

// A particle's centre and radius side by side: what the pair loops read of each partner (one
// 32-byte load instead of two arrays).
struct alignas(32) SphereXR {
  V3 x;
  double r;
};

// The tiles each thread owns in the per-particle passes of a step (rows, reverse rows, drift):
// thread t takes tiles [first[t], first[t + 1]) in all of them, so a particle's data stays in the
// cache of one core (a line written by one core is slow to read on another). The bounds follow
// the threads' speeds, which may differ on a shared machine: after each force evaluation a bound
// moves by one tile towards the thread that was idle. Which thread computes a tile never changes
// a result.
struct TileShare {
  std::vector<std::size_t> first;  // size threads + 1; first.back() = the number of tiles
  std::vector<double> busy;        // seconds in the last force evaluation, per thread
};

// A particle as the cell hash lists it: centre, radius, cell key and index.
struct BucketEntry {
  V3 x;
  double r;
  long long key;
  int id;
};

// Scratch of a neighbour build, per thread: the candidates gathered from a cell and its half
// stencil (as columns), the pairs found (lo, hi, lo, hi, ...) and their places in the rows.
struct BuildScratch {
  std::vector<double> x, y, z, r, reach;
  std::vector<int> id;
  std::vector<unsigned char> hit;
  std::vector<int> pairs;
  std::vector<int> row_count;  // this thread's pairs per row, then its fill pointers
  void grow(std::size_t m) {   // the hits are read eight at a time: 8 bytes of slack
    for (auto* v : {&x, &y, &z, &r, &reach}) v->resize(m);
    id.resize(m);
    hit.resize(m + 8);
  }
};

// Half neighbour list: row i lists the j > i (array index) closer than r_i + r_j + skin, sorted
// by j. The rows are evaluated a tile at a time (`tile` consecutive particles, one thread per
// tile); each pair's force is evaluated once, by row i. A partner j in i's tile takes its share
// at once; for a partner beyond the tile (a suffix of the row) the force is written into j's
// reverse row, which lists those entries (i, j) in increasing i and is summed after all tiles.
// The order of every sum is fixed by the rows and the tiles, so it never depends on the thread
// count or on when the list was built. A rebuild when a particle has moved (or grown), or the
// cap has lifted, by more than half the skin.
struct NeighbourList {
  double skin = 0.002;  // m
  // Centre and radius of every particle at this step (refreshed by the drift and at a build).
  std::vector<SphereXR> sphere;
  std::vector<int> start;  // CSR, size + 1
  std::vector<int> index;
  // Per entry: 1 while in contact; the tangential spring (as seen from i); the rolling
  // resistance's history (as seen from i) if the model keeps one (rolling_history), else empty.
  std::vector<signed char> touching;
  std::vector<V3> spring, rolling;
  bool rolling_history = false;
  // Particles per tile of the row pass (0: by the particle count, tile_size()); a pair (i, j)
  // with j < (i / tile + 1) tile is summed by the row itself.
  std::size_t tile = 0;
  // From this particle count on the row pass prefetches the partners' data (for large N a
  // particle's partners a Morton jump away are out of cache; docs/performance.md).
  std::size_t prefetch_from = 32768;
  // From this particle count on a build releases its scratch (the cell hash's entries, the pairs
  // found) once the rows are placed, so that it does not add to the peak memory; below, it is
  // kept for the next build.
  std::size_t release_scratch_from = 131072;
  TileShare share;  // the threads' tiles
  // Reverse rows: for each j the entries k = (i, j) from other tiles in increasing i. Entry k's
  // place q there (reverse_slot[k], -1 within the tile); per place the partner i, the entry's
  // contact flag and, while in contact, the force on i of the last evaluation, written there by
  // row i (the normal is recomputed from the centres): j's pass reads them as streams; with a
  // rolling resistance also its torque on i.
  std::vector<int> reverse_start, reverse_slot, reverse_partner;
  std::vector<signed char> reverse_touching;
  std::vector<V3> reverse_force, reverse_torque;
  // Walls within r + skin of each particle at the build (bits of wall_bit()); empty: all.
  std::vector<unsigned char> near_walls;
  std::vector<V3> reference;
  std::vector<double> reference_radius;
  double reference_cap_lift = 0.0;
  unsigned char reference_walls = 0;  // enabled_walls() at the build
  // History to carry into the next build instead of the list's own (after a sort or a restart).
  ContactHistory pending;
  bool has_pending = false;
  long builds = 0;
  // Spatial (Morton) sort of the particle arrays every sort_interval steps (0: never); on the
  // step count, so a resumed run sorts where the uninterrupted one did.
  long sort_interval = 500;
  long sorts = 0;
  // Scratch of the cell hash.
  std::vector<long long> cell;
  std::vector<int> bucket_start;
  std::vector<BucketEntry> bucket_entries;  // the particles by bucket, in increasing index
  std::vector<int> count;
  std::vector<long long> cells;             // the occupied cells' keys
  std::vector<BuildScratch> build_scratch;  // per thread of the build
  ContactHistory carried;                   // the history carried into the build
};

// The tile of the row pass for n particles: nl.tile if set, else n / 32 within [256, 1024] (16
// tiles or more to share among the threads from 8,192 particles up; for large N, larger tiles
// and fewer pairs across them).
// Never the thread count: the order of the sums depends on the tiles.
inline std::size_t tile_size(const NeighbourList& nl, std::size_t n) {
  return nl.tile > 0 ? nl.tile : std::clamp<std::size_t>(n / 32, 256, 1024);
}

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

// Sleeping particles (dem.sleep; docs/physics.md §2 "Sleeping"): a particle whose motion, its
// partners' motion and its acceleration have stayed below the thresholds for `hold` steps while
// it touches something is frozen (not integrated, its pairs with other sleepers and its walls
// not evaluated, its forces kept) until a touching partner moves faster than `speed` or one of
// its contacts begins or ends, or, at an audit (every `audit` steps, of the sleepers an awake
// partner touched since the last one), the force on it has grown beyond the sleep acceleration.
enum SleepState : signed char { state_awake = 0, state_asleep = 1, state_falling_asleep = 2 };
struct Sleep {
  bool on = false;
  double speed = 0.0;         // m/s: on |v| and r |omega| of the particle and its partners
  double acceleration = 0.0;  // m/s^2: on |F| / m
  long hold = 0;              // steps
  long audit = 0;             // steps between audits of the sleepers' forces (0: none)
};

// The sub-models are indices into the lists of dem/models.hpp.
struct Model {
  ContactParams particle, wall;  // mu = tan phi and tan delta
  V3 gravity{0.0, 0.0, -cf::gravity};
  std::size_t law = ContactLaws::index<LinearLaw>;                                  // dem.contact
  std::size_t rolling = SpinModels::index<ConstraintRolling>;                       // dem.rolling
  std::size_t rolling_resistance = RollingResistances::index<NoRollingResistance>;  // dem.rolling_resistance
  double rolling_exponent = 0.75;                                                   // n (P7)
  double retarding_time = 0.01;                                                     // lambda (P8), s
  bool spin_before_kick = false;                                                    // dem.spin_phase
  double local_damping = 0.0;
  double dt = 3e-5;
  Sleep sleep;  // dem.sleep, off until the flow (make_sleep in dem/release.hpp)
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
