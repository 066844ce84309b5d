// Sleeping particles (dem.sleep, docs/physics.md §2 "Sleeping"): a sphere at rest falls asleep
// and stays put with its springs and forces; a sphere dropped onto sleepers wakes those it hits
// and no other; a neighbour rebuild, a spatial sort and a checkpoint keep the sleeping state
// and the springs to the bit; with thresholds nobody meets the code path changes nothing.
#include <gtest/gtest.h>
#include <omp.h>

#include <filesystem>
#include <vector>

#include "app/full_case.hpp"
#include "dem/spatial_sort.hpp"
#include "dem/state_io.hpp"
#include "helpers.hpp"
#include "tests/support/files.hpp"

namespace cf::dem {
namespace {

using namespace test;

constexpr double r = 0.0025;

// The default case's thresholds (1 mm/s, g / 10) held for 1,000 steps (0.033 s at dt = t_c / 20:
// short tests), audited every 5 steps (t_c / 4, as make_sleep gives the default case).
Sleep test_sleep() { return {true, 1e-3, 0.1 * 9.81, 1000, 5}; }

// Spheres of radius r resting on a flat plane at the chute-frame (s, y) given, friction 0.5
// (walls and particles), restitution 0.5, spin blocked so that nothing rolls: at rest within a
// few hundred steps.
System spheres_on_plane(const Chute& chute, const std::vector<std::pair<double, double>>& at) {
  Model m = linear_model(0.5, 0.5);
  // The cases' shear damping: without it a stuck tangential spring rings for ever (velocity
  // Verlet does not damp it, docs/physics.md §2 "Time step") and nothing could fall asleep.
  m.particle.shear_damping_ratio = m.wall.shear_damping_ratio = Settings{}.shear_damping_ratio;
  m.dt = step_for(0.5 * sphere_mass(r));
  m.sleep = test_sleep();
  System s = make_system(chute, m);
  s.walls.surface = true;
  const double overlap = sphere_mass(r) * 9.81 / k_n;
  for (const auto& [along, across] : at) {
    const std::size_t i = s.p.add(to_v3(chute.to_lab({along, across, r - overlap})), r, density);
    s.p.inv_inertia[i] = 0.0;
  }
  s.nl.sort_interval = 0;  // the tests know the particles by index
  start(s);
  return s;
}

long count_asleep(const Particles& p) {
  long n = 0;
  for (const signed char a : p.asleep) n += a != state_awake;
  return n;
}

TEST(Sleep, ASphereAtRestFallsAsleepAfterTheHoldAndStaysPut) {
  const Chute chute = plane_chute(0.0);
  System s = spheres_on_plane(chute, {{1.0, 0.0}});
  s.p.velocity[0] = {0.0, 0.005, 0.0};  // slides 0.1 mm, then sticks
  long fell_asleep = -1;
  for (long k = 0; k < 3000 && fell_asleep < 0; ++k) {
    step(s);
    if (s.p.asleep[0] != state_awake) fell_asleep = s.step;
  }
  // Not before the hold: it slid for about 0.005 / (0.5 g) = 1 ms (30 steps), then stayed calm
  // for `hold` steps (its elastic ringing decays within a few contact times).
  ASSERT_GT(fell_asleep, s.model.sleep.hold);
  EXPECT_LT(fell_asleep, s.model.sleep.hold + 600);
  EXPECT_EQ(s.p.velocity[0].x, 0.0);
  EXPECT_EQ(s.p.velocity[0].y, 0.0);
  const V3 x = s.p.position[0], base = s.p.base_force[0];
  ASSERT_EQ(s.p.wall_used[0], 1);
  const V3 spring = s.p.wall_spring[0];
  // Its last contact forces are kept: the surface carries its weight (to its ringing left, 0.1 %).
  const double weight = sphere_mass(r) * 9.81;
  EXPECT_NEAR(base.z, weight, 1e-3 * weight);
  for (int k = 0; k < 3000; ++k) step(s);
  EXPECT_NE(s.p.asleep[0], state_awake);
  EXPECT_EQ(s.p.position[0].x, x.x);  // frozen, not just slow
  EXPECT_EQ(s.p.position[0].y, x.y);
  EXPECT_EQ(s.p.position[0].z, x.z);
  // The audits re-evaluate its forces at rest: the spring force alone, without the dashpot of
  // its last motion (below 1 mm/s), so within the same 0.1 % of its weight.
  EXPECT_NEAR(s.p.base_force[0].z, weight, 1e-3 * weight);
  EXPECT_EQ(s.p.wall_spring[0].y, spring.y);  // at rest an evaluation does not change a spring
}

// Two sleepers 3 cm apart; a third sphere dropped from 2 mm above onto the first: the first
// wakes (a contact of it began) the step after the impact and is pushed into the surface; the
// second, touching nothing that moves, sleeps on with its position to the bit.
TEST(Sleep, ASphereDroppedOntoSleepersWakesTheOneItHitsOnly) {
  const Chute chute = plane_chute(0.0);
  System s = spheres_on_plane(chute, {{1.0, 0.0}, {1.03, 0.0}});
  for (int k = 0; k < 2500; ++k) step(s);
  ASSERT_EQ(count_asleep(s.p), 2);
  const V3 far = s.p.position[1];
  const V3 top = s.p.position[0] + V3{0.0, 0.0, 2.0 * r + 0.002};
  const std::size_t b = s.p.add(top, r, density);
  s.p.inv_inertia[b] = 0.0;
  s.p.velocity[b] = {0.0, 0.0, -0.3};
  s.p.star[b] = {s.p.velocity[b], V3{}, s.p.mass[b], 0.09};
  build_neighbours(s);
  long touched = -1, woke = -1;
  double pushed = 0.0;
  for (int k = 0; k < 400; ++k) {
    step(s);
    const bool touch = norm(s.p.position[b] - s.p.position[0]) < 2.0 * r;
    if (touch && touched < 0) touched = s.step;
    if (s.p.asleep[0] == state_awake && woke < 0) woke = s.step;
    pushed = std::max(pushed, -s.p.velocity[0].z);
  }
  ASSERT_GT(touched, 0);
  EXPECT_EQ(woke, touched);  // at the end of the step in which the contact began
  EXPECT_GT(pushed, 1e-3);   // it took the impact (0.3 m/s, about half of it passed on)
  EXPECT_NE(s.p.asleep[1], state_awake);
  EXPECT_EQ(s.p.position[1].x, far.x);
  EXPECT_EQ(s.p.position[1].z, far.z);
}

// docs/physics.md §2 "Sleeping": load that reaches a sleeper through an awake partner creeping
// slower than the sleep speed (so no wake by motion, and no contact begins or ends) is seen at
// the next audit. A stack of two spheres on a level bed falls asleep; the top one is woken and
// made 1.5 times heavier over 600 steps (it sinks by 0.5 m g / k_n = 0.8 um, at 3e-5 m/s against
// the sleep speed of 1e-3). The bottom one then carries 0.5 m g more than its frozen forces
// balance, five times the sleep acceleration: with audits it wakes once the extra load passes
// a_s m (10 % more weight, step 120) and sinks into the bed under it; without audits
// (how sleeping was built before) it sleeps on, holding up the heavier sphere with its old forces.
TEST(Sleep, LoadArrivingThroughACreepingPartnerWakesTheSleeperAtAnAudit) {
  const Chute chute = plane_chute(0.0);
  for (const long audit : {0L, 5L}) {
    System s = spheres_on_plane(chute, {{1.0, 0.0}});
    s.model.sleep.audit = audit;
    const std::size_t top = s.p.add(s.p.position[0] + V3{0.0, 0.0, 2.0 * r}, r, density);
    s.p.inv_inertia[top] = 0.0;
    build_neighbours(s);
    for (int k = 0; k < 2500; ++k) step(s);
    ASSERT_EQ(count_asleep(s.p), 2);
    const V3 bottom = s.p.position[0];
    s.p.asleep[top] = state_awake;
    const double m0 = s.p.mass[top];
    long woke = -1;
    for (int k = 1; k <= 600; ++k) {
      s.p.mass[top] = m0 * (1.0 + 0.5 * k / 600.0);
      s.p.inv_mass[top] = 1.0 / s.p.mass[top];
      s.p.calm[top] = 0;  // it keeps creeping: not asleep again within the ramp
      step(s);
      ASSERT_LT(norm(s.p.velocity[top]), s.model.sleep.speed);  // it creeps: no wake by motion
      if (woke < 0 && s.p.asleep[0] == state_awake) woke = k;
    }
    if (audit == 0) {
      EXPECT_EQ(woke, -1);
      EXPECT_EQ(s.p.position[0].z, bottom.z);
      continue;
    }
    // The extra load reaches a_s m = 0.1 m g at step 120 (both spheres have the same mass); it
    // is seen at the next audit (every 5 steps); the creep's lag behind the ramp is a few steps.
    EXPECT_GE(woke, 115);
    EXPECT_LE(woke, 135);
    EXPECT_LT(s.p.position[0].z, bottom.z - 1e-8);  // it took the load: sinks by 0.5 m g / k_n = 0.8 um
  }
}

// A heap of 1105 spheres (more than the 1024 from which the passes run in parallel) on a flat
// bed: a square layer of 24 x 24 touching spheres and 23 x 23 in its hollows, sent off at a few
// mm/s; after 4000 steps most have come to rest and fallen asleep, some are still awake.
System sleepy_heap(const Chute& chute) {
  std::vector<std::pair<double, double>> at;
  for (int layer = 0; layer < 2; ++layer)
    for (int a = 0; a < 24 - layer; ++a)
      for (int b = 0; b < 24 - layer; ++b) at.emplace_back(1.0 + (2 * a + layer) * r, (2 * b + layer) * r);
  System s = spheres_on_plane(chute, at);
  s.model.sleep.hold = 200;
  for (std::size_t i = 0; i < s.p.size(); ++i) {
    if (i >= 576) s.p.position[i] += V3{0.0, 0.0, std::sqrt(2.0) * r};
    const double a = 0.37 * static_cast<double>(i);
    s.p.velocity[i] = {0.003 * std::sin(a), 0.003 * std::cos(1.3 * a), 0.0};
  }
  start(s);
  for (int k = 0; k < 4000; ++k) step(s);
  return s;
}

// A sphere dropped at 0.5 m/s onto the middle of the heap (its contacts wake a few sleepers,
// and they theirs).
void drop_onto(System& s) {
  const std::size_t i = s.p.add(s.p.position[1105 - 12 * 23 - 12] + V3{0.0, 0.0, 2.0 * r + 0.001}, r, density);
  s.p.velocity[i] = {0.0, 0.0, -0.5};
  build_neighbours(s);
}

// The same particles by id: positions, sleeping states and springs, to the bit or within `tol`
// (m; the springs within tol / 1000).
void expect_same(const System& a, const System& b, double tol = 0.0) {
  const std::vector<std::size_t> ia = id_order(a.p), ib = id_order(b.p);
  ASSERT_EQ(ia.size(), ib.size());
  for (std::size_t id = 0; id < ia.size(); ++id) {
    const std::size_t i = ia[id], j = ib[id];
    ASSERT_LE(norm(a.p.position[i] - b.p.position[j]), tol) << "id " << id;
    ASSERT_EQ(a.p.asleep[i] != state_awake, b.p.asleep[j] != state_awake) << "id " << id;
    ASSERT_EQ(a.p.calm[i], b.p.calm[j]) << "id " << id;
  }
  const ContactHistory ha = contact_history(a.p, a.nl), hb = contact_history(b.p, b.nl);
  ASSERT_EQ(ha.size(), hb.size());
  for (std::size_t lo = 0; lo + 1 < ha.start.size(); ++lo)
    for (int q = ha.start[lo]; q < ha.start[lo + 1]; ++q) {
      V3 xi{};
      ASSERT_TRUE(find_spring(hb, static_cast<int>(lo), ha.partner[static_cast<std::size_t>(q)], xi));
      ASSERT_LE(norm(xi - ha.spring[static_cast<std::size_t>(q)]), 1e-3 * tol) << lo;
    }
}

// A neighbour rebuild at every step and a checkpoint (write_state, read_state) keep the
// trajectory to the bit; a spatial sort permutes the particles with their states exactly and
// then changes only the order of the force sums (round-off: 1e-12 m after 300 steps).
TEST(Sleep, ARebuildASortAndACheckpointKeepTheSleepersAndTheirSprings) {
  const Chute chute = plane_chute(0.0);
  System a = sleepy_heap(chute);
  ASSERT_GT(count_asleep(a.p), 1000);  // the test tests something
  drop_onto(a);
  System b = a, c = a, d;
  sort_particles(c, 2.0 * max_radius(c.p) + c.nl.skin);
  build_neighbours(c);
  expect_same(a, c);
  const std::filesystem::path dir = cf::test::fresh_dir("sleep_state");
  const Case cs = app::load_case("", {}).base;
  write_state(dir / "state.nc", cs, a, {}, "test");
  d.model = a.model;
  d.walls = a.walls;
  d.nl.skin = a.nl.skin;
  read_state(dir / "state.nc", d);
  d.nl.sort_interval = 0;
  long woke = 0;
  for (int k = 0; k < 1000; ++k) {
    step(a);
    build_neighbours(b);
    step(b);
    step(d);
    if (k < 300) step(c);
    if (k == 299) expect_same(a, c, 1e-12);
    woke = std::max(woke, static_cast<long>(a.p.size()) - count_asleep(a.p));
  }
  EXPECT_GT(b.nl.builds, 1000);
  // The sphere dropped on the heap woke all of it within 100 steps (its ringing spreads at the
  // speed of sound), and by 1000 steps all but the sphere still bouncing had fallen asleep again.
  EXPECT_EQ(woke, static_cast<long>(a.p.size()));
  EXPECT_GT(count_asleep(a.p), 1000);
  expect_same(a, b);
  expect_same(a, d);
  std::filesystem::remove_all(dir);
}

// The sleeping code path with thresholds nobody meets (speed 0) gives the trajectory of the
// code without it, to the bit, on one thread and two.
TEST(Sleep, UnmetThresholdsChangeNothing) {
  const Chute chute = plane_chute(40.0, false, 0.05);
  const Model m = linear_model(0.75, 0.5);
  const int before = omp_get_max_threads();
  for (int t : {1, 2}) {
    omp_set_num_threads(t);
    System a = bouncing_cap(chute, m, 1500), b = a;
    b.model.sleep = {true, 0.0, 9.81, 1, 1};  // and an audit at every step
    for (int k = 0; k < 600; ++k) {           // a spatial sort at step 500
      step(a);
      step(b);
    }
    EXPECT_EQ(count_asleep(b.p), 0);
    for (std::size_t i = 0; i < a.p.size(); ++i) {
      ASSERT_EQ(a.p.position[i].x, b.p.position[i].x);
      ASSERT_EQ(a.p.position[i].z, b.p.position[i].z);
      ASSERT_EQ(a.p.omega[i].y, b.p.omega[i].y);
    }
  }
  omp_set_num_threads(before);
}

// With sleepers, the trajectory still does not depend on the thread count.
TEST(Sleep, ResultsDoNotDependOnTheThreadCount) {
  const Chute chute = plane_chute(0.0);
  const int before = omp_get_max_threads();
  System s[2];
  for (int t : {1, 2}) {
    omp_set_num_threads(t);
    s[t - 1] = sleepy_heap(chute);
    drop_onto(s[t - 1]);
    for (int k = 0; k < 1000; ++k) step(s[t - 1]);
  }
  omp_set_num_threads(before);
  EXPECT_GT(count_asleep(s[0].p), 100);
  expect_same(s[0], s[1]);
}

}  // namespace
}  // namespace cf::dem
