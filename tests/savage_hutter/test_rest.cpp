// Coulomb friction holds material at rest: a heap flatter than delta never moves, and a flow on
// the run-out stops and stays stopped.
#include <gtest/gtest.h>

#include <cmath>

#include "core/chute.hpp"
#include "helpers.hpp"
#include "savage_hutter/phases.hpp"

using namespace cf;
using namespace cf::sh;

namespace {

bool all_momentum_zero(const Solver& S) {
  for (std::size_t k = 0; k < S.model.cells(); ++k)
    if (S.w.hu()[k] != 0.0 || S.w.hv()[k] != 0.0) return false;
  return true;
}

}  // namespace

class RestScheme : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

// A cone of height 15 mm with surface slope tan(delta) / 2 on a horizontal bed, 20 x 20 cells:
// the pressure gradient K g |grad h| stays below the friction g tan(delta) (K = 1, or
// K_act = 0.705 where nothing moves), so the friction phase returns |U| = 0 exactly, every step.
TEST_P(RestScheme, HeapFlatterThanDeltaStaysExactlyAtRestFor10000Steps) {
  const auto& [scheme, earth] = GetParam();
  auto t = test::make_case(test::plane_case(0.2, 0.0, 35.0, 25.0, 0.2),
                           {"sh.cells_s=20", "sh.cells_y=20", "sh.scheme=" + scheme, "sh.earth_pressure=" + earth});
  Solver S = make_solver(t.c, t.s);
  const double slope = 0.5 * std::tan(deg_to_rad(25.0));
  set_state(S, [&](double s, double y) { return std::max(0.015 - slope * std::hypot(s - 0.1, y), 0.0); });
  const double v0 = total_volume(S);
  advance_to(S, 1e9, 10000);
  EXPECT_EQ(S.steps, 10000);
  EXPECT_TRUE(all_momentum_zero(S));
  EXPECT_EQ(max_speed(S.model, S.w), 0.0);
  EXPECT_NEAR(total_volume(S), v0, 1e-12 * v0);
}

INSTANTIATE_TEST_SUITE_P(BothSchemes, RestScheme,
                         ::testing::Combine(::testing::Values("noc", "central_upwind"),
                                            ::testing::Values("isotropic", "savage_hutter")));

class RunoutScheme : public ::testing::TestWithParam<std::string> {};

// A heap sliding at 1.5 m/s on a horizontal bed (the run-out), 1D: friction decelerates it
// by g tan(delta) = 4.6 m/s2 and the pressure spreads it until its slopes are below
// tan(delta) / K; then it is at rest (all momentum exactly zero) and stays so; the staggered
// averaging smooths the resting deposit, so its front may creep by a few cells (h only).
// NOC only: with the central-upwind scheme a residual oscillation of ~1 cm/s persists in the
// thin deposit (its numerical diffusion of h keeps re-creating pressure gradients): open
// problem, docs/savage-hutter.md.
// (On the chute itself a film always remains on the 40 deg incline, where tan(zeta) > tan(delta)
// and nothing can stop: docs/savage-hutter.md.)
TEST_P(RunoutScheme, FlowComesToRestOnTheRunoutAndStays) {
  auto t = test::make_case(test::plane_case(1.5, 0.0, 35.0, 25.0),
                           {"sh.cells_s=300", "sh.cells_y=1", "sh.scheme=" + GetParam()});
  Solver S = make_solver(t.c, t.s);
  set_state(
      S, [](double s, double) { return std::max(0.03 * (1.0 - std::pow((s - 0.3) / 0.1, 2)), 0.0); },
      [](double, double) { return 1.5; });
  advance_to(S, 1.5);
  const double front = front_position(S.model, S.w);
  std::printf("%s: front at %.4f m, started at 0.4 m\n", GetParam().c_str(), front);
  EXPECT_GT(front, 0.45);
  EXPECT_TRUE(all_momentum_zero(S));
  advance_to(S, 3.0);
  EXPECT_TRUE(all_momentum_zero(S));
  EXPECT_LE(front_position(S.model, S.w) - front, 0.03);
}

INSTANTIATE_TEST_SUITE_P(Noc, RunoutScheme, ::testing::Values("noc"));
