// The chute frame on the curved transition, the Froude number (P10) on the incline and the
// run-out, and the small pure functions (issue: comparison, acceptance items 4-5).
#include <gtest/gtest.h>

#include <cmath>

#include "compare/coarse_grain.hpp"
#include "compare/fields.hpp"
#include "compare/inputs.hpp"
#include "core/error.hpp"
#include "synthetic.hpp"

namespace cf::compare {
namespace {

using Fields = test::CoarseFields;

Fields coarse_grain_lab(const Grid& g, const Chute& chute, const Particles& block, const Settings& s) {
  // Through the lab frame and back, as the DEM's output is read.
  const test::LabParticles lab = test::to_lab(chute, block);
  Particles p;
  p.resize(lab.x.size());
  to_chute_frame(chute, lab.x, lab.y, lab.z, lab.u, lab.v, lab.w, p);
  p.mass = lab.mass;
  for (std::size_t i = 0; i < p.size(); ++i) p.radius[i] = 0.5 * lab.diameter[i];
  return test::coarse_grain(g, chute, p, s);
}

Chute profile_chute() { return Chute(ChuteParams{}, {}, {}); }  // 40 degrees, Table 1

Grid chute_grid(const Chute& ch) {
  return make_grid(ch.length(), 0.2, static_cast<std::size_t>(ch.length() / 0.005), 40);
}

TEST(Frame, BlockMovingAlongTheCurvedTransitionHasNoNormalVelocity) {
  const Chute chute = profile_chute();
  const Grid g = chute_grid(chute);
  const double d = 0.0025, U = 2.0;
  // Over the whole arc (s in [l1, l1 + l2]), 6 particle layers, speed U along the surface at
  // each particle's own s.
  test::Block b{
      chute.upper_length() - 0.02, chute.upper_length() + chute.transition_length() + 0.02, -0.04, 0.04, d, d, 6, d};
  b.profile = [&](double) { return U; };
  Settings s;
  const Fields r = coarse_grain_lab(g, chute, test::make_block(chute, b), s);
  int cells = 0;
  for (std::size_t i = 0; i < g.ns(); ++i) {
    if (!(chute.kappa(g.s[i]) > 0.0)) continue;  // on the arc
    const std::size_t c = (g.ny() / 2) * g.ns() + i;
    ++cells;
    EXPECT_NEAR(r.f.u[c], U, 0.01 * U) << "s = " << g.s[i];    // the 1 %
    EXPECT_NEAR(r.f.w[c], 0.0, 1e-9 * U) << "s = " << g.s[i];  // exact frame: rounding only
    EXPECT_NEAR(r.f.alpha[c], 1.0, 1e-9);
  }
  EXPECT_GT(cells, 20);
}

TEST(Froude, KnownDepthAndSpeedOnTheInclineAndTheRunout) {
  const Chute chute = profile_chute();
  const Grid g = chute_grid(chute);
  const double d = 0.0025, U = 1.5;
  Settings s;
  for (double s0 : {0.4, chute.upper_length() + chute.transition_length() + 0.2}) {
    test::Block b{s0, s0 + 0.1, -0.04, 0.04, d, d, 8, d};
    b.profile = [&](double) { return U; };
    const Fields r = coarse_grain_lab(g, chute, test::make_block(chute, b), s);
    const double h = 8 * d * test::block_solid_fraction(b) / 0.6, zeta = chute.zeta(s0 + 0.05);
    const double expected = U / std::sqrt(gravity * std::cos(zeta) * h);  // paper (P10)
    const std::size_t c = (g.ny() / 2) * g.ns() + static_cast<std::size_t>((s0 + 0.05) / g.ds);
    EXPECT_NEAR(r.f.froude[c], expected, 0.01 * expected) << "s0 = " << s0;
    EXPECT_NEAR(r.f.froude_surface[c], expected, 0.01 * expected) << "s0 = " << s0;  // plug: surface = mean
    EXPECT_NEAR(r.f.u_surface[c], U, 1e-6);
  }
  EXPECT_NEAR(froude(2.0, 0.01, 0.0), 2.0 / std::sqrt(gravity * 0.01), 1e-12);
  EXPECT_TRUE(std::isnan(froude(1.0, 0.0, 0.3)));
}

TEST(Columns, FreeSurfaceFromTheDensityProfile) {
  // Solid fraction 0.6 in the lowest 8 of 10 layers: the surface at the top of layer 8.
  std::vector<double> m(10, 0.0);
  const double dn = 0.001, rho = 2900.0;
  for (int k = 0; k < 8; ++k) m[k] = 0.6 * rho * dn;
  FreeSurface fs = free_surface(m, dn, rho, 0.3);
  EXPECT_NEAR(fs.h, 8 * dn, 1e-12);
  EXPECT_EQ(fs.layer, 7);
  // Full column: the top of the range.
  std::fill(m.begin(), m.end(), 0.6 * rho * dn);
  EXPECT_NEAR(free_surface(m, dn, rho, 0.3).h, 10 * dn, 1e-12);
  // Too dilute everywhere: no surface.
  std::fill(m.begin(), m.end(), 0.1 * rho * dn);
  EXPECT_EQ(free_surface(m, dn, rho, 0.3).layer, -1);
}

TEST(Columns, GranularTemperatureOfTwoCounterMovingParticlesInOneLayer) {
  // Velocities +-c along y in one layer: variance c^2 in one of three components -> T = c^2 / 3.
  const double c = 0.3;
  const std::vector<double> M{2.0}, Ps{2.0}, Py{0.0}, Pn{0.0}, E{2.0 * (1.0 + c * c)};
  EXPECT_NEAR(granular_temperature(M, Ps, Py, Pn, E), c * c / 3.0, 1e-12);
}

TEST(Breakdown, BitsAndThresholds) {
  Settings s;
  EXPECT_EQ(breakdown_bits(1.0, 1.0, 0.0, 0.01, 0.0, s), 0);
  EXPECT_EQ(breakdown_bits(4.0 / 3.0, 1.0, 0.0, 0.01, 0.0, s), bit_shape_factor);
  EXPECT_EQ(breakdown_bits(1.0, 1.5, 0.0, 0.01, 0.0, s), bit_pressure);
  EXPECT_EQ(breakdown_bits(1.0, 1.0, 0.006, 0.01, 0.0, s), bit_depth);
  EXPECT_EQ(breakdown_bits(1.0, 1.0, 0.0, 0.01, 0.2, s), bit_normal_velocity);
  const double nan = std::nan("");
  EXPECT_EQ(breakdown_bits(nan, nan, 0.0, 0.01, nan, s), 0);  // undefined indicators set nothing
}

TEST(Times, BracketAndMatch) {
  const std::vector<double> t{0.0, 0.1, 0.3};
  const Bracket b = bracket(t, 0.2);
  EXPECT_EQ(b.k, 1u);
  EXPECT_NEAR(b.w, 0.5, 1e-12);
  EXPECT_NEAR(interpolate(std::vector<double>{1.0, 2.0, 4.0}, b), 3.0, 1e-12);
  const std::vector<double> dem{0.0, 0.1, 0.2, 0.3, 0.4};
  const TimeMatch m = match_times(dem, t, "dem", "sh");
  EXPECT_EQ(m.dem_records.size(), 4u);
  EXPECT_FALSE(m.exact);
  EXPECT_TRUE(match_times(std::vector<double>{0.1, 0.3}, t, "dem", "sh").exact);
  EXPECT_THROW(match_times(std::vector<double>{0.5, 0.6}, t, "dem", "sh"), InputError);
  // DEM records fall on the step nearest each output time: 4.5e-6 s off is the same time
  // for a DEM step of 3.16e-5 s (tolerance half a step), not for the default 1e-6 s.
  const std::vector<double> off{0.1000045, 0.3000045};
  EXPECT_FALSE(match_times(off, t, "dem", "sh").exact);
  const TimeMatch snapped = match_times(off, t, "dem", "sh", 0.5 * 3.16e-5);
  EXPECT_TRUE(snapped.exact);
  EXPECT_EQ(snapped.times, (std::vector<double>{0.1, 0.3}));  // compare.nc carries sh.nc's times
}

// A run that ended at rest (output.stop_at_rest) is held at its last record beyond its end:
// the DEM at rest at 0.2 s against an SH to 0.4 s gives the SH's times 0.3 and 0.4 with the
// DEM's last record; the SH at rest at 0.2 s keeps the DEM records to 0.4 s.
TEST(TimeMatch, ARunAtRestIsHeldAtItsLastRecord) {
  const std::vector<double> to02{0.0, 0.1, 0.2}, to04{0.0, 0.1, 0.2, 0.3, 0.4};
  const TimeMatch dem_held = match_times(to02, to04, "dem", "sh", 1e-6, true, false);
  EXPECT_EQ(dem_held.times, to04);
  EXPECT_EQ(dem_held.dem_records, (std::vector<std::size_t>{0, 1, 2, 2, 2}));
  EXPECT_TRUE(dem_held.exact);
  const TimeMatch sh_held = match_times(to04, to02, "dem", "sh", 1e-6, false, true);
  EXPECT_EQ(sh_held.times, to04);
  EXPECT_EQ(sh_held.dem_records, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  EXPECT_TRUE(sh_held.exact);
  // Neither at rest: the common range only.
  EXPECT_EQ(match_times(to02, to04, "dem", "sh").times, to02);
  EXPECT_EQ(match_times(to04, to02, "dem", "sh").times, to02);
}

TEST(Runout, NinetyNinthPercentileOfTheParticlesAtRest) {
  // 200 particles at rest at s = 0.01, 0.02, ..., 2.00 m (0.1 kg each), one moving stray at
  // 3 m: nearest rank ceil(0.99 * 200) = 198 -> s = 1.98 m; the farthest (2.00 m) and the
  // moving one do not count. Released 25 kg, 20.1 kg on the chute: 4.9 kg left it.
  Particles p;
  p.resize(201);
  for (std::size_t q = 0; q < 201; ++q) {
    p.s[q] = q < 200 ? 0.01 * static_cast<double>(q + 1) : 3.0;
    p.u[q] = q < 200 ? 0.01 : 1.0;
    p.v[q] = p.w[q] = 0.0;
    p.mass[q] = 0.1;
  }
  DepositMetrics m{};
  dem_runout(p, 25.0, 0.05, m);
  EXPECT_NEAR(m.runout_dem_p99, 1.98, 1e-12);
  EXPECT_EQ(m.dem_particles_at_rest, 200.0);
  EXPECT_NEAR(m.mass_left_chute_dem, 4.9, 1e-9);
  dem_runout(p, 25.0, 0.005, m);  // nothing slower than 5 mm/s: no run-out yet
  EXPECT_TRUE(std::isnan(m.runout_dem_p99));
  EXPECT_EQ(m.dem_particles_at_rest, 0.0);
}

}  // namespace
}  // namespace cf::compare
