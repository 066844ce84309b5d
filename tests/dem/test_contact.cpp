// The contact law on two bodies: restitution and duration of head-on impacts (particle-
// particle and particle-wall), friction on an inclined plane, the rolling constraint, local damping.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "helpers.hpp"

namespace cf::dem {
namespace {

using namespace test;

struct Impact {
  double restitution, duration;
};

// Two equal spheres (d = 5 mm) meet head-on at 0.5 m/s each; the overlap's start and end are
// interpolated linearly between steps.
Impact particle_impact(const Model& m0, double fraction) {
  const Chute chute = plane_chute(0.0);
  Model m = m0;
  m.gravity = {};
  const double r = 0.0025;
  m.dt = step_for(0.5 * sphere_mass(r), fraction);
  System s = make_system(chute, m);
  s.p.add({0.0, 0.0, 0.5}, r, density);
  s.p.add({0.0052, 0.0, 0.5}, r, density);
  s.p.velocity[0] = {0.5, 0.0, 0.0};
  s.p.velocity[1] = {-0.5, 0.0, 0.0};
  start(s);
  auto gap = [&] { return norm(s.p.position[1] - s.p.position[0]) - 2 * r; };
  double t_in = -1, t_out = -1, g_old = gap();
  for (int k = 0; k < 200000 && t_out < 0; ++k) {
    step(s);
    const double g = gap();
    if (g_old >= 0 && g < 0) t_in = s.time - s.model.dt * g / (g - g_old);
    if (g_old < 0 && g >= 0) t_out = s.time - s.model.dt * g / (g - g_old);
    g_old = g;
  }
  const double v_out = s.p.velocity[1].x - s.p.velocity[0].x;
  return {v_out / 1.0, t_out - t_in};
}

// A sphere hits the plane at 0.5 m/s without gravity (m* = m).
Impact wall_impact(const Model& m0, double fraction) {
  const Chute chute = plane_chute(0.0);
  Model m = m0;
  m.gravity = {};
  const double r = 0.0025;
  m.dt = step_for(sphere_mass(r), fraction);
  System s = make_system(chute, m);
  s.walls.surface = true;
  s.p.add({0.5, 0.0, r + 0.0002}, r, density);
  s.p.velocity[0] = {0.0, 0.0, -0.5};
  start(s);
  double t_in = -1, t_out = -1, g_old = s.p.position[0].z - r;
  for (int k = 0; k < 200000 && t_out < 0; ++k) {
    step(s);
    const double g = s.p.position[0].z - r;
    if (g_old >= 0 && g < 0) t_in = s.time - s.model.dt * g / (g - g_old);
    if (g_old < 0 && g >= 0) t_out = s.time - s.model.dt * g / (g - g_old);
    g_old = g;
  }
  return {s.p.velocity[0].z / 0.5, t_out - t_in};
}

TEST(Restitution, NoTensionFormulaMatchesTheReferenceTable) {
  // docs/physics.md §2, from integrating one contact: 0.3 -> 0.397, 0.5 -> 0.550, 0.75 -> 0.763, 0.95 -> 0.9505.
  EXPECT_NEAR(no_tension_restitution(damping_ratio_paper(0.3)), 0.397, 5e-4);
  EXPECT_NEAR(no_tension_restitution(damping_ratio_paper(0.5)), 0.550, 5e-4);
  EXPECT_NEAR(no_tension_restitution(damping_ratio_paper(0.75)), 0.763, 5e-4);
  EXPECT_NEAR(no_tension_restitution(damping_ratio_paper(0.95)), 0.9505, 5e-5);
  EXPECT_NEAR(damping_ratio_paper(0.75), 0.0912, 5e-5);  // paper §4
  for (double e : {0.2, 0.3, 0.75, 0.95, 0.999}) EXPECT_NEAR(no_tension_restitution(exact_damping_ratio(e)), e, 1e-12);
}

// The contacts see the half-step velocities (docs/physics.md §2 "Time step"), so the dashpots
// lag half a step and the restitution's error is first order, O(eta omega dt): at the automatic
// step t_c / 10 it is 0.2 % for e = 0.75 and 0.7 % for 0.95, but 3.7 % at t_c / 20 for the strongly
// damped e = 0.3, which needs t_c / 100 (0.7 %). Tolerance 1 % of e.
double impact_fraction(double e) { return e < 0.5 ? 0.01 : default_time_step_fraction; }

TEST(Restitution, HeadOnImpactsRestituteTheInputWithExactDamping) {
  for (double e : {0.3, 0.75, 0.95}) {
    const double fraction = impact_fraction(e);
    const Impact pp = particle_impact(linear_model(e, 0.5), fraction);
    EXPECT_NEAR(pp.restitution, e, 0.01 * e) << "particle-particle, e = " << e;
    const Impact pw = wall_impact(linear_model(e, 0.5), fraction);
    EXPECT_NEAR(pw.restitution, e, 0.01 * e) << "particle-wall, e = " << e;
  }
}

TEST(Restitution, PaperDampingRestitutesTheNoTensionPrediction) {
  for (double e : {0.3, 0.75, 0.95}) {
    const double predicted = no_tension_restitution(damping_ratio_paper(e));
    const double fraction = impact_fraction(e);  // as above
    const Impact pp = particle_impact(linear_model(e, 0.5, RestitutionModel::paper), fraction);
    EXPECT_NEAR(pp.restitution, predicted, 0.01 * predicted) << "e = " << e;
    const Impact pw = wall_impact(linear_model(e, 0.5, RestitutionModel::paper), fraction);
    EXPECT_NEAR(pw.restitution, predicted, 0.01 * predicted) << "e = " << e;
  }
}

TEST(Restitution, ContactDurationMatchesThePrediction) {
  const double r = 0.0025;
  for (double e : {0.3, 0.75, 0.95}) {
    const double eta = exact_damping_ratio(e);
    // The lagging dashpot stiffens the contact by O(eta omega dt): at the automatic step t_c / 10
    // the contact of e = 0.75 is 2.1 % short, at t_c / 20 0.9 %; e = 0.3 is 3.7 % short at t_c / 20
    // and needs t_c / 100. The zero crossings are interpolated linearly, O(dt^2).
    const double fraction = e < 0.5 ? 0.01 : 0.05;
    const Impact pp = particle_impact(linear_model(e, 0.5), fraction);
    const double t_pp = no_tension_contact_duration(eta, std::sqrt(k_n / (0.5 * sphere_mass(r))));
    EXPECT_NEAR(pp.duration, t_pp, 0.02 * t_pp) << "e = " << e;
    const Impact pw = wall_impact(linear_model(e, 0.5), fraction);
    const double t_pw = no_tension_contact_duration(eta, std::sqrt(k_n / sphere_mass(r)));
    EXPECT_NEAR(pw.duration, t_pw, 0.02 * t_pw) << "e = " << e;
  }
}

TEST(Restitution, HertzMindlinIsElasticWithoutDampingAndDissipatesWithIt) {
  Model m = linear_model(1.0, 0.5);
  m.law = ContactLaws::index<HertzMindlinLaw>;
  for (auto* c : {&m.particle, &m.wall}) {
    c->effective_modulus = 1e8;  // soft, so that t_c / 20 is not tiny
    c->effective_shear_modulus = 4e7;
  }
  // Without damping the Hertz contact is elastic (Verlet conserves its energy to O(dt^2)).
  EXPECT_NEAR(particle_impact(m, 0.002).restitution, 1.0, 1e-3);
  // With beta of (P1) for e = 0.75 the Tsuji form restitutes about e; with no tension somewhat more.
  m.particle.normal_damping_ratio = damping_ratio_paper(0.75);
  const double e = particle_impact(m, 0.002).restitution;
  EXPECT_GT(e, 0.75);
  EXPECT_LT(e, 0.85);
}

// A sphere (d = 5 mm) in equilibrium on a plane of inclination zeta; returns the velocity along
// the slope at t1 and t2 and the displacement at t2. `constraint`: the paper's rolling
// constraint (P7, P8) with lambda = 0.01 s, n = 0.75.
Slide on_incline(double zeta_deg, double mu, bool rotation, double t1, double t2, bool constraint = false) {
  Model m = linear_model(0.75, mu);
  m.wall.shear_damping_ratio = 0.3;
  if (constraint) {
    m.rolling = SpinModels::index<ConstraintRolling>;
    m.rolling_exponent = 0.75;
    m.retarding_time = 0.01;
  }
  return incline_run(zeta_deg, m, t1, t2, rotation);
}

TEST(Friction, AtRestBelowTheFrictionAngle) {
  const Slide sl = on_incline(15.0, std::tan(deg_to_rad(20.0)), false, 0.1, 0.3);
  // The tangential spring deflects by m g sin(zeta) / k_s = 2e-7 m; nothing else moves.
  EXPECT_LT(sl.moved, 1e-6);
  EXPECT_LT(std::abs(sl.v2), 1e-5);
}

TEST(Friction, SlidesWithCoulombAccelerationAboveIt) {
  const double zeta = deg_to_rad(30.0), mu = std::tan(deg_to_rad(20.0));
  const Slide sl = on_incline(30.0, mu, false, 0.1, 0.3);
  const double a = 9.81 * (std::sin(zeta) - mu * std::cos(zeta));
  EXPECT_NEAR((sl.v2 - sl.v1) / 0.2, a, 0.01 * a);
}

TEST(Friction, RollsWithoutSlipAtFiveSevenths) {
  // tan zeta = 0.36 < 7/2 mu: friction suffices for rolling without slip.
  const double zeta = deg_to_rad(20.0);
  const Slide sl = on_incline(20.0, std::tan(zeta), true, 0.1, 0.3);
  const double a = 5.0 / 7.0 * 9.81 * std::sin(zeta);
  EXPECT_NEAR((sl.v2 - sl.v1) / 0.2, a, 0.01 * a);
}

// A 5 mm sphere resting on a level plane, without shear damping, is given 1 mm/s sideways: its
// contact point u = v_x - r omega_y oscillates on the tangential spring (it sticks: the spring
// force stays below a third of mu F_n) with omega_t^2 = 3.5 k_t / m (the spin adds 2.5 to 1/m).
// The spring advances by dt u(n+1/2), as velocity Verlet advances positions, so the oscillation
// keeps its amplitude and has the leapfrog's period 2 pi / omega_h, omega_h = (2/dt)
// asin(omega_t dt/2) (docs/physics.md §2 "Time step"). Integrated with the velocity predicted to
// the end of the step, it kept 0.25 % of its amplitude after nine periods, and its period was
// 2.4 % short, at the default step (omega_t dt = 0.42). Tolerances: the period 2e-3 (the torque's
// lever is r minus half the overlap, 3e-4 of r); the amplitude 3 % (a sampled peak misses the
// true one by up to 1 - cos(omega_t dt / 2) = 2.2 %).
TEST(TimeStep, TheTangentialSpringOscillatesAsVelocityVerletDoes) {
  const Chute chute = plane_chute(0.0);
  const Model m0 = linear_model(0.75, 0.5);
  const double r = 0.0025, mass = sphere_mass(r);
  for (double fraction : {0.05, default_time_step_fraction}) {
    Model m = m0;
    m.dt = step_for(0.5 * mass, fraction);  // the step of a 5 mm pair, as in a case
    System s = make_system(chute, m);
    s.walls.surface = true;
    s.p.add({0.5, 0.0, r - mass * 9.81 / k_n}, r, density);
    s.p.velocity[0] = {0.001, 0.0, 0.0};
    start(s);
    const double omega_t = std::sqrt(3.5 * k_n / mass);
    const double omega_h = 2.0 / m.dt * std::asin(0.5 * omega_t * m.dt);
    const double period = 2.0 * std::numbers::pi / omega_h;
    std::vector<double> up;  // upward zero crossings of u
    double first_peak = 0.0, last_peak = 0.0, u_old = 0.001;
    while (up.size() < 10) {
      step(s);
      const double u = s.p.velocity[0].x - r * s.p.omega[0].y;
      if (u_old < 0 && u >= 0) up.push_back(s.time - m.dt * u / (u - u_old));
      if (up.empty()) first_peak = std::max(first_peak, std::abs(u));
      if (up.size() == 9) last_peak = std::max(last_peak, std::abs(u));
      u_old = u;
      ASSERT_LT(s.time, 20 * period) << "no oscillation at fraction " << fraction;
    }
    EXPECT_NEAR((up.back() - up.front()) / 9.0, period, 2e-3 * period) << "fraction " << fraction;
    EXPECT_GT(last_peak, 0.97 * first_peak) << "fraction " << fraction;
    EXPECT_LT(last_peak, 1.03 * first_peak) << "fraction " << fraction;
  }
}

TEST(Rolling, ConstraintDecaysOmegaAsKLambdaToTheTOverLambda) {
  const Chute chute = plane_chute(0.0);
  Model m = linear_model(0.75, 0.5);
  m.rolling = SpinModels::index<ConstraintRolling>;
  m.rolling_exponent = 0.5;
  m.retarding_time = 0.01;
  const double r = 0.0025;
  m.dt = step_for(sphere_mass(r));
  System s = make_system(chute, m);
  s.walls.surface = true;
  const double overlap = sphere_mass(r) * 9.81 / k_n;
  s.p.add({0.5, 0.0, r - overlap}, r, density);  // one contact, at rest
  s.p.add({0.5, 0.2, 0.3}, r, density);          // free flight, no contact
  s.p.omega[0] = {0.0, 0.0, 10.0};               // spin about the normal: no slip at the contact
  s.p.omega[1] = {3.0, -2.0, 1.0};
  start(s);
  for (int k = 0; k < 2000; ++k) {
    step(s);
    ASSERT_EQ(s.p.contacts[0], 1);
    ASSERT_EQ(s.p.contacts[1], 0);
  }
  const double k_lambda = 1.0 / (1.0 + std::pow(1.0, 0.5));                      // (P7), c = 1
  const double expected = 10.0 * std::pow(k_lambda, s.time / m.retarding_time);  // (P8)
  EXPECT_NEAR(s.p.omega[0].z, expected, 1e-6 * expected);
  EXPECT_EQ(s.p.omega[1].x, 3.0);  // free flight keeps omega exactly
  EXPECT_EQ(s.p.omega[1].y, -2.0);
  EXPECT_EQ(s.p.omega[1].z, 1.0);
  EXPECT_NEAR(rolling_factor(4, 1.0, 0.01, 0.01), 0.2, 1e-15);  // 1 / (1 + 4)
  EXPECT_EQ(rolling_factor(0, 1.0, 0.01, 0.01), 1.0);
}

// The constraint (P8) is a viscous drag on the spin, not a static rolling resistance: a sphere
// on a 20 deg plane, whose friction (25 deg) would hold it if it could not turn, rolls and
// settles at the speed where gravity balances the drag; it never comes to rest. Exact (no
// slip, one contact: k_lambda = 1/2 for every n): gamma = ln(1/k_lambda) / lambda,
// I domega/dt = F r - I gamma omega, m dv/dt = m g sin(zeta) - F, v = omega r, so
// v_terminal = g sin(zeta) r^2 m / (I gamma) = g sin(zeta) / (0.4 gamma), reached with the time
// constant (1 + 0.4) / (0.4 gamma) = 0.05 s. Tolerance 1 %: the per-step factor
// exp(-gamma dt) against the continuous drag is off by O(gamma dt) = 0.2 %, and at 0.6 s the
// transient is exp(-12) of the start. This is why a dead zone of spheres keeps creeping round
// the dam's edges (docs/validation.md).
TEST(Rolling, ConstraintRollsAtATerminalSpeedInsteadOfStopping) {
  const double zeta = deg_to_rad(20.0);
  const Slide sl = on_incline(20.0, std::tan(deg_to_rad(25.0)), true, 0.5, 0.6, true);
  const double gamma = std::log(2.0) / 0.01;                        // ln(1 / k_lambda) / lambda, c = 1
  const double v_terminal = 9.81 * std::sin(zeta) / (0.4 * gamma);  // 0.121 m/s
  EXPECT_NEAR(sl.v1, v_terminal, 0.01 * v_terminal);
  EXPECT_NEAR(sl.v2, v_terminal, 0.01 * v_terminal);
}

TEST(Rolling, TorqueModelSlowsButNeverReverses) {
  const Chute chute = plane_chute(0.0);
  Model m = linear_model(0.75, 0.5);
  m.rolling = SpinModels::index<TorqueRolling>;
  m.particle.rolling_friction = m.wall.rolling_friction = 0.04;  // stops the spin within about 50 steps
  const double r = 0.0025;
  m.dt = step_for(sphere_mass(r));
  System s = make_system(chute, m);
  s.walls.surface = true;
  s.p.add({0.5, 0.0, r - sphere_mass(r) * 9.81 / k_n}, r, density);
  s.p.omega[0] = {0.0, 0.0, 1.0};
  start(s);
  // Each step removes mu_r R* F_n dt / I = mu_r r m g dt / (0.4 m r^2) of |omega| (R* = r at a wall).
  const double dw = m.wall.rolling_friction * 9.81 * m.dt / (0.4 * r);
  step(s);
  EXPECT_NEAR(s.p.omega[0].z, 1.0 - dw, 1e-3 * dw);
  for (int k = 0; k < 100; ++k) step(s);
  EXPECT_EQ(s.p.omega[0].z, 0.0);
}

// PFC local damping F_k - alpha |F_k| sign(v_k): a sphere falling freely (no contact, no
// reverse row) feels (1 - alpha) m g once it moves, so v(t) = -(1 - alpha) g t. The first half
// kick (v = 0: undamped) adds alpha g dt / 2, 1e-4 of v at t = 0.1 s; 1e-3 allows for it.
TEST(LocalDamping, FreeFallAtOneMinusAlphaG) {
  const Chute chute = plane_chute(0.0);
  Model m = linear_model(0.75, 0.5);
  m.local_damping = 0.3;
  const double r = 0.0025;
  m.dt = step_for(sphere_mass(r));
  System s = make_system(chute, m);
  s.p.add({0.5, 0.0, 0.5}, r, density);
  start(s);
  while (s.time < 0.1) step(s);
  const double expected = -(1.0 - m.local_damping) * 9.81 * s.time;
  EXPECT_NEAR(s.p.velocity[0].z, expected, 1e-3 * std::abs(expected));
}

}  // namespace
}  // namespace cf::dem
