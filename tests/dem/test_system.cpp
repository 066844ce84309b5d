// Many-body properties: energy and momentum conservation, dam and cap walls, contact history
// across neighbour rebuilds, independence of the thread count.
#include <gtest/gtest.h>
#include <omp.h>

#include <limits>
#include <utility>
#include <vector>

#include "core/case.hpp"
#include "dem/output.hpp"
#include "dem/release.hpp"
#include "dem/spatial_sort.hpp"
#include "dem/tile_share.hpp"
#include "helpers.hpp"

namespace cf::dem {
namespace {

using namespace test;

double total(const Energy& e) { return e.kinetic + e.potential + e.elastic; }

TEST(Conservation, EnergyOfAnElasticFrictionlessBouncingPack) {
  const Chute chute = plane_chute(40.0, false, 0.02);
  Model m = linear_model(1.0, 0.0);
  m.particle.normal_damping_ratio = m.wall.normal_damping_ratio = 0.0;
  System s = bouncing_cap(chute, m, 100);
  const double e0 = total(energy(s));
  const double ekin0 = energy(s).kinetic;
  // Verlet's energy error is bounded, O((w dt)^2) of the elastic energy (w dt = pi / 20 here),
  // and averages out; a drift would show as a shift between the first and the last tenth. Each
  // contact that begins between two steps adds an error of that order, so the shift is a random
  // walk over the collisions: over trajectories that differ only by round-off (the order of the
  // particle arrays) it measured 0.8e-3 to 5.1e-3 of the kinetic energy, the fluctuation 2.6e-3
  // to 6.6e-3; a missed or one-sided contact force gives errors of order 1.
  double first = 0.0, last = 0.0, worst = 0.0;
  const int steps = 100000, every = 100, window = steps / 10 / every;
  for (int k = 0; k < steps; ++k) {
    step(s);
    if (k % every != 0) continue;
    const double e = total(energy(s)) - e0;
    worst = std::max(worst, std::abs(e));
    if (k < steps / 10) first += e / window;
    if (k >= steps - steps / 10) last += e / window;
  }
  // Relative to the kinetic energy that moves the pack (the potential energy's zero is arbitrary).
  EXPECT_LT(std::abs(last - first) / ekin0, 1e-2) << "drift " << last - first << " J of " << ekin0 << " J";
  EXPECT_LT(worst / ekin0, 1.5e-2) << "fluctuation " << worst << " J";
  EXPECT_GT(s.nl.sorts, 100);  // the arrays were reordered all along
  EXPECT_GT(s.nl.builds, 10);  // the pack really moved
}

// The energy is the law's own: an undamped Hertz-Mindlin impact stores 8/15 E* sqrt(R*) delta^(5/2)
// (docs/physics.md §2), so kinetic + elastic stays at its start through the contact to Verlet's
// O((w dt)^2) (1e-4 here at t_c / 200); with the linear law's 1/2 k delta^2 it would miss the
// stored energy by a large factor at the deepest overlap.
TEST(Conservation, HertzMindlinImpactKeepsTheLawsOwnEnergy) {
  const Chute chute = plane_chute(0.0);
  Model m = linear_model(1.0, 0.0);
  m.law = ContactLaws::index<HertzMindlinLaw>;
  m.gravity = {};
  for (auto* c : {&m.particle, &m.wall}) {
    c->normal_damping_ratio = 0.0;
    c->effective_modulus = 1e8;
    c->effective_shear_modulus = 4e7;
  }
  const double r = 0.0025, v = 0.5, ms = 0.5 * sphere_mass(r);
  m.dt = HertzMindlinLaw::contact_time(ms, 0.5 * r, 2.0 * v, m.particle) / 200.0;
  System s = make_system(chute, m);
  s.p.add({0.0, 0.0, 0.5}, r, density);
  s.p.add({0.0051, 0.0, 0.5}, r, density);
  s.p.velocity[0] = {v, 0.0, 0.0};
  s.p.velocity[1] = {-v, 0.0, 0.0};
  start(s);
  const double e0 = energy(s).kinetic;
  double worst = 0.0, deepest = 0.0, stored = 0.0;
  for (int k = 0; k < 2000; ++k) {
    step(s);
    const Energy e = energy(s);
    worst = std::max(worst, std::abs(e.kinetic + e.elastic - e0));
    if (e.elastic > stored) {
      stored = e.elastic;
      deepest = 2 * r - norm(s.p.position[1] - s.p.position[0]);
    }
  }
  EXPECT_LT(worst / e0, 1e-3);
  EXPECT_GT(stored / e0, 0.99);  // nearly all of it is stored at the turn
  // Hertz's deepest overlap, (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) for the approach speed 2v,
  // within 1 % (the turn falls between two steps: dt / t_c = 1/200 of a flat maximum).
  const double theory = std::pow(15.0 * ms * 4.0 * v * v / (16.0 * 1e8 * std::sqrt(0.5 * r)), 0.4);
  EXPECT_NEAR(deepest, theory, 0.01 * theory);
}

TEST(Conservation, MomentumWithoutWallsToRoundOff) {
  const Chute chute = plane_chute(40.0, false, 0.02);
  Model m = linear_model(0.75, 0.6);
  m.particle.shear_damping_ratio = 0.2;
  m.gravity = {};
  m.rolling = SpinModels::index<FreeRolling>;
  System s = bouncing_cap(chute, m, 100);
  s.walls.surface = s.walls.cap = false;
  auto momentum = [&] {
    V3 p{};
    for (std::size_t i = 0; i < s.p.size(); ++i) p += s.p.mass[i] * s.p.velocity[i];
    return p;
  };
  const V3 p0 = momentum();
  double scale = 0.0;
  for (std::size_t i = 0; i < s.p.size(); ++i) scale += s.p.mass[i] * norm(s.p.velocity[i]);
  for (int k = 0; k < 5000; ++k) step(s);
  const V3 dp = momentum() - p0;
  EXPECT_LT(norm(dp), 1e-13 * scale) << "momentum change " << norm(dp) << " of " << scale;
}

// A sphere sent along -normal at a point of the dam's edge or corner (chute frame offsets).
V3 rebound(const Chute& chute, ChutePoint on_dam, V3 normal_syn, double speed) {
  Model m = linear_model(0.75, 0.5);
  m.gravity = {};
  const double r = 0.0025;
  m.dt = step_for(sphere_mass(r));
  System s = make_system(chute, m);
  s.walls.dam = true;
  const double l = 1.0 / norm(normal_syn);
  const V3 nrm = l * normal_syn;
  const V3 normal_lab = to_v3(chute.vector_to_lab(0.0, to_vec3(nrm)));
  const ChutePoint c{on_dam.s + (r + 0.001) * nrm.x, on_dam.y + (r + 0.001) * nrm.y, on_dam.n + (r + 0.001) * nrm.z};
  s.p.add(to_v3(chute.to_lab(c)), r, density);
  s.p.velocity[0] = (-speed) * normal_lab;
  start(s);
  double closest = 1.0;
  for (int k = 0; k < 4000; ++k) {
    step(s);
    closest = std::min(closest, chute.dam_distance(to_vec3(s.p.position[0])).distance);
  }
  EXPECT_GT(closest, 0.0) << "the sphere's centre reached the dam";
  return s.p.velocity[0];
}

TEST(Walls, DamEdgeAndCornerReboundAlongTheirNormal) {
  const Chute chute = plane_chute(40.0, true);
  const ChuteBox b = chute.dam_box();
  struct Where {
    ChutePoint p;
    V3 n;
  };
  const Where cases[] = {
      {{b.s_min, 0.0, b.n_max}, {-1, 0, 1}},            // upstream top edge
      {{b.s_min, b.y_min, b.n_max}, {-1, -1, 1}},       // top corner
      {{b.s_min, b.y_max, 0.5 * b.n_max}, {-1, 1, 0}},  // vertical edge
  };
  const double e = 0.75, v = 0.5;
  for (const Where& w : cases) {
    const V3 out = rebound(chute, w.p, w.n, v);
    const V3 n_lab = (1.0 / norm(w.n)) * to_v3(chute.vector_to_lab(0.0, to_vec3(w.n)));
    EXPECT_GT(dot(out, n_lab) / norm(out), 1.0 - 1e-9) << "rebound not along the normal";
    EXPECT_NEAR(norm(out), e * v, 0.01 * e * v);
  }
}

TEST(Walls, NothingPassesThroughTheDamAtFiveMetresPerSecond) {
  const Chute chute = plane_chute(40.0, true);
  const ChuteBox b = chute.dam_box();
  for (double r : {0.002, 0.003}) {  // the lightest and heaviest spheres
    Model m = linear_model(0.75, 0.5);
    m.gravity = {};
    m.dt = step_for(0.5 * sphere_mass(0.002));
    System s = make_system(chute, m);
    s.walls.dam = true;
    s.p.add(to_v3(chute.to_lab({b.s_min - r - 0.001, 0.0, 0.5 * b.n_max})), r, density);
    s.p.velocity[0] = 5.0 * to_v3(chute.tangent(0.0));
    start(s);
    double closest = 1.0;
    for (int k = 0; k < 3000; ++k) {
      step(s);
      closest = std::min(closest, chute.dam_distance(to_vec3(s.p.position[0])).distance);
    }
    // k = 1200 N/m: the largest overlap is v sqrt(m / k) = 1.4 mm (r = 2 mm) and 1.7 mm (r = 3 mm).
    EXPECT_GT(closest, 0.2 * r);
    EXPECT_LT(dot(s.p.velocity[0], to_v3(chute.tangent(0.0))), 0.0);  // bounced back
  }
}

// The force on the dam (dem.nc's dam_force_*, issue 21): a sphere held against the upstream face
// with overlap delta, at rest, pushes it downstream with k_n delta, to the round-off of the
// overlap (computed from coordinates of order 1 m: 1e-16 m, 1e-11 of delta).
TEST(DamForce, ASpherePressedOnTheFaceGivesKnDelta) {
  const Chute chute = plane_chute(0.0, true);
  Model m = linear_model(0.75, 0.5);
  m.gravity = {};
  const double r = 0.0025, delta = 2e-5;
  m.dt = step_for(sphere_mass(r));
  System s = make_system(chute, m);
  s.walls.dam = true;
  const double face = chute.dam_box().s_min;
  s.p.add(to_v3(chute.to_lab({face - r + delta, 0.0, 0.02})), r, density);
  start(s);
  const Vec3 f = force_on_dam(s);
  EXPECT_NEAR(f[0], k_n * delta, 1e-9 * k_n * delta);
  EXPECT_NEAR(f[1], 0.0, 1e-15);
  EXPECT_NEAR(f[2], 0.0, 1e-15);
}

// A chain of 12 frictionless spheres slides down a 10 degree bed onto the dam and comes to
// rest against it (normal damping, e = 0.3): the bed cannot hold them along s, so the dam takes
// their whole weight along the slope, M g sin(zeta), and nothing across or along n. 0.5 %
// allows for the motion left after 3 s (the chain's kinetic energy is then below 1e-9 J).
TEST(DamForce, ARestingChainAgainstTheDamPushesWithItsWeightAlongTheSlope) {
  const double zeta = deg_to_rad(10.0);
  const Chute chute = plane_chute(10.0, true);
  Model m = linear_model(0.3, 0.0);
  const double r = 0.0025;
  m.dt = step_for(0.5 * sphere_mass(r));
  System s = make_system(chute, m);
  s.walls.surface = s.walls.dam = true;
  const double face = chute.dam_box().s_min;
  double mass = 0.0;
  for (int k = 0; k < 12; ++k) {
    s.p.add(to_v3(chute.to_lab({face - r - 0.001 - k * (2 * r + 0.001), 0.0, r})), r, density);
    mass += s.p.mass.back();
  }
  start(s);
  while (s.time < 3.0) step(s);
  const Vec3 f = force_on_dam(s);
  const double weight = mass * 9.81 * std::sin(zeta);
  EXPECT_NEAR(f[0], weight, 5e-3 * weight);
  EXPECT_NEAR(f[1], 0.0, 1e-3 * weight);
  EXPECT_NEAR(f[2], 0.0, 5e-3 * weight);
}

TEST(Walls, CapHoldsThePackAndLiftsAway) {
  const Chute chute = plane_chute(40.0, false, 0.02);
  Model m = linear_model(0.5, 0.5);
  System s = bouncing_cap(chute, m, 60);
  for (int k = 0; k < 4000; ++k) step(s);
  for (std::size_t i = 0; i < s.p.size(); ++i)
    EXPECT_LT(norm(s.p.position[i] - to_v3(chute.cap_centre())), 0.02) << "particle " << i << " left the cap";
}

// The row pass skips the wall code of a particle with no wall near and no wall slot in use;
// a particle that still holds a slot when its wall is switched off must lose it there.
TEST(Walls, ASwitchedOffWallLeavesNoHistory) {
  const Chute chute = plane_chute(15.0);
  Model m = linear_model(0.3, std::tan(deg_to_rad(20.0)));
  const double r = 0.0025;
  m.dt = step_for(sphere_mass(r));
  System s = make_system(chute, m);
  s.walls.surface = true;
  const double overlap = sphere_mass(r) * 9.81 * std::cos(deg_to_rad(15.0)) / k_n;
  s.p.add(to_v3(chute.to_lab({1.0, 0.0, r - overlap})), r, density);
  s.p.inv_inertia[0] = 0.0;
  start(s);
  for (int k = 0; k < 500; ++k) step(s);
  // At rest on the incline: one surface slot whose spring holds m g sin(zeta) / k_s = 4e-7 m.
  ASSERT_EQ(s.p.wall_used[0], 1);
  EXPECT_EQ(s.p.wall_partner[0], wall_surface);
  EXPECT_GT(norm(s.p.wall_spring[0]), 1e-7);
  s.walls.surface = false;
  step(s);
  EXPECT_EQ(s.p.wall_used[0], 0);
  EXPECT_EQ(s.p.wall_partner[0], no_partner);
}

// Particle B pressed against a fixed A, sliding across it, then sticking.
System history_pair(bool rebuild_every_step, double& spring_len, bool& slid) {
  const Chute chute = plane_chute(0.0);
  static const Chute keep = chute;
  Model m = linear_model(0.75, 0.3);
  m.particle.shear_damping_ratio = 0.1;
  m.gravity = {-2.0, 0.3, 0.0};  // pushes B (at +x) into A; across, 0.3 < mu 2: sticks
  const double r = 0.0025;
  m.dt = step_for(sphere_mass(r));
  System s = make_system(keep, m);
  s.p.add({0.5, 0.0, 0.5}, r, density);
  s.p.add({0.5 + 2 * r - sphere_mass(r) * 2.0 / k_n, 0.0, 0.5}, r, density);
  s.p.inv_mass[0] = s.p.inv_inertia[0] = 0.0;  // A fixed
  s.p.inv_inertia[1] = 0.0;                    // B does not turn
  s.p.velocity[1] = {0.0, 0.01, 0.0};          // sliding across A
  start(s);
  const double y0 = s.p.position[1].y;
  for (int k = 0; k < 3000; ++k) {
    if (rebuild_every_step) build_neighbours(s);
    step(s);
  }
  // Sliding: B went much further than the spring alone allows (mu F_n / k_s = 1e-7 m).
  slid = s.p.position[1].y - y0 > 1e-5;
  V3 spring{};
  spring_len = find_spring(contact_history(s.p, s.nl), 1, 0, spring) ? norm(spring) : 0.0;
  return s;
}

TEST(History, TangentialSpringSurvivesNeighbourRebuilds) {
  double len_a = 0, len_b = 0;
  bool slid_a = false, slid_b = false;
  const System a = history_pair(false, len_a, slid_a);
  const System b = history_pair(true, len_b, slid_b);
  EXPECT_TRUE(slid_a);
  // Sticking: the spring carries the tangential part of B's load m g at the contact's final normal.
  const V3 n = (1.0 / norm(a.p.position[1] - a.p.position[0])) * (a.p.position[1] - a.p.position[0]);
  const V3 g = a.model.gravity;
  const double load_t = sphere_mass(0.0025) * norm(g - dot(g, n) * n);
  EXPECT_NEAR(k_n * len_a, load_t, 1e-3 * load_t);
  EXPECT_LT(std::abs(a.p.velocity[1].y), 1e-4);  // and B has stopped sliding
  EXPECT_GT(b.nl.builds, 2000);
  EXPECT_EQ(a.p.position[1].y, b.p.position[1].y);  // the list's order never enters the sums
  EXPECT_EQ(len_a, len_b);
}

TEST(Threads, ResultsDoNotDependOnTheThreadCount) {
  const Chute chute = plane_chute(40.0, false, 0.05);  // 1500 particles: the kernels run in parallel
  const Model m = linear_model(0.75, 0.5);
  const int before = omp_get_max_threads();
  std::vector<V3> x[2];
  for (int t : {1, 2}) {
    omp_set_num_threads(t);
    System s = bouncing_cap(chute, m, 1500);
    for (int k = 0; k < 600; ++k) step(s);  // a spatial sort at step 500
    x[t - 1] = s.p.position;
  }
  omp_set_num_threads(before);
  for (std::size_t i = 0; i < x[0].size(); ++i) {
    ASSERT_EQ(x[0][i].x, x[1][i].x);  // each particle sums its pairs in the order of the list's rows
    ASSERT_EQ(x[0][i].z, x[1][i].z);
  }
}

// 1500 spheres fallen into a heap in the cap (4000 steps, never sorted): contacts with springs.
System heap_in_cap(const Chute& chute) {
  Model m = linear_model(0.75, 0.5);
  m.rolling = SpinModels::index<ConstraintRolling>;
  System a = bouncing_cap(chute, m, 1500);
  a.nl.sort_interval = 0;
  for (int k = 0; k < 4000; ++k) step(a);
  return a;
}

// The list by brute force: every active pair i < j with |x_i - x_j| < (r_i + skin) + r_j, in
// row i, sorted by j.
std::vector<std::vector<int>> brute_force_rows(const Particles& p, double skin) {
  std::vector<std::vector<int>> rows(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      if (!p.active[i] || !p.active[j]) continue;
      const V3 d = p.position[i] - p.position[j];
      const double reach = (p.radius[i] + skin) + p.radius[j];
      if (dot(d, d) < reach * reach) rows[i].push_back(static_cast<int>(j));
    }
  return rows;
}

TEST(Neighbours, TheListHoldsEveryPairWithinReachOnceOnAnyThreadCount) {
  // 3000 spheres of 2 - 3 mm (two threads from 1024 on) scattered around the origin, so that the
  // cells straddle zero on every axis, in a random order; every seventh inactive. A failure here
  // would be a missed or doubled pair (a cell of the half stencil skipped or visited twice).
  Particles p;
  std::uint64_t state = 12345;
  auto uniform = [&]() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  for (int k = 0; k < 3000; ++k)
    p.add({0.08 * uniform() - 0.04, 0.08 * uniform() - 0.04, 0.04 * uniform() - 0.02}, 0.002 + 0.001 * uniform(),
          density);
  for (std::size_t i = 0; i < p.size(); i += 7) p.active[i] = 0;
  const std::vector<std::vector<int>> expected = brute_force_rows(p, 0.001);
  std::size_t pairs = 0;
  for (const auto& row : expected) pairs += row.size();
  ASSERT_GT(pairs, 3000u);  // a dense enough pack that most cells hold several spheres
  const int before = omp_get_max_threads();
  for (int t : {1, 2}) {
    omp_set_num_threads(t);
    NeighbourList nl;
    nl.skin = 0.001;
    build_neighbours(p, nl);
    ASSERT_EQ(nl.start.size(), p.size() + 1);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const std::vector<int> row(nl.index.begin() + nl.start[i], nl.index.begin() + nl.start[i + 1]);
      ASSERT_EQ(row, expected[i]) << "row " << i << ", " << t << " threads";
    }
  }
  omp_set_num_threads(before);
}

TEST(Neighbours, HistoryCarriedRowByRowIsTheHistoryCarriedByIds) {
  // A heap with springs: a rebuild in place (the rows merged with the previous ones) and a rebuild
  // from the history by the pairs' ids (as after a sort) must give the same springs to the bit.
  const Chute chute = plane_chute(40.0, false, 0.05);
  System a = heap_in_cap(chute);
  for (std::size_t i = 0; i < a.p.size(); ++i) a.p.position[i].z += 1e-4 * std::sin(static_cast<double>(i));
  System b = a;
  b.nl.pending = contact_history(b.p, b.nl);
  b.nl.has_pending = true;
  build_neighbours(a);
  build_neighbours(b);
  ASSERT_EQ(a.nl.index, b.nl.index);
  long touching = 0;
  for (std::size_t e = 0; e < a.nl.index.size(); ++e) {
    ASSERT_EQ(a.nl.touching[e], b.nl.touching[e]) << e;
    ASSERT_EQ(a.nl.spring[e].x, b.nl.spring[e].x) << e;
    ASSERT_EQ(a.nl.spring[e].z, b.nl.spring[e].z) << e;
    touching += a.nl.touching[e];
  }
  EXPECT_EQ(a.nl.reverse_touching, b.nl.reverse_touching);
  EXPECT_GT(touching, 1000);  // the heap's 1,231 contacts, each with its spring
}

TEST(Sort, ForcesAndHistoryDoNotDependOnTheParticleOrder) {
  const Chute chute = plane_chute(40.0, false, 0.05);
  System a = heap_in_cap(chute);
  System b = a;
  const std::vector<int> order = sort_particles(b, 2.0 * max_radius(b.p) + b.nl.skin);
  bool moved = false;
  for (std::size_t i = 0; i < order.size(); ++i) moved |= order[i] != static_cast<int>(i);
  ASSERT_TRUE(moved);
  build_neighbours(b);
  compute_forces(a);
  compute_forces(b);
  const std::vector<std::size_t> ia = id_order(a.p), ib = id_order(b.p);
  double scale = 0.0;
  for (std::size_t i = 0; i < a.p.size(); ++i) scale = std::max(scale, norm(a.p.force[i]));
  // Only the order of the sums changes: round-off of a few terms, 1e-12 of the largest force.
  long contacts = 0;
  for (std::size_t id = 0; id < ia.size(); ++id) {
    ASSERT_LT(norm(a.p.force[ia[id]] - b.p.force[ib[id]]), 1e-12 * scale) << "particle " << id;
    ASSERT_LT(norm(a.p.torque[ia[id]] - b.p.torque[ib[id]]), 1e-12 * scale * 0.003) << "particle " << id;
    ASSERT_EQ(a.p.contacts[ia[id]], b.p.contacts[ib[id]]);
    contacts += a.p.contacts[ia[id]];
  }
  EXPECT_GT(contacts, 2000);  // a heap: about two contacts per particle
  const ContactHistory ha = contact_history(a.p, a.nl), hb = contact_history(b.p, b.nl);
  ASSERT_EQ(ha.size(), hb.size());
  ASSERT_GT(ha.size(), 1000u);
  for (std::size_t lo = 0; lo + 1 < ha.start.size(); ++lo)
    for (int q = ha.start[lo]; q < ha.start[lo + 1]; ++q) {
      V3 xi{};
      ASSERT_TRUE(find_spring(hb, static_cast<int>(lo), ha.partner[static_cast<std::size_t>(q)], xi));
      EXPECT_LT(norm(xi - ha.spring[static_cast<std::size_t>(q)]), 1e-15);
    }
}

TEST(Tiles, ForcesDoNotDependOnTheTileSize) {
  const Chute chute = plane_chute(40.0, false, 0.05);
  System a = heap_in_cap(chute);
  // Tile 1: every pair goes through the reverse rows; one tile: none does.
  System b = a, c = a;
  b.nl.tile = 1;
  c.nl.tile = a.p.size();
  for (System* s : {&a, &b, &c}) {
    build_neighbours(*s);
    compute_forces(*s);
  }
  ASSERT_EQ(b.nl.reverse_partner.size(), b.nl.index.size());
  ASSERT_EQ(c.nl.reverse_partner.size(), 0u);
  ASSERT_GT(a.nl.reverse_partner.size(), 0u);  // the default tile: some pairs each way
  ASSERT_LT(a.nl.reverse_partner.size(), a.nl.index.size());
  double scale = 0.0;
  for (std::size_t i = 0; i < a.p.size(); ++i) scale = std::max(scale, norm(a.p.force[i]));
  // The same forces summed in another order: round-off of a few terms, 1e-12 of the largest.
  long contacts = 0;
  for (const System* s : {&b, &c})
    for (std::size_t i = 0; i < a.p.size(); ++i) {
      ASSERT_LT(norm(a.p.force[i] - s->p.force[i]), 1e-12 * scale) << "particle " << i;
      ASSERT_LT(norm(a.p.torque[i] - s->p.torque[i]), 1e-12 * scale * 0.003) << "particle " << i;
      ASSERT_EQ(a.p.contacts[i], s->p.contacts[i]);
      contacts += a.p.contacts[i];
    }
  EXPECT_GT(contacts, 4000);  // about two contacts per particle, counted for b and c
}

// The threads' share of the tiles follows their speeds a tile at a time and never leaves a
// thread without tiles.
TEST(TileShare, MovesOneTileTowardsTheIdleThread) {
  TileShare share;
  ASSERT_EQ(tile_share(share, 10, 2), (std::vector<std::size_t>{0, 5, 10}));
  share.busy = {1.0, 1.05};  // within a tile's time (0.205 s): stays
  rebalance(share);
  EXPECT_EQ(share.first, (std::vector<std::size_t>{0, 5, 10}));
  share.busy = {2.0, 1.0};  // thread 0 is slower: it gives up one tile
  rebalance(share);
  EXPECT_EQ(share.first, (std::vector<std::size_t>{0, 4, 10}));
  for (int k = 0; k < 20; ++k) {
    share.busy = {0.0, 1.0};  // thread 1 far slower, every time: down to one tile
    rebalance(share);
  }
  EXPECT_EQ(share.first, (std::vector<std::size_t>{0, 9, 10}));
  // A new tile count or team starts from even shares.
  EXPECT_EQ(tile_share(share, 9, 3), (std::vector<std::size_t>{0, 3, 6, 9}));
}

// The row pass's prefetch (for large N) asks for data and changes nothing: the same trajectory
// to the bit, through contacts that begin and end and several neighbour builds.
TEST(Prefetch, TheSameTrajectoryToTheBit) {
  const Chute chute = plane_chute(40.0, false, 0.05);
  System a = heap_in_cap(chute);
  System b = a;
  a.nl.prefetch_from = std::numeric_limits<std::size_t>::max();
  b.nl.prefetch_from = 0;
  const long builds = a.nl.builds;
  for (int k = 0; k < 300; ++k) {
    step(a);
    step(b);
  }
  ASSERT_GT(a.nl.builds, builds);
  for (std::size_t i = 0; i < a.p.size(); ++i) {
    for (const auto& [u, v] : {std::pair{a.p.position[i], b.p.position[i]},
                               {a.p.velocity[i], b.p.velocity[i]},
                               {a.p.omega[i], b.p.omega[i]}}) {
      ASSERT_EQ(u.x, v.x) << "particle " << i;
      ASSERT_EQ(u.y, v.y) << "particle " << i;
      ASSERT_EQ(u.z, v.z) << "particle " << i;
    }
  }
}

}  // namespace
}  // namespace cf::dem
