#pragma once
// Sleeping particles (dem.sleep; docs/physics.md §2 "Sleeping"): the tests the force pass
// (step.cpp) makes for each particle, asleep or awake.
#include <algorithm>
#include <atomic>
#include <cstddef>

#include "dem/neighbours.hpp"
#include "dem/system.hpp"

namespace cf::dem {

// Sleeping (docs/physics.md §2 "Sleeping"): a contact of a sleeper began or ended, so it wakes
// at the end of the step (rare; any thread may set it).
inline void rouse(Particles& p, std::size_t a) {
  if (p.asleep[a] != state_awake) std::atomic_ref<unsigned char>(p.wake[a]).store(1, std::memory_order_relaxed);
}

// Audits (docs/physics.md §2 "Sleeping"): an awake partner touched sleeper a, so its load may
// have changed (any thread may set it).
inline void mark_loaded(Particles& p, std::size_t a) {
  std::atomic_ref<signed char> bits(p.loaded[a]);
  if (!(bits.load(std::memory_order_relaxed) & 1)) bits.fetch_or(1, std::memory_order_relaxed);
}
// Whether sleeper a is audited at this step: touched by an awake partner since the last audit.
inline bool stale(const Particles& p, std::size_t a) {
  return std::atomic_ref<const signed char>(p.loaded[a]).load(std::memory_order_relaxed) & 2;
}
// At the start of an audit step (the drift): who is audited now, and from now on who is next.
inline void start_audit(Particles& p, std::size_t a) {
  p.loaded[a] = p.asleep[a] != state_awake && (p.loaded[a] & 1) ? 2 : 0;
}

// Whether a's sums stay as they are at this step: it sleeps and is not audited.
inline bool frozen(const Particles& p, std::size_t a, bool audit) {
  return p.asleep[a] != state_awake && !(audit && stale(p, a));
}

// Whether every partner in row i is frozen (then a sleeper's row has nothing to evaluate).
inline bool quiet_row(const Particles& p, const NeighbourList& nl, std::size_t i, bool audit) {
  const int* index = nl.index.data();
  for (int k = nl.start[i], end = nl.start[i + 1]; k < end; ++k)
    if (!frozen(p, static_cast<std::size_t>(index[k]), audit)) return false;
  return true;
}

// The largest motion among the partners of j's reverse row (pairs from other tiles) that touch
// it, and what the rows gave (a sleeper's motion is 0: only awake partners are read).
inline double reverse_stir(const Particles& p, const NeighbourList& nl, std::size_t j) {
  double stir = p.stir[j];
  for (int q = nl.reverse_start[j]; q < nl.reverse_start[j + 1]; ++q) {
    const auto place = static_cast<std::size_t>(q);
    const auto i = static_cast<std::size_t>(nl.reverse_partner[place]);
    if (nl.reverse_touching[place] && p.asleep[i] == state_awake) stir = std::max(stir, p.star[i].motion);
  }
  return stir;
}

// docs/physics.md §2 "Sleeping". A sleeper wakes when a contact of it began or ended, or a
// touching partner moves faster than the sleep speed; it resumes from rest with its springs
// and its last forces.
inline void wake_test(Particles& p, std::size_t j, double stir, const Sleep& sleep) {
  if (p.wake[j] || stir > sleep.speed * sleep.speed) {
    p.asleep[j] = state_awake;
    p.calm[j] = 0;
  }
  p.wake[j] = 0;
}

// docs/physics.md §2 "Sleeping": at an audit, sleeper j's forces have just been evaluated in
// full; it wakes if |F| / m has grown to the sleep acceleration (load arrived on it) or the
// usual wake test says so.
inline void audit_test(Particles& p, std::size_t j, double stir, const Sleep& sleep) {
  const double a = p.inv_mass[j];
  if (a * a * dot(p.force[j], p.force[j]) >= sleep.acceleration * sleep.acceleration) p.wake[j] = 1;
  wake_test(p, j, stir, sleep);
}

// After j's final kick: the test holds while j touches something (but not the moving cap), it
// and its partners move slower than the sleep speed and |F| / m is below the sleep
// acceleration; after `hold` steps in a row j falls asleep at rest.
inline void sleep_test(Particles& p, std::size_t j, double stir, const Sleep& sleep, bool cap_moving) {
  const double s2 = sleep.speed * sleep.speed, r = p.radius[j], a = p.inv_mass[j];
  bool calm = p.contacts[j] > 0 && stir < s2 &&
              dot(p.velocity[j], p.velocity[j]) + r * r * dot(p.omega[j], p.omega[j]) < s2 &&
              a * a * dot(p.force[j], p.force[j]) < sleep.acceleration * sleep.acceleration;
  for (int q = 0; cap_moving && q < p.wall_used[j]; ++q)
    if (p.wall_partner[j * max_wall_contacts + static_cast<std::size_t>(q)] == wall_cap) calm = false;
  if (!calm) {
    p.calm[j] = 0;
    return;
  }
  if (++p.calm[j] < sleep.hold) return;
  p.asleep[j] = state_falling_asleep;  // its StarMotion is frozen by the next drift
  p.velocity[j] = p.omega[j] = V3{};
  // Its forces held dashpot forces of its last motion: the next audit evaluates them at rest, and
  // wakes it if they do not balance (a particle creeping steadily, its dashpots holding it back).
  mark_loaded(p, j);
}

}  // namespace cf::dem
