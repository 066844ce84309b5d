// Rest as a constraint (docs/physics.md §6): a pile the static Coulomb balance admits against
// the dam on the 40 deg incline stays exactly at rest, a steeper one flows; the
// Pouliquen-Forterre law keeps a steady uniform layer at Fr = beta h / h_stop - Gamma and holds
// a layer thinner than h_stop at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "core/chute.hpp"
#include "helpers.hpp"
#include "savage_hutter/phases.hpp"

using namespace cf;
using namespace cf::sh;

namespace {

std::string incline_with_dam(double phi, double delta) {
  std::ostringstream o;
  o << "name = \"pile\"\n[chute]\nshape = \"plane\"\ninclination_deg = 40\nlength = 1.0\nwidth = 0.1\n"
       "side_walls = true\n[release]\ncap_position = 0.1\ncap_radius = 0.02\n[dam]\nposition = 0.7\n"
       "height = 0.08\nwidth = 0.1\nthickness = 0.02\n[material]\ninternal_friction_deg = "
    << phi << "\nbasal_friction_deg = " << delta << "\n";
  return o.str();
}

bool at_rest(const Solver& S) {
  for (std::size_t k = 0; k < S.model.cells(); ++k)
    if (S.w.hu()[k] != 0.0 || S.w.hv()[k] != 0.0) return false;
  return true;
}

struct PileResult {
  double volume_change = 0, max_dh = 0, peak_speed = 0, first_motion = -1, first_s = 0;
  bool rest = false;
};

// A pile against the dam's upstream face (s = 0.7 m), 50 mm deep there, its surface rising
// upslope at dh/ds = slope relative to the bed, ending on a cell face (10 mm cells, 1D).
PileResult pile(const std::string& scheme, double phi, double delta, double slope) {
  auto t = test::make_case(incline_with_dam(phi, delta), {"sh.cells_s=100", "sh.cells_y=1", "sh.scheme=" + scheme});
  Solver S = make_solver(t.c, t.s);
  const double length = std::round(0.05 / slope / 0.01) * 0.01;  // whole cells
  set_state(S, [&](double s, double) { return s < 0.7 && s > 0.7 - length ? slope * (s - (0.7 - length)) : 0.0; });
  const std::vector<double> h0(S.w.h(), S.w.h() + S.model.cells());
  const double v0 = volume(S.model, S.w);
  PileResult r;
  while (S.t < 1.0) {
    step(S, 1.0);
    r.peak_speed = std::max(r.peak_speed, max_speed(S.model, S.w));
    if (r.first_motion < 0 && r.peak_speed > 0)
      for (std::size_t ix = 2; ix + 2 < S.model.nx; ++ix)
        if (S.w.hu()[S.model.index(ix, 2)] != 0.0) {
          r.first_motion = S.t, r.first_s = S.model.grid.s[ix - 2];
          break;
        }
  }
  r.volume_change = std::abs(volume(S.model, S.w) - v0) / v0;
  for (std::size_t k = 0; k < S.model.cells(); ++k) r.max_dh = std::max(r.max_dh, std::abs(S.w.h()[k] - h0[k]));
  r.rest = at_rest(S);
  return r;
}

}  // namespace

class StaticPile : public ::testing::TestWithParam<std::tuple<std::string, double, double>> {};

// The static balance along s at rest, |tan(zeta) - K dh/ds| <= tan(delta), with K at rest
// anywhere in [K_act, K_pass] as the balance needs (rest.hpp), admits dh/ds in
// [(tan zeta - tan delta) / K_pass, (tan zeta + tan delta) / K_act]. The pile takes the
// geometric mean of the two bounds (its tip cell, half full, feels 15/16 of the gradient
// between its face depths: still inside). After 1 s, both schemes: its volume unchanged to
// 1e-9, every velocity exactly zero, and h unchanged: to the last bit in central-upwind (no
// mass flux between cells at rest), to round-off in NOC (rest.hpp: the staggered averaging's
// exchanges between held cells are given back, a sum of a few terms of 0.05 m each, so some
// ulps of 0.05 m; bound 1e-15 m, 2e-14 relative). A pile 20 % steeper than the balance allows
// (dh/ds 0.8 x the lower bound, its surface closer to the bed's 40 deg) flows.
TEST_P(StaticPile, AdmittedPileStaysAtRestSteeperOneFlows) {
  const auto& [scheme, phi, delta] = GetParam();
  const double ka = earth_pressure_s(deg_to_rad(phi), deg_to_rad(delta), true);
  const double kp = earth_pressure_s(deg_to_rad(phi), deg_to_rad(delta), false);
  const double tz = std::tan(deg_to_rad(40.0)), td = std::tan(deg_to_rad(delta));
  const double lower = (tz - td) / kp, upper = (tz + td) / ka;
  const PileResult held = pile(scheme, phi, delta, std::sqrt(lower * upper));
  std::printf(
      "%s phi/delta %.0f/%.0f: dh/ds in [%.3f, %.3f]; admitted pile: volume change %.3g, max |dh| %.3g m, "
      "peak speed %.3g m/s (first motion at t = %.3g s, s = %.3f m)\n",
      scheme.c_str(), phi, delta, lower, upper, held.volume_change, held.max_dh, held.peak_speed, held.first_motion,
      held.first_s);
  EXPECT_LT(held.volume_change, 1e-9);
  EXPECT_TRUE(held.rest);
  EXPECT_EQ(held.peak_speed, 0.0);
  if (scheme == "central_upwind")
    EXPECT_EQ(held.max_dh, 0.0);
  else
    EXPECT_LT(held.max_dh, 1e-15);
  const PileResult steep = pile(scheme, phi, delta, 0.8 * lower);
  std::printf("%s phi/delta %.0f/%.0f: steeper pile: peak speed %.3g m/s, max |dh| %.3g m\n", scheme.c_str(), phi,
              delta, steep.peak_speed, steep.max_dh);
  EXPECT_GT(steep.peak_speed, 0.01);
  EXPECT_GT(steep.max_dh, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(SchemesAndMaterials, StaticPile,
                         ::testing::Values(std::make_tuple("noc", 35.0, 25.0), std::make_tuple("noc", 45.0, 35.0),
                                           std::make_tuple("central_upwind", 35.0, 25.0),
                                           std::make_tuple("central_upwind", 45.0, 35.0)));

namespace {

// Pouliquen-Forterre on a 27 deg plane, delta1/delta2 21/33 deg, beta 0.136, L 2.6 mm, Gamma
// 0.77 (the defaults): h_stop(27 deg) = 2.90 mm.
test::TestCase pouliquen_plane(const std::string& scheme, double length, long cells) {
  return test::make_case(test::plane_case(length, 27.0, 35.0, 25.0),
                         {"sh.cells_s=" + std::to_string(cells), "sh.cells_y=1", "sh.scheme=" + scheme,
                          "sh.friction=pouliquen", "sh.earth_pressure=isotropic", "sh.dry_depth=1e-6"});
}

const Pouliquen law{std::tan(deg_to_rad(21.0)), std::tan(deg_to_rad(33.0)), 0.136, 0.0026, 0.77};

}  // namespace

class PouliquenLayer : public ::testing::TestWithParam<std::string> {};

// A layer of 30 mm from s = 0.2 to 2.8 m started at the steady speed, Fr = beta h / h_stop -
// Gamma = 0.636 (u = 0.326 m/s): after 1 s its middle (away from the disturbances of its ends,
// which travel at u -+ sqrt(g cos h)) still flows at that Froude number within 1 %; a law off
// by 1 % in mu would have moved it by more (relaxation rate 0.8 /s).
TEST_P(PouliquenLayer, SteadyUniformLayerKeepsItsFroudeNumber) {
  auto t = pouliquen_plane(GetParam(), 3.0, 600);
  Solver S = make_solver(t.c, t.s);
  const double h = 0.03, tz = std::tan(deg_to_rad(27.0)), gc = gravity * std::cos(deg_to_rad(27.0));
  const double fr = law.beta * h / law.h_stop(tz) - law.gamma;
  const double u0 = fr * std::sqrt(gc * h);
  set_state(
      S, [&](double s, double) { return s >= 0.2 && s <= 2.8 ? h : 0.0; }, [&](double, double) { return u0; });
  advance_to(S, 1.0);
  const Model& m = S.model;
  double worst = 0;
  for (std::size_t ix = 2; ix + 2 < m.nx; ++ix) {
    const double s = m.grid.s[ix - 2];
    if (s < 1.6 || s > 2.0) continue;
    const std::size_t k = m.index(ix, 2);
    const double f = S.w.hu()[k] / S.w.h()[k] / std::sqrt(gc * S.w.h()[k]);
    worst = std::max(worst, std::abs(f - fr) / fr);
  }
  std::printf("%s: h_stop %.4f m, Fr expected %.4f, worst relative deviation %.3g\n", GetParam().c_str(),
              law.h_stop(tz), fr, worst);
  EXPECT_LT(worst, 0.01);
}

// A layer of 2 mm < h_stop from the top wall to 0.6 m, then thinning at 0.02 over 0.1 m (the
// pressure gradient of the taper is below mu_s(h) - tan(zeta) >= 0.024): it stays at rest, every
// velocity exactly zero after 1 s, its volume unchanged.
TEST_P(PouliquenLayer, LayerThinnerThanHstopRests) {
  auto t = pouliquen_plane(GetParam(), 1.0, 200);
  Solver S = make_solver(t.c, t.s);
  set_state(S, [](double s, double) { return std::clamp(0.002 - 0.02 * (s - 0.6), 0.0, 0.002); });
  const double v0 = volume(S.model, S.w);
  advance_to(S, 1.0);
  EXPECT_TRUE(at_rest(S));
  EXPECT_NEAR(volume(S.model, S.w), v0, 1e-12 * v0);
}

INSTANTIATE_TEST_SUITE_P(BothSchemes, PouliquenLayer, ::testing::Values("noc", "central_upwind"));
