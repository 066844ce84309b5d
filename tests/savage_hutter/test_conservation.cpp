// Mass balance, positivity, mirror symmetry, and the two obstacle models on the default case.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/geometry_output.hpp"
#include "helpers.hpp"
#include "savage_hutter/phases.hpp"

using namespace cf;
using namespace cf::sh;

namespace {

test::TestCase default_coarse(const std::vector<std::string>& extra) {
  std::vector<std::string> o = {"sh.cells_s=96", "sh.cells_y=55"};  // 20 mm cells
  o.insert(o.end(), extra.begin(), extra.end());
  return test::make_case(std::string(default_case_text()), o);
}

}  // namespace

TEST(InitialState, TheCapCarriesTheReleasedMass) {
  auto t = default_coarse({});
  Solver S = make_solver(t.c, t.s);
  // mass = density x bulk_solid_fraction x sum(h dA) = released_mass_estimate (kg), to round-off.
  EXPECT_NEAR(mass(S), released_mass_estimate(t.c), 1e-12 * released_mass_estimate(t.c));
  EXPECT_NEAR(mass(S), 3.644, 0.001);  // 18,500 particles of 4-6 mm at 2900 kg/m3 (docs/physics.md §1)
}

class Balance : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

// Through the impact on the dam (0.6 s): sum(h) dA + outflow constant to 1e-12 relative (the
// round-off of ~1e4 cell sums per step), h >= 0 after every step, no mass in the solid cells
// other than the dam's footprint (whose top carries what goes over).
TEST_P(Balance, MassConservedDepthNonNegativeNothingInTheDam) {
  const auto& [scheme, obstacle] = GetParam();
  auto t = default_coarse({"sh.scheme=" + scheme, "sh.obstacle=" + obstacle});
  Solver S = make_solver(t.c, t.s);
  const double v0 = total_volume(S);
  const Model& m = S.model;
  while (S.t < 0.6) {
    step(S, 0.6);
    ASSERT_GE(min_depth(m, S.w), 0.0) << "t = " << S.t;
    for (std::size_t k = 0; k < m.cells(); ++k) {
      ASSERT_TRUE(m.kind[k] != cell_solid || m.b[k] > 0.0 || S.w.h()[k] == 0.0) << "t = " << S.t;
    }
  }
  // Without the traces removed below 1e-18 m (which are accounted, and far below 1e-12):
  std::printf("%s/%s: balance error %.3g, traces removed %.3g (relative)\n", scheme.c_str(), obstacle.c_str(),
              std::abs(volume(m, S.w) + S.outflow - v0) / v0, S.traces / v0);
  EXPECT_NEAR(volume(m, S.w) + S.outflow, v0, 1e-12 * v0);
  EXPECT_NEAR(total_volume(S), v0, 1e-12 * v0);
  EXPECT_LT(S.traces, 1e-13 * v0);
  EXPECT_GT(front_position(m, S.w), t.c.dam.position);  // the flow has reached the dam
}

INSTANTIATE_TEST_SUITE_P(SchemesAndObstacles, Balance,
                         ::testing::Combine(::testing::Values("noc", "central_upwind"),
                                            ::testing::Values("wall", "topography")));

class Outflow : public ::testing::TestWithParam<std::string> {};

// A 1 m plane at 35 deg (delta 20): most of a 5 cm reservoir leaves through the end by 1.5 s;
// the outflow counter closes the balance to 1e-12.
TEST_P(Outflow, OutflowClosesTheBalance) {
  auto t = test::make_case(test::plane_case(1.0, 35.0, 35.0, 20.0),
                           {"sh.cells_s=200", "sh.cells_y=1", "sh.scheme=" + GetParam()});
  Solver S = make_solver(t.c, t.s);
  set_state(S, [](double s, double) { return s > 0.1 && s < 0.4 ? 0.05 : 0.0; });
  const double v0 = total_volume(S);
  advance_to(S, 1.5);
  EXPECT_GT(S.outflow, 0.5 * v0);
  EXPECT_NEAR(volume(S.model, S.w) + S.outflow, v0, 1e-12 * v0);
}

INSTANTIATE_TEST_SUITE_P(BothSchemes, Outflow, ::testing::Values("noc", "central_upwind"));

class Symmetry : public ::testing::TestWithParam<std::string> {};

// The default case is symmetric about y = 0; the solution stays so to round-off (the sums of a
// cell and of its mirror image add the same terms in another order: a few ulps, which the
// limiters' branches do not amplify over 0.5 s).
TEST_P(Symmetry, DefaultCaseMirrorSymmetricInY) {
  auto t = default_coarse({"sh.scheme=" + GetParam()});
  Solver S = make_solver(t.c, t.s);
  advance_to(S, 0.5);
  const Model& m = S.model;
  double worst = 0, hmax = 0;
  for (std::size_t iy = 2; iy + 2 < m.ny; ++iy)
    for (std::size_t ix = 2; ix + 2 < m.nx; ++ix) {
      const std::size_t k = m.index(ix, iy), km = m.index(ix, m.ny - 1 - iy);
      worst = std::max({worst, std::abs(S.w.h()[k] - S.w.h()[km]), std::abs(S.w.hv()[k] + S.w.hv()[km])});
      hmax = std::max(hmax, S.w.h()[k]);
    }
  std::printf("%s: max asymmetry %.3g m of max depth %.3g m\n", GetParam().c_str(), worst, hmax);
  EXPECT_LE(worst, 1e-12 * hmax);
}

INSTANTIATE_TEST_SUITE_P(BothSchemes, Symmetry, ::testing::Values("noc", "central_upwind"));

TEST(Obstacle, TheFootprintIsTheDamMaskAndABedStepOfTheDamsHeight) {
  for (const char* obstacle : {"wall", "topography"}) {  // one treatment, two names
    auto t = default_coarse({std::string("sh.obstacle=") + obstacle});
    const Model m = make_model(t.c, t.s);
    const Chute chute = t.c.chute_geometry();
    long cells = 0;
    for (std::size_t iy = 2; iy + 2 < m.ny; ++iy)
      for (std::size_t ix = 2; ix + 2 < m.nx; ++ix) {
        const std::size_t k = m.index(ix, iy);
        const bool dam = dam_mask_cell(chute, m.grid, m.grid.s[ix - 2], m.grid.y[iy - 2]) == 1;
        EXPECT_EQ(m.kind[k] == cell_solid, dam);
        EXPECT_EQ(m.b[k], dam ? 0.08 : 0.0);  // the step of the dam's true height
        cells += dam;
      }
    EXPECT_GT(cells, 0);
    // Every face of the footprint is in the dam's face list once.
    long faces = 0;
    for (std::size_t k = 0; k < m.cells(); ++k)
      if (m.b[k] > 0.0) faces += (m.b[k - 1] == 0.0) + 1 + (m.b[k - m.nx] == 0.0) + 1;
    EXPECT_EQ(static_cast<long>(m.dam.faces.size()), faces);
  }
}

// The retained region (core's in_retained_region: from the cap's lower edge to the dam face)
// holds only wet material at rest: a film below sh.dry_depth (no velocity, so always "at rest")
// and moving material do not count; the resting heap in the cap is outside the region.
TEST(Retained, OnlyWetMaterialAtRestInTheRegionCounts) {
  auto t = default_coarse({});
  Solver S = make_solver(t.c, t.s);
  const Model& m = S.model;
  const double rest = t.c.output.rest_speed;
  EXPECT_EQ(retained_volume(m, S.w, rest), 0.0);  // the cap at rest at t = 0 is not held back
  std::vector<std::size_t> cells;
  for (std::size_t k = 0; k < m.cells() && cells.size() < 3; ++k)
    if (m.retained[k] && m.kind[k] == cell_fluid && S.w.h()[k] == 0.0) cells.push_back(k);
  ASSERT_EQ(cells.size(), 3u);
  S.w.h()[cells[0]] = 0.5 * m.p.dry_depth;  // a film: not counted
  S.w.h()[cells[1]] = 0.01;                 // 10 mm at rest: counted
  S.w.h()[cells[2]] = 0.01;                 // 10 mm at 1 m/s: not counted
  S.w.hu()[cells[2]] = 0.01;
  EXPECT_DOUBLE_EQ(retained_volume(m, S.w, rest), 0.01 * m.cell_area());
}

// The dead zone in front of the dam (docs/savage-hutter.md, "The dead zone in front of the
// dam"): with the default scheme, central-upwind, the deposit the stream leaves against the
// 80 mm dam stays at rest. Default case on 20 mm cells: at 2, 2.5 and 3 s at least 10 % of the
// release is at rest (|U| < output.rest_speed) in the retained region, and that is at least 60 %
// of what the region holds. Why 10 %: the DEM holds 16.8 % and the experiment 17.5 %; this
// scheme holds 19 – 28 % at these times on 20, 10 and 5 mm cells (16 % on 2.5 mm), while a
// creeping deposit holds 0 – 2.5 % (TVD-NOC, 0 % on these cells).
TEST(DeadZone, TheDefaultSchemeKeepsTheDepositInFrontOfTheDamAtRest) {
  auto t = default_coarse({});
  Solver S = make_solver(t.c, t.s);
  ASSERT_EQ(S.model.p.scheme, Scheme::central_upwind);
  const double v0 = total_volume(S);
  for (const double at : {2.0, 2.5, 3.0}) {
    while (S.t < at) step(S, at);
    const double rest = retained_volume(S.model, S.w, t.c.output.rest_speed);
    const double region = retained_volume(S.model, S.w, std::numeric_limits<double>::infinity());
    std::printf("t = %.1f s: at rest in the retained region %.2f %% of the release, the region %.2f %%\n", S.t,
                100.0 * rest / v0, 100.0 * region / v0);
    EXPECT_GE(rest, 0.10 * v0) << "t = " << S.t;
    EXPECT_GE(rest, 0.60 * region) << "t = " << S.t;
  }
}
