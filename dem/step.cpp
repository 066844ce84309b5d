#include "dem/step.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "core/error.hpp"
#include "dem/neighbours.hpp"
#include "dem/pair_share.hpp"
#include "dem/sleep.hpp"
#include "dem/spatial_sort.hpp"
#include "dem/tile_share.hpp"
#include "dem/wall_contacts.hpp"

namespace cf::dem {

namespace {

// Entries of the row pass's prefetch ahead of the screen: about 6 rows ahead of the partner
// read (for large N the partners a Morton jump away are no longer in cache).
constexpr int prefetch_ahead = 32;

// The pairs of row i and the walls of i, added to what i's tile has summed for i so far; each
// pair's force is summed for i and, with the opposite sign and its torque at j's contact point,
// for j if j < tile_end, else written into j's reverse row. False on wall slot overflow. Writes
// only row i's entries, their reverse places and the particles of i's tile. The entries are
// screened a block at a time by distance alone (no branch), then the contacts among them are
// evaluated in the order of the row. With `prefetch` the screen asks for the data of the partner
// prefetch_ahead entries on (its centre, and its motion if it touched at the last step).
// The physics is the contact law `Law` and the rolling resistance `Rolling` (dem/models.hpp).
// With `Sleep` (dem.sleep): a pair of two sleepers is not evaluated; a sleeper's row evaluates
// its pairs with awake partners for their sake, its own sums, walls and motion staying as they
// were when it fell asleep; no share goes to a sleeping partner; each side's stir takes the
// largest motion of its partners; a sleeper touching an awake partner is marked loaded. At an `audit`
// the rows of the audited sleepers are evaluated in full (at rest: their springs do not change),
// and the pairs with an audited sleeper in every row, which then takes its share.
template <class Law, class Rolling, bool Load, bool prefetch, bool Sleep>
bool row_forces(System& s, std::size_t i, std::size_t tile_end, bool audit) {
  Particles& p = s.p;
  NeighbourList& nl = s.nl;
  const Model& m = s.model;
  const int first = nl.start[i], last = nl.start[i + 1];
  const SphereXR* sphere = nl.sphere.data();
  const int* index = nl.index.data();
  signed char* touching = nl.touching.data();
  const int* reverse_slot = nl.reverse_slot.data();
  signed char* reverse_touching = nl.reverse_touching.data();
  V3* reverse_force = nl.reverse_force.data();
  V3* reverse_torque = nl.reverse_torque.data();
  V3* rolling = nl.rolling.data();
  // Entry k's contact flag, and its copy in j's reverse row if it has one.
  auto set_touching = [&](int k, bool touch) {
    touching[k] = touch;
    if (reverse_slot[k] >= 0) reverse_touching[reverse_slot[k]] = touch;
  };
  if (!p.active[i]) {  // removed: its pairs are over
    for (int k = first; k < last; ++k) set_touching(k, false);
    return true;
  }
  const SphereXR a = sphere[i];
  const StarMotion* star = p.star.data();
  const int entries = static_cast<int>(nl.index.size());
  const double ri = a.r, mi = star[i].mass;
  const V3 xi = a.x, vi = star[i].velocity, wi = star[i].omega;
  V3 f = p.force[i] + mi * m.gravity, t = p.torque[i], base{}, dam{};
  int contacts = p.contacts[i];
  double load = p.rolling_load[i];
  const signed char* asleep = p.asleep.data();
  const bool i_sleeps = Sleep && asleep[i] != state_awake;
  const bool dozing = Sleep && frozen(p, i, audit);  // its own sums stay as they are
  double stir = Sleep ? p.stir[i] : 0.0;
  V3 no_history{};
  bool inertia = false;  // whether the rolling resistance reads I_r (three divisions per contact)
  if constexpr (Rolling::has_torque) inertia = Rolling::uses_inertia(m.particle);
  constexpr int block = 64;
  int hit[block];
  signed char was[block];
  for (int b = first; b < last; b += block) {
    const int end = std::min(last, b + block);
    int hits = 0;
    for (int k = b; k < end; ++k) {
      if (prefetch && k + prefetch_ahead < entries) {  // the partner's centre, and its motion if it was touching
        const int ahead = index[k + prefetch_ahead];
        __builtin_prefetch(&sphere[ahead]);
        if (touching[k + prefetch_ahead]) __builtin_prefetch(&star[ahead]);
      }
      if constexpr (Sleep)
        if (dozing && frozen(p, static_cast<std::size_t>(index[k]), audit)) continue;  // both frozen
      const SphereXR c = sphere[index[k]];
      const V3 d = xi - c.x;
      const double reach = ri + c.r;
      const bool touch = dot(d, d) < reach * reach;
      const signed char before = touching[k];
      hit[hits] = k;
      was[hits] = before;
      hits += touch;
      if (touch != before) {  // began or ended (rare)
        set_touching(k, touch);
        if constexpr (Sleep) {
          rouse(p, i);
          rouse(p, static_cast<std::size_t>(index[k]));
        }
      }
    }
    for (int h = 0; h < hits; ++h) {
      const auto k = static_cast<std::size_t>(hit[h]);
      const auto j = static_cast<std::size_t>(index[k]);
      if (!p.active[j]) {
        set_touching(static_cast<int>(k), false);
        continue;
      }
      const SphereXR c = sphere[j];
      const V3 d = xi - c.x;
      const double reach = ri + c.r;
      const double dist = std::sqrt(dot(d, d));
      const V3 n = (1.0 / dist) * d;
      const StarMotion& b = star[j];
      const double mj = b.mass;
      ContactGeometry g{n, reach - dist, contact_velocity(vi - b.velocity, ri * wi + c.r * b.omega, n),
                        mi * mj / (mi + mj), ri * c.r / reach};
      if constexpr (Rolling::has_torque) {
        g.spin = wi - b.omega;
        if (inertia)
          g.rolling_inertia = 1.0 / (1.0 / inertia_about_contact(mi, ri) + 1.0 / inertia_about_contact(mj, c.r));
      }
      V3& roll = Rolling::has_history ? rolling[k] : no_history;
      if (!was[h]) {  // a new contact: no history yet
        nl.spring[k] = roll = V3{};
        g.first_step_fraction = first_step_fraction(g, m.dt);
      }
      const ContactForce cf = contact<Law, Rolling>(g, m.particle, nl.spring[k], roll, m.dt);
      if constexpr (Sleep)
        if (i_sleeps != (asleep[j] != state_awake)) mark_loaded(p, i_sleeps ? i : j);
      if (j < tile_end) {  // j's share now
        if (!Sleep || !frozen(p, j, audit))
          add_partner_share<Rolling, Load>({p.force[j], p.torque[j], p.contacts[j], p.rolling_load[j]}, c.r, ri, n,
                                           cf.force, cf.torque);
        if constexpr (Sleep) p.stir[j] = std::max(p.stir[j], star[i].motion);
      } else {
        reverse_force[reverse_slot[k]] = cf.force;
        if constexpr (Rolling::has_torque) reverse_torque[reverse_slot[k]] = cf.torque;
      }
      f += cf.force;
      t += contact_torque(ri, n, cf.force);
      if constexpr (Rolling::has_torque) t += cf.torque;
      ++contacts;
      if constexpr (Load) load += g.reduced_radius * cf.normal;
      if constexpr (Sleep) stir = std::max(stir, b.motion);
    }
  }
  if constexpr (Sleep) {
    p.stir[i] = stir;
    if (dozing) return true;  // its walls and sums stay frozen
  }
  // The walls: most particles have none near and held no wall slot at the last step; their
  // empty slots are skipped.
  const unsigned char walls = walls_to_check(nl, s.walls, i);
  if (walls != 0 || p.wall_used[i] != 0) {
    const std::size_t slot0 = i * max_wall_contacts;
    Slots slots{&p.wall_partner[slot0], &p.wall_spring[slot0], &p.wall_rolling[slot0], p.wall_used[i], {}};
    for_each_wall(s.walls, walls, xi, ri, [&](const WallTouch& w) {  // a wall: r_j = 0, no spin, m* = m_i
      ContactGeometry g{w.normal, ri - w.distance, contact_velocity(vi - w.velocity, ri * wi, w.normal), mi, ri};
      if constexpr (Rolling::has_torque) {
        g.spin = wi;
        g.rolling_inertia = inertia_about_contact(mi, ri);
      }
      const int q = slots.find(w.id);
      if (q < 0) return;
      if (slots.fresh) g.first_step_fraction = first_step_fraction(g, m.dt);
      const ContactForce c = contact<Law, Rolling>(g, m.wall, slots.spring[q], slots.rolling[q], m.dt);
      f += c.force;
      t += contact_torque(ri, w.normal, c.force);
      if constexpr (Rolling::has_torque) t += c.torque;
      if (w.id == wall_surface) base = c.force;
      if (w.id == wall_dam) dam = c.force;
      ++contacts;
      if constexpr (Load) load += ri * c.normal;
    });
    if (slots.overflow) return false;
    p.wall_used[i] = slots.compact();
  }
  p.force[i] = f;
  p.torque[i] = t;
  p.contacts[i] = contacts;
  p.rolling_load[i] = load;
  p.base_force[i] = base;
  p.dam_force[i] = dam;
  return true;
}

SpinParams spin_params(const Model& m) {
  return {m.rolling_exponent, m.retarding_time, m.particle.rolling_friction, m.dt, m.spin_before_kick};
}

// The second half kick of particle i, and the spin model's phase after it (or, with
// dem.spin_phase = "before_kick", on the spin of the half step before it).
template <class Spin>
void final_kick(Particles& p, std::size_t i, const SpinParams& m, const typename Spin::Prepared& prepared) {
  const double h = 0.5 * m.dt;
  if (m.before_kick) Spin::spin_phase(p.omega[i], p.contacts[i], p.rolling_load[i], p.inv_inertia[i], m, prepared);
  p.velocity[i] += (h * p.inv_mass[i]) * p.force[i];
  p.omega[i] += (h * p.inv_inertia[i]) * p.torque[i];
  if (!m.before_kick) Spin::spin_phase(p.omega[i], p.contacts[i], p.rolling_load[i], p.inv_inertia[i], m, prepared);
}

// Particle j's share of the pairs (i, j), i < j, in increasing i: -F and the torque of F at
// j's contact point; then the local damping of the total; then, within a step, j's final kick.
// With `Sleep`: a sleeper only takes the wake test; an awake particle, after its kick, the
// sleep test.
// At an `audit` a sleeper's sums are completed too, and it wakes if they have grown too large.
template <class Rolling, class Spin, bool Sleep>
void reverse_forces(System& s, std::size_t j, const SpinParams& spin, const typename Spin::Prepared* kick, bool audit) {
  Particles& p = s.p;
  const NeighbourList& nl = s.nl;
  if (!p.active[j]) return;
  if (Sleep && frozen(p, j, audit)) {
    wake_test(p, j, reverse_stir(p, nl, j), s.model.sleep);
    return;
  }
  const bool audited = Sleep && p.asleep[j] != state_awake;  // a sleeper audited at this step
  const int first = nl.reverse_start[j], last = nl.reverse_start[j + 1];
  const double alpha = s.model.local_damping;
  if (first < last || alpha > 0.0) {  // else the sums of the rows stand as they are
    const SphereXR b = nl.sphere[j];
    const double rj = b.r;
    V3 f = p.force[j], t = p.torque[j];
    int contacts = p.contacts[j];
    double load = p.rolling_load[j];
    for (int q = first; q < last; ++q) {
      const auto place = static_cast<std::size_t>(q);
      if (!nl.reverse_touching[place]) continue;
      const SphereXR a = nl.sphere[static_cast<std::size_t>(nl.reverse_partner[place])];
      const V3 d = a.x - b.x;
      add_partner_share<Rolling, Spin::uses_rolling_load>({f, t, contacts, load}, rj, a.r,
                                                          (1.0 / std::sqrt(dot(d, d))) * d, nl.reverse_force[place],
                                                          Rolling::has_torque ? nl.reverse_torque[place] : V3{});
    }
    if (alpha > 0.0) {
      f = local_damping(f, p.star[j].velocity, alpha);
      t = local_damping(t, p.star[j].omega, alpha);
    }
    p.force[j] = f;
    p.torque[j] = t;
    p.contacts[j] = contacts;
    p.rolling_load[j] = load;
  }
  if (audited) {
    audit_test(p, j, reverse_stir(p, nl, j), s.model.sleep);
    return;
  }
  if (kick) final_kick<Spin>(p, j, spin, *kick);
  if constexpr (Sleep)
    if (kick) sleep_test(p, j, reverse_stir(p, nl, j), s.model.sleep, s.walls.cap && s.walls.cap_speed != 0.0);
}

// The rows of one tile [first, end), from zero (a sleeper's sums stay as they are, but at an
// audit).
template <class Law, class Rolling, bool Load, bool prefetch, bool Sleep>
bool tile_forces(System& s, std::size_t first, std::size_t end, bool audit) {
  Particles& p = s.p;
  for (std::size_t i = first; i < end; ++i) {
    if constexpr (Sleep) {
      p.stir[i] = 0.0;
      if (frozen(p, i, audit)) continue;
    }
    p.force[i] = p.torque[i] = V3{};
    p.contacts[i] = 0;
    p.rolling_load[i] = 0.0;
  }
  bool ok = true;
  for (std::size_t i = first; i < end; ++i) {
    if constexpr (Sleep)
      if (frozen(p, i, audit) && quiet_row(p, s.nl, i, audit)) continue;  // most sleepers: nothing to do
    ok &= row_forces<Law, Rolling, Load, prefetch, Sleep>(s, i, end, audit);
  }
  return ok;
}

// A thread's tiles of the row pass, taken one at a time from the front by their owner and then
// by any thread that has finished its own.
struct alignas(64) TileQueue {
  std::atomic<std::size_t> next{0};
  std::size_t end = 0;
  void open(TileRange r) {
    next.store(r.first, std::memory_order_relaxed);
    end = r.end;
  }
  std::size_t take() { return next.fetch_add(1, std::memory_order_relaxed); }
};
constexpr std::size_t max_stealing_team = 64;

// Pass B (rows: each thread its own tiles, then those of the others not yet begun) and pass C
// (reverse rows, and the final kick if `kick`), then the threads' share of the tiles is
// rebalanced.
template <class Law, class Rolling, class Spin, bool Sleep>
void evaluate_forces(System& s, bool kick, bool audit) {
  const std::size_t n = s.p.size();
  const TilePlan plan = plan_tiles(s.nl, n);
  const std::size_t tile = plan.tile;
  const bool prefetch = n >= s.nl.prefetch_from;
  const SpinParams spin = spin_params(s.model);
  const typename Spin::Prepared prepared = Spin::prepare(spin);
  const typename Spin::Prepared* after = kick ? &prepared : nullptr;
  bool overflow = false;
  TileQueue queue[max_stealing_team];
#pragma omp parallel num_threads(plan.threads) reduction(|| : overflow)
  {
    const TileRange own = owned_tiles(plan);
    const auto me = static_cast<std::size_t>(omp_get_thread_num());
    const auto team = static_cast<std::size_t>(omp_get_num_threads());
    const bool steal = team > 1 && team <= max_stealing_team;
    auto forces_of_tile = [&](std::size_t b) {
      const std::size_t first = b * tile, end = std::min(n, first + tile);
      constexpr bool load = Spin::uses_rolling_load;
      const bool ok = prefetch ? tile_forces<Law, Rolling, load, true, Sleep>(s, first, end, audit)
                               : tile_forces<Law, Rolling, load, false, Sleep>(s, first, end, audit);
      if (!ok) overflow = true;
    };
    if (steal) queue[me].open(own);
#pragma omp barrier
    const double t0 = omp_get_wtime();
    if (steal)
      for (std::size_t b; (b = queue[me].take()) < own.end;) forces_of_tile(b);
    else
      for (std::size_t b = own.first; b < own.end; ++b) forces_of_tile(b);
    const double t1 = omp_get_wtime();  // the balance of the share follows the own tiles' time
    if (steal)  // then the tiles the others have not yet begun (a tile sums the same whoever takes it)
      for (std::size_t u = 1; u < team; ++u) {
        TileQueue& other = queue[(me + u) % team];
        for (std::size_t b; (b = other.take()) < other.end;) forces_of_tile(b);
      }
#pragma omp barrier
    const double t2 = omp_get_wtime();
    for_owned_particles(plan, [&](std::size_t j) { reverse_forces<Rolling, Spin, Sleep>(s, j, spin, after, audit); });
    if (s.nl.share.busy.size() == static_cast<std::size_t>(omp_get_num_threads()))
      s.nl.share.busy[static_cast<std::size_t>(omp_get_thread_num())] = (t1 - t0) + (omp_get_wtime() - t2);
  }
  rebalance(s.nl.share);
  if (overflow)
    throw RunError(fmt::format("t = {:.6f} s: a particle touches more than {} walls at once (overlaps far too large?)",
                               s.time, max_wall_contacts));
}

// The passes compiled for the case's contact law, rolling resistance and spin model, chosen
// here once per evaluation.
void evaluate_forces(System& s, bool kick, bool audit = false) {
  const Model& m = s.model;
  ContactLaws::visit(m.law, [&](auto law) {
    RollingResistances::visit(m.rolling_resistance, [&](auto rolling) {
      SpinModels::visit(m.rolling, [&](auto spin) {
        using L = decltype(law);
        using R = decltype(rolling);
        using S = decltype(spin);
        m.sleep.on ? evaluate_forces<L, R, S, true>(s, kick, audit) : evaluate_forces<L, R, S, false>(s, kick, false);
      });
    });
  });
}

// Pass A of a step: first half kick, drift, the velocities at which the forces are evaluated
// (see StarMotion), and whether a particle moved by more than half the skin.
struct Drift {
  double vmax2;  // largest squared speed (NaN if any is NaN)
  bool moved;
};
// Particle i's StarMotion from its velocities as they stand; a sleeper's, at rest.
StarMotion star_of(const Particles& p, std::size_t i) {
  const V3 v = p.velocity[i], w = p.omega[i];
  return {v, w, p.mass[i], dot(v, v) + dot(w, w) * p.radius[i] * p.radius[i]};
}
StarMotion star_at_rest(const Particles& p, std::size_t i) { return {V3{}, V3{}, p.mass[i], 0.0}; }

// With `Sleep` a sleeper is skipped (its StarMotion frozen at rest the first time); the motion
// is what the sleep test reads; at an `audit`, the sleepers audited are set.
template <bool Sleep>
Drift kick_drift_star(Particles& p, NeighbourList& nl, double dt, bool audit) {
  const double h = 0.5 * dt;
  const std::size_t n = p.size();
  nl.sphere.resize(n);
  const bool have_reference = nl.reference.size() == n;
  const double limit = 0.5 * nl.skin;
  double vmax2 = 0.0;
  bool bad = false, moved = !have_reference;
  const TilePlan plan = plan_tiles(nl, n);
#pragma omp parallel num_threads(plan.threads) reduction(max : vmax2) reduction(|| : bad, moved)
  for_owned_particles(plan, [&](std::size_t i) {
    if (!p.active[i]) return;
    if (Sleep && audit) start_audit(p, i);
    if (Sleep && p.asleep[i] != state_awake) {
      if (p.asleep[i] == state_falling_asleep) {
        p.star[i] = star_at_rest(p, i);
        p.asleep[i] = state_asleep;
      }
      return;
    }
    p.velocity[i] += (h * p.inv_mass[i]) * p.force[i];
    p.omega[i] += (h * p.inv_inertia[i]) * p.torque[i];
    p.position[i] += dt * p.velocity[i];
    nl.sphere[i] = {p.position[i], p.radius[i]};
    p.star[i] = star_of(p, i);
    const double v2 = p.star[i].motion;
    if (!(v2 == v2)) bad = true;
    vmax2 = std::max(vmax2, v2);
    if (have_reference) {
      const V3 d = p.position[i] - nl.reference[i];
      const double grown = p.radius[i] - nl.reference_radius[i];
      if (grown == 0.0 ? dot(d, d) > limit * limit : norm(d) + grown > limit) moved = true;
    }
  });
  return {bad ? std::nan("") : vmax2, moved};
}

}  // namespace

void compute_forces(System& s) {
  Particles& p = s.p;
  const std::size_t n = p.size();
  if (s.nl.start.size() != n + 1) build_neighbours(s);
  s.nl.sphere.resize(n);
#pragma omp parallel for schedule(static) if (n > 1024)
  for (std::size_t i = 0; i < n; ++i) {
    s.nl.sphere[i] = {p.position[i], p.radius[i]};
    p.star[i] = p.asleep[i] != state_awake ? star_at_rest(p, i) : star_of(p, i);
  }
  evaluate_forces(s, false);
}

void kick_rotate(Particles& p, const Model& m) {
  SpinModels::visit(m.rolling, [&](auto model) {
    using Spin = decltype(model);
    const SpinParams spin = spin_params(m);
    const typename Spin::Prepared prepared = Spin::prepare(spin);
    const std::size_t n = p.size();
#pragma omp parallel for schedule(static) if (n > 1024)
    for (std::size_t i = 0; i < n; ++i)
      if (p.active[i]) final_kick<Spin>(p, i, spin, prepared);
  });
}

long remove_outflow(System& s) {
  if (!s.walls.remove_at_end) return 0;
  const Chute& ch = *s.walls.chute;
  Particles& p = s.p;
  const std::size_t n = p.size();
  long leaving = 0;
#pragma omp parallel for schedule(static) reduction(+ : leaving) if (n > 1024)
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.active[i]) continue;
    if (off_chute(ch, ch.to_chute(to_vec3(p.position[i])), p.radius[i])) {
      p.active[i] = 2;  // leaving: removed below, in index order
      ++leaving;
    }
  }
  if (leaving == 0) return 0;
  long removed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (p.active[i] != 2) continue;
    p.active[i] = 0;
    p.velocity[i] = p.omega[i] = p.force[i] = p.torque[i] = p.base_force[i] = p.dam_force[i] = V3{};
    p.contacts[i] = 0;
    p.wall_used[i] = 0;
    p.asleep[i] = state_awake;
    p.calm[i] = 0;
    s.removed_mass += p.mass[i];
    ++removed;
  }
  s.removed += removed;
  return removed;
}

double max_radius(const Particles& p) {
  double r = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.active[i]) r = std::max(r, p.radius[i]);
  return r;
}

void step(System& s, double max_speed) {
  const double dt = s.model.dt;
  const long audits = s.model.sleep.audit;
  const bool audit = s.model.sleep.on && audits > 0 && s.step % audits == 0;  // docs/physics.md §2 "Sleeping"
  const Drift drift =
      s.model.sleep.on ? kick_drift_star<true>(s.p, s.nl, dt, audit) : kick_drift_star<false>(s.p, s.nl, dt, false);
  const double v2 = drift.vmax2;
  s.time = static_cast<double>(s.step + 1) * dt;
  if (!(v2 <= max_speed * max_speed))
    throw RunError(fmt::format("t = {:.6f} s: {}", s.time,
                               v2 == v2 ? fmt::format("a particle moves at {:.3g} m/s, faster than dem.max_speed = "
                                                      "{} m/s (raise dem.max_speed if that speed is physical; else the "
                                                      "time step is too large for the contact stiffness)",
                                                      std::sqrt(v2), max_speed)
                                        : std::string("NaN in the particle state")));
  if (s.walls.cap) s.walls.cap_lift = s.walls.cap_speed * s.time;
  if (s.step % outflow_interval == 0) remove_outflow(s);
  const long interval = s.nl.sort_interval;
  bool rebuild = drift.moved || walls_stale(s.nl, s.walls);
  if (interval > 0 && s.step % interval == 0) {
    sort_particles(s, 2.0 * max_radius(s.p) + s.nl.skin);
    rebuild = true;
  }
  if (rebuild) build_neighbours(s);
  evaluate_forces(s, true, audit);
  ++s.step;
}

}  // namespace cf::dem
