// Coarse-graining on synthetic particle sets with known answers (issue: comparison,
// acceptance items 1-5; docs/physics.md §4).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "compare/coarse_grain.hpp"
#include "compare/fields.hpp"
#include "synthetic.hpp"

namespace cf::compare {
namespace {

using Result = test::CoarseFields;
using test::coarse_grain;

Chute plane_chute(double deg) {
  ChuteParams cp;
  cp.shape = ChuteShape::plane;
  cp.inclination_deg = deg;
  cp.upper_length = 0.2;
  cp.width = 0.1;
  return Chute(cp, {}, {});
}

// Cells whose centre is at least `margin` inside the block.
template <class F>
void for_interior(const Grid& g, const test::Block& b, double margin, F&& f) {
  for (std::size_t j = 0; j < g.ny(); ++j)
    for (std::size_t i = 0; i < g.ns(); ++i)
      if (g.s[i] > b.s0 + margin && g.s[i] < b.s1 - margin && g.y[j] > b.y0 + margin && g.y[j] < b.y1 - margin)
        f(j * g.ns() + i);
}

TEST(CoarseGrain, UniformBlockAtRestHasItsDepthForEveryWidth) {
  // 5 mm cells; a lattice block of 2.5 mm particles (solid fraction pi/6) 8 layers thick,
  // shifted off the grid's symmetry. h = H phi / nu_b.
  const Grid g = make_grid(0.2, 0.1, 40, 20);
  const Chute chute = plane_chute(30.0);
  const double d = 0.0025;
  test::Block b{0.0503, 0.1503, -0.0292, 0.0308, d, d, 8, d};
  const Particles p = test::make_block(chute, b);
  const double expected = 8 * d * test::block_solid_fraction(b) / 0.6;
  for (Kernel kind : {Kernel::gaussian, Kernel::lucy}) {
    for (double width : {0.5 * d, d, 2.0 * d}) {
      Settings s;
      s.kernel = kind;
      s.width = width;
      const Result r = coarse_grain(g, chute, p, s);
      int cells = 0;
      // "Away from the edges": further than the kernel's cutoff plus a cell.
      for_interior(g, b, kernel_cutoff({kind, width}) + g.ds, [&](std::size_t c) {
        ++cells;
        EXPECT_NEAR(r.f.h[c] / expected, 1.0, 0.01) << "width " << width << " cell " << c;  // the 1 %
      });
      EXPECT_GT(cells, 10);
    }
  }
}

TEST(CoarseGrain, IntegratedMassIsTheParticlesMassWhateverTheWidth) {
  // Random particles all over the grid, up to the side walls: the per-particle normalisation
  // makes sum m_A ds dy the particle mass to rounding (1e-10 is ~1e6 ulp of the sum).
  const Grid g = make_grid(0.2, 0.1, 40, 20);
  const Chute chute = plane_chute(30.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> us(0.0, 0.2), uy(-0.05, 0.05), un(0.0, 0.03), ud(0.004, 0.006);
  Particles p;
  p.resize(500);
  double total = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.s[i] = us(rng);
    p.y[i] = uy(rng);
    p.n[i] = un(rng);
    p.radius[i] = 0.5 * ud(rng);
    p.mass[i] = 2900.0 * 4.0 / 3.0 * M_PI * std::pow(p.radius[i], 3);
    p.u[i] = 1.0;
    total += p.mass[i];
  }
  for (Kernel kind : {Kernel::gaussian, Kernel::lucy})
    for (double width : {0.0005, 0.0025, 0.005, 0.01, 0.02}) {
      Settings s;
      s.kernel = kind;
      s.width = width;
      const Result r = coarse_grain(g, chute, p, s);
      double m = 0, layered = 0;
      for (double x : r.cs.mass) m += x;
      for (double x : r.ls.mass) layered += x;
      EXPECT_NEAR(m * g.ds * g.dy / total, 1.0, 1e-10) << width;
      EXPECT_NEAR(layered * g.ds * g.dy / total, 1.0, 1e-10) << width;  // the profile holds all the mass
    }
}

double block_alpha(const std::function<double(double)>& profile, long layers) {
  // A thick block of small particles: 40 layers of 0.5 mm particles, 20 mm deep, on 2.5 mm
  // in-plane spacing; the profile is of the particle centres over [0, H].
  const Grid g = make_grid(0.1, 0.05, 20, 10);
  const Chute chute = plane_chute(30.0);
  test::Block b{0.025, 0.075, -0.0125, 0.0125, 0.0025, 0.0005, 40, 0.0005};
  b.profile = profile;
  Settings s;
  s.layers = layers;
  s.wet_depth = 1e-4;  // the dilute lattice is 0.7 mm mass-equivalent deep
  const Result r = coarse_grain(g, chute, test::make_block(chute, b), s);
  const std::size_t c = 5 * g.ns() + 10;  // the block's centre
  return r.f.alpha[c];
}

TEST(CoarseGrain, ShapeFactorOfPlugLinearAndBagnoldProfiles) {
  const double H = 0.02;
  for (long layers : {10L, 20L, 40L}) {
    EXPECT_NEAR(block_alpha([](double) { return 1.5; }, layers), 1.0, 1e-12);
    // 2 %: the tolerance; the layer binning of a linear profile alone gives
    // 4/3 - 1/(3 N^2) with N filled layers (0.4 % for 8 of 10 layers).
    EXPECT_NEAR(block_alpha([&](double n) { return 2.0 * n / H; }, layers), 4.0 / 3.0, 0.02 * 4.0 / 3.0) << layers;
    const auto bagnold = [&](double n) { return 1.0 - std::pow(1.0 - std::min(n / H, 1.0), 1.5); };
    EXPECT_NEAR(block_alpha(bagnold, layers), 5.0 / 4.0, 0.02 * 5.0 / 4.0) << layers;
  }
}

TEST(CoarseGrain, HydrostaticColumnHasPressureRatioOneAndMuEffTanZeta) {
  const Grid g = make_grid(0.2, 0.1, 40, 20);
  const double zeta = 25.0;
  const Chute chute = plane_chute(zeta);
  const double d = 0.0025;
  test::Block b{0.05, 0.15, -0.03, 0.03, d, d, 8, d};
  b.hydrostatic = true;
  Settings s;
  const Result r = coarse_grain(g, chute, test::make_block(chute, b), s);
  int cells = 0;
  for_interior(g, b, kernel_cutoff({s.kernel, s.width}) + g.ds, [&](std::size_t c) {
    ++cells;
    EXPECT_NEAR(r.f.pressure_ratio[c], 1.0, 0.01);  // the 1 %
    EXPECT_NEAR(r.f.mu_eff[c], std::tan(deg_to_rad(zeta)), 0.01 * std::tan(deg_to_rad(zeta)));
    EXPECT_NEAR(r.f.temperature[c], 0.0, 1e-12);  // at rest
  });
  EXPECT_GT(cells, 10);
}

// sort_by_cell only reorders: the same particles (each once), in cell order (s-cell slowest,
// then y-cell, those off the grid last), and the column sums of the sorted set equal those of the
// unsorted one to round-off (a sum of the same terms in another order: 1e-12 relative).
TEST(CoarseGrain, SortingByCellKeepsTheParticlesAndTheSums) {
  const Grid g = make_grid(0.2, 0.1, 40, 20);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> us(-0.01, 0.21), uy(-0.06, 0.06), un(0.0, 0.01), uv(-1.0, 1.0);
  Particles p;
  p.resize(500);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.s[i] = us(rng), p.y[i] = uy(rng), p.n[i] = un(rng);
    p.u[i] = uv(rng), p.v[i] = uv(rng), p.w[i] = uv(rng);
    p.mass[i] = 1e-4 * (1.0 + static_cast<double>(i)), p.radius[i] = 0.002;  // mass: the particle's label
  }
  Particles q = p;
  sort_by_cell(g, q);
  std::vector<double> before(p.mass), after(q.mass);
  std::sort(before.begin(), before.end());
  std::sort(after.begin(), after.end());
  EXPECT_EQ(before, after);
  auto key = [&](std::size_t i) {
    const double fs = std::floor(q.s[i] / g.ds), fy = std::floor((q.y[i] + 0.05) / g.dy);
    const bool on = fs >= 0 && fs < 40 && fy >= 0 && fy < 20;
    return on ? fs * 20 + fy : 1e9;
  };
  for (std::size_t i = 1; i < q.size(); ++i) EXPECT_LE(key(i - 1), key(i)) << i;
  for (std::size_t i = 0; i < q.size(); ++i) {  // each particle's fields moved together
    const auto k = static_cast<std::size_t>(std::lround(q.mass[i] / 1e-4 - 1.0));
    EXPECT_EQ(q.s[i], p.s[k]);
    EXPECT_EQ(q.w[i], p.w[k]);
  }
  Weights wp, wq;
  ColumnSums cp, cq;
  kernel_weights(g, {Kernel::gaussian, 0.005}, p, wp);
  column_sums(g, p, wp, cp);
  kernel_weights(g, {Kernel::gaussian, 0.005}, q, wq);
  column_sums(g, q, wq, cq);
  double scale = 0;
  for (double m : cp.mass) scale = std::max(scale, m);
  ASSERT_GT(scale, 0.0);
  for (std::size_t c = 0; c < cp.mass.size(); ++c) {
    EXPECT_NEAR(cq.mass[c], cp.mass[c], 1e-12 * scale) << c;
    EXPECT_NEAR(cq.mom_s[c], cp.mom_s[c], 1e-12 * scale) << c;
  }
}

}  // namespace
}  // namespace cf::compare
