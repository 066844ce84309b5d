// `chuteflow closure` (docs/closure.md; issue 22, acceptance item 1): on a synthetic compare.nc
// whose DEM basal friction is a known Pouliquen-Forterre law mu(h, Fr) (moving cells) and
// mu_s(h) (cells at rest), the fit recovers the five parameters; closure.toml loads as a case
// fragment; bad input exits 2 naming the file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <variant>

#include "app/full_case.hpp"
#include "closure/run.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "core/netcdf.hpp"
#include "core/netcdf_compare.hpp"
#include "synthetic.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/files.hpp"

namespace cf::closure {
namespace {

namespace fs = std::filesystem;

// The law the synthetic DEM follows: deliberately away from the fit's start (glass beads:
// beta 0.136, Gamma 0.77, L = 0.65 d).
constexpr Law truth{20.0, 32.0, 0.2, 0.004, 0.5};

// compare.nc on an 8 x 48 grid of the default case's incline (upstream of the dam, no solid
// cell), three records. Even rows move: h from 1.1 to 6.1 cm along s and Fr from 0.1 to 3 across
// the records and rows; odd rows rest (u = 0) with mu = mu_s(h). A dilute outlier every 37th
// moving cell (mu + 0.5) tests the robust loss.
// `rest_mu` >= 0: the cells at rest carry this friction instead of mu_s(h) (held by a dam, below
// any static limit).
fs::path write_synthetic(const fs::path& dir, double rest_mu = -1) {
  fs::create_directories(dir);
  const app::FullCase fc = app::load_case("", {});
  const Chute chute = fc.base.chute_geometry();
  const std::size_t ns = 48, ny = 8, nt = 3;
  const sh::Pouliquen p = to_pouliquen(truth);
  std::vector<double> s(ns), y(ny), times{0.0, 0.1, 0.2};
  for (std::size_t i = 0; i < ns; ++i) s[i] = 0.15 + 0.005 * static_cast<double>(i);
  for (std::size_t j = 0; j < ny; ++j) y[j] = -0.02 + 0.005 * static_cast<double>(j);
  const fs::path path = dir / "compare.nc";
  nc::Writer w(path);
  w.dim(compare_nc::dim_time, 0);
  w.dim(compare_nc::dim_y, ny);
  w.dim(compare_nc::dim_s, ns);
  w.standard_attributes(fc.base, "synthetic compare.nc");
  const int tid = w.var(nc::VarSpec(compare_nc::time)), sid = w.var(nc::VarSpec(grid_nc::s)),
            yid = w.var(nc::VarSpec(grid_nc::y));
  const char* names[] = {"h_dem", "u_dem", "v_dem", "froude_dem", "mu_eff_dem", "alpha_dem", "pressure_ratio_dem"};
  std::vector<int> ids;
  for (const char* n : names)
    for (const nc::Var& v : compare_nc::fields)
      if (v.name == n) ids.push_back(w.var(nc::VarSpec(v, {}, true, true)));
  w.end_define();
  w.put(sid, s.data());
  w.put(yid, y.data());
  long moving = 0;
  for (std::size_t k = 0; k < nt; ++k) {
    w.put(tid, {k}, {1}, &times[k]);
    std::vector<float> f[7];
    for (auto& x : f) x.assign(ny * ns, 0.0f);
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < ns; ++i) {
        const std::size_t c = j * ns + i;
        const double h = 0.011 + 0.05 * static_cast<double>(i) / static_cast<double>(ns - 1);
        const bool rest = j % 2 == 1;
        const double fr = rest ? 0.0 : 0.3 + 2.7 * static_cast<double>((k * ny + j) % 7) / 6.0;
        const double u = fr * std::sqrt(gravity * std::cos(chute.zeta(s[i])) * h);
        double mu = rest ? (rest_mu >= 0 ? rest_mu : p.static_limit(h)) : law_mu(p, {h, fr, 0, 1, true});
        if (!rest && ++moving % 37 == 0) mu += 0.5;
        const double vals[7] = {h, u, 0.0, fr, mu, 1.0, 1.0};
        for (int q = 0; q < 7; ++q) f[q][c] = static_cast<float>(vals[q]);
      }
    for (int q = 0; q < 7; ++q) w.put(ids[static_cast<std::size_t>(q)], {k, 0, 0}, {1, ny, ns}, f[q].data());
  }
  w.commit();
  return path;
}

TEST(Closure, RecoversTheFiveParametersOfAKnownLaw) {
  const test::TempDir dir("closure_fit");
  write_synthetic(dir);
  RunOptions o;
  o.log = Log::detect(Verbosity::quiet);
  const Result r = run(dir, o);
  // 2 %: the tolerance. The data are exact but for the outliers (1 in 37 moving
  // cells), which the Cauchy loss must discount; least squares misses by more than 2 %.
  const Law& l = r.fit.law;
  EXPECT_NEAR(l.delta1_deg, truth.delta1_deg, 0.02 * truth.delta1_deg);
  EXPECT_NEAR(l.delta2_deg, truth.delta2_deg, 0.02 * truth.delta2_deg);
  EXPECT_NEAR(l.beta, truth.beta, 0.02 * truth.beta);
  EXPECT_NEAR(l.L, truth.L, 0.02 * truth.L);
  EXPECT_NEAR(l.gamma, truth.gamma, 0.02 * truth.gamma);
  EXPECT_GT(r.fit.resting, 0);
  EXPECT_LT(r.fit.rms_law, r.fit.rms_constant);
  // Only records after the release are sampled (t > 0): two of three.
  EXPECT_EQ(r.fit.moving + r.fit.resting, 2 * 8 * 48);

  // closure.toml is a case fragment: merged over the default case, the SH settings read it.
  const auto overrides = app::fragment_overrides((dir / "closure.toml").string());
  const app::FullCase fc = app::load_case("", overrides);
  ASSERT_TRUE(std::holds_alternative<sh::Pouliquen>(fc.sh.friction));
  const auto& law = std::get<sh::Pouliquen>(fc.sh.friction);
  EXPECT_NEAR(law.beta, truth.beta, 0.02 * truth.beta);
  EXPECT_NEAR(law.L, truth.L, 0.02 * truth.L);
  EXPECT_TRUE(fs::is_regular_file(dir / "closure.nc"));
  const auto check = test::run_cli("check --with " + (dir / "closure.toml").string());
  EXPECT_EQ(check.code, 0) << check.out;
}

TEST(Closure, LeastSquaresAloneIsPulledByTheOutliers) {
  // The same samples without the robust pass: the outliers (mu + 0.5) bias tan(delta2)-ish
  // parameters well beyond 2 %, so the test above does exercise the Cauchy loss.
  const test::TempDir dir("closure_ls");
  const Measurement m = measure(write_synthetic(dir));
  FitOptions lsq;
  lsq.min_scale = 1e3;  // a Cauchy scale this large is least squares
  const FitResult f = fit_law(m.samples, starting_law(m.samples, m.mean_diameter), lsq);
  const Law& l = f.law;
  const double worst =
      std::max({std::abs(l.delta1_deg / truth.delta1_deg - 1), std::abs(l.delta2_deg / truth.delta2_deg - 1),
                std::abs(l.beta / truth.beta - 1), std::abs(l.L / truth.L - 1), std::abs(l.gamma / truth.gamma - 1)});
  EXPECT_GT(worst, 0.02);
}

TEST(Closure, CellsAtRestBelowAnyStaticLimitHoldBetaAndEndTheJointSearchEarly) {
  // Cells at rest with mu = 0.1 < tan(delta1) reach no static limit: the joint fit sends L to 0.
  // It must end at its first iterate below 0.1 mean diameters (not run on towards 1e-30 m, as an
  // unbounded search does), hold beta at the case's 0.136 and fit the moving cells, whose law
  // sees beta / L only: that ratio, delta1, delta2 and Gamma of the truth within the 2 % of the
  // test above.
  const test::TempDir dir("closure_held");
  write_synthetic(dir, 0.1);
  RunOptions o;
  o.log = Log::detect(Verbosity::quiet);
  const Result r = run(dir, o);
  ASSERT_TRUE(r.beta_fixed);
  const double bound = min_L_diameters * r.measured.mean_diameter;
  EXPECT_LT(r.L_joint, bound);
  EXPECT_GT(r.L_joint, 1e-6 * bound) << "the joint search went on below the bound";
  const Law& l = r.fit.law;
  EXPECT_DOUBLE_EQ(l.beta, 0.136);
  EXPECT_NEAR(l.beta / l.L, truth.beta / truth.L, 0.02 * truth.beta / truth.L);
  EXPECT_NEAR(l.delta1_deg, truth.delta1_deg, 0.02 * truth.delta1_deg);
  EXPECT_NEAR(l.delta2_deg, truth.delta2_deg, 0.02 * truth.delta2_deg);
  EXPECT_NEAR(l.gamma, truth.gamma, 0.02 * truth.gamma);
}

TEST(Closure, BadInputExitsTwoNamingTheFile) {
  const test::TempDir dir("closure_bad");
  auto r = test::run_cli("closure " + dir.string());
  EXPECT_EQ(r.code, exit_bad_input) << r.out;
  EXPECT_NE(r.out.find((dir / "compare.nc").string()), std::string::npos) << r.out;
  r = test::run_cli("closure " + (dir / "nowhere").string());
  EXPECT_EQ(r.code, exit_bad_input) << r.out;
  EXPECT_NE(r.out.find("no such directory"), std::string::npos) << r.out;  // a missing one is said so
  std::ofstream(dir / "compare.nc") << "not netCDF";
  r = test::run_cli("closure " + dir.string());
  EXPECT_EQ(r.code, exit_bad_input) << r.out;
  EXPECT_NE(r.out.find("compare.nc"), std::string::npos) << r.out;
  std::ofstream(dir / "frag.toml") << "friction = \"pouliquen\"\n";
  r = test::run_cli("check --with " + (dir / "frag.toml").string());
  EXPECT_EQ(r.code, exit_bad_input) << r.out;
  EXPECT_NE(r.out.find("frag.toml"), std::string::npos) << r.out;
  EXPECT_EQ(test::run_cli("closure --help").code, 0);
}

}  // namespace
}  // namespace cf::closure
