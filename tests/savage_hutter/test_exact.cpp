// Exact solutions: the Coulomb dam break on an incline (Mangeney et al. 2000) with its
// convergence under refinement, and the parabolic cap (Savage & Hutter 1989), for both schemes.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "core/chute.hpp"
#include "helpers.hpp"
#include "savage_hutter/exact.hpp"
#include "savage_hutter/solver.hpp"

using namespace cf;
using namespace cf::sh;

namespace {

// Incline 30 deg, delta 25 deg (m = 0.944 m/s2), h0 = 5 cm (c0 = 0.652 m/s): at t = 1 s the
// wave spans x_A = x0 - 0.18 m to x_B = x0 + 1.77 m. The reservoir [1.0, x0] m is long enough
// that its rear rarefaction (head at 2.12 m at t = 1 s) stays upstream of x_A = 2.62 m.
const exact::DamBreak dam_break{0.05, 2.8, deg_to_rad(30.0), deg_to_rad(25.0), 1.0};

double dam_break_run(const std::string& scheme, const std::string& limiter, long cells) {
  auto t = test::make_case(test::plane_case(5.0, 30.0, 35.0, 25.0),
                           {"sh.cells_s=" + std::to_string(cells), "sh.cells_y=1", "sh.earth_pressure=isotropic",
                            "sh.scheme=" + scheme, "sh.limiter=" + limiter, "sh.dry_depth=1e-6"});
  Solver S = make_solver(t.c, t.s);
  set_state(
      S, [](double s, double) { return s >= 1.0 && s <= dam_break.x0 ? dam_break.h0 : 0.0; },
      [](double, double) { return 0.0; });
  advance_to(S, 1.0);
  // L1 error over [x_A - 0.1, x_B + 0.1], relative to h0 and the wave's length x_B - x_A.
  const double xa = dam_break.x_A(1.0), xb = dam_break.x_B(1.0);
  double err = 0;
  const Model& m = S.model;
  for (std::size_t i = 0; i < m.grid.ns(); ++i) {
    const double s = m.grid.s[i];
    if (s < xa - 0.1 || s > xb + 0.1) continue;
    err += std::abs(S.w.h()[m.index(i + 2, 2)] - dam_break.at(s, 1.0).h) * m.grid.ds;
  }
  return err / (dam_break.h0 * (xb - xa));
}

// Each run once (the convergence test reuses the default-resolution runs).
double dam_break_error(const std::string& scheme, const std::string& limiter, long cells) {
  static std::map<std::string, double> done;
  const std::string key = scheme + "/" + limiter + "/" + std::to_string(cells);
  auto it = done.find(key);
  if (it == done.end()) it = done.emplace(key, dam_break_run(scheme, limiter, cells)).first;
  return it->second;
}

}  // namespace

TEST(DamBreak, ExactSolutionIsContinuousAtItsEnds) {
  const double t = 0.7;
  EXPECT_NEAR(dam_break.at(dam_break.x_A(t) + 1e-12, t).h, dam_break.h0, 1e-9);
  EXPECT_NEAR(dam_break.at(dam_break.x_A(t) + 1e-12, t).u, dam_break.m() * t, 1e-9);
  EXPECT_NEAR(dam_break.at(dam_break.x_B(t) - 1e-9, t).h, 0.0, 1e-12);
}

class DamBreakScheme : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

// At the default resolution (5 mm cells, 1000 cells): L1 error below 2 % of h0.
TEST_P(DamBreakScheme, L1ErrorBelowTwoPercentAtTheDefaultResolution) {
  const auto& [scheme, limiter] = GetParam();
  const double e = dam_break_error(scheme, limiter, 1000);
  RecordProperty("l1_error", std::to_string(e));
  std::printf("dam break %s/%s: L1 error %.4g of h0\n", scheme.c_str(), limiter.c_str(), e);
  EXPECT_LT(e, 0.02);
}

INSTANTIATE_TEST_SUITE_P(AllSchemesAndLimiters, DamBreakScheme,
                         ::testing::Combine(::testing::Values("noc", "central_upwind"),
                                            ::testing::Values("minmod", "superbee", "woodward", "vanleer")));

class DamBreakConvergence : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

// Observed order log2(e(N) / e(2N)) over 250, 500, 1000 cells: at least 0.8 (the solution has a
// kink at x_A and a front where h vanishes, so first order in L1 is what a TVD scheme reaches).
TEST_P(DamBreakConvergence, ObservedOrderAtLeastPointEight) {
  const auto& [scheme, limiter] = GetParam();
  const double e1 = dam_break_error(scheme, limiter, 250), e2 = dam_break_error(scheme, limiter, 500),
               e3 = dam_break_error(scheme, limiter, 1000);
  const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
  std::printf("dam break %s/%s: L1 errors %.4g %.4g %.4g, orders %.3f %.3f\n", scheme.c_str(), limiter.c_str(), e1, e2,
              e3, p1, p2);
  EXPECT_GE(p1, 0.8);
  EXPECT_GE(p2, 0.8);
}

INSTANTIATE_TEST_SUITE_P(MinmodAndSuperbee, DamBreakConvergence,
                         ::testing::Combine(::testing::Values("noc", "central_upwind"),
                                            ::testing::Values("minmod", "superbee")));

// ---------------------------------------------------------------- parabolic cap

TEST(ParabolicCap, CvodeSpreadSatisfiesTheFirstIntegral) {
  // G'^2 = 4 beta (1 - 1/G) is the energy integral of G'' = 2 beta / G^2, G(0) = 1, G'(0) = 0.
  const double beta = 3.0;
  const auto g = exact::cap_spread(beta, {0.0, 0.1, 0.5, 1.0});
  EXPECT_EQ(g[0].G, 1.0);
  for (std::size_t i = 1; i < g.size(); ++i) {
    EXPECT_GT(g[i].G, g[i - 1].G);
    EXPECT_NEAR(g[i].dG * g[i].dG, 4.0 * beta * (1.0 - 1.0 / g[i].G), 1e-8);
  }
  EXPECT_NEAR(g[1].G, 1.0 + beta * 0.01, 2.0 * beta * beta * 1e-4);  // G = 1 + beta t^2 - beta^2 t^4 / 3 + ...
}

class ParabolicCapScheme : public ::testing::TestWithParam<std::string> {};

// Plane at 40 deg, delta = 20 deg, K = 1 (isotropic), H0 = 4 cm, L0 = 20 cm: the whole cap
// moves downslope (tan zeta - tan delta = 0.475 > 2 K H0 / L0 = 0.4). h within 3 % (L1,
// relative to the exact cap's volume) at t = 0.2, 0.4, 0.6 s, on 5 mm cells. (With the
// Savage-Hutter K the numerical rear margin compresses slightly, switches to K_pass there and
// departs from the similarity solution, which assumes K_act everywhere: docs/savage-hutter.md.)
TEST_P(ParabolicCapScheme, DepthWithinThreePercentAtThreeTimes) {
  auto t = test::make_case(test::plane_case(2.0, 40.0, 35.0, 20.0),
                           {"sh.cells_s=400", "sh.cells_y=1", "sh.scheme=" + GetParam(), "sh.dry_depth=1e-6",
                            "sh.earth_pressure=isotropic"});
  const exact::ParabolicCap cap{0.04, 0.2, 0.4, deg_to_rad(40.0), deg_to_rad(20.0), 1.0};
  Solver S = make_solver(t.c, t.s);
  set_state(
      S, [&](double s, double) { return cap.at(s, 0.0, 1.0, 0.0).h; }, [](double, double) { return 0.0; });
  const std::vector<double> times = {0.2, 0.4, 0.6};
  const auto spread = exact::cap_spread(cap.beta(), times);
  const Model& m = S.model;
  for (std::size_t k = 0; k < times.size(); ++k) {
    advance_to(S, times[k]);
    double err = 0, norm = 0;
    for (std::size_t i = 0; i < m.grid.ns(); ++i) {
      const double he = cap.at(m.grid.s[i], times[k], spread[k].G, spread[k].dG).h;
      err += std::abs(S.w.h()[m.index(i + 2, 2)] - he);
      norm += he;
    }
    std::printf("parabolic cap %s: t = %.1f s, G = %.4f, L1 error %.4g\n", GetParam().c_str(), times[k], spread[k].G,
                err / norm);
    EXPECT_LT(err / norm, 0.03) << "t = " << times[k];
  }
}

INSTANTIATE_TEST_SUITE_P(BothSchemes, ParabolicCapScheme, ::testing::Values("noc", "central_upwind"));
