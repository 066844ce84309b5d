// The rolling resistance "epsd" (docs/physics.md §6): a sphere on a plane rests below mu_r and
// rolls at 5/7 g (sin zeta - mu_r cos zeta) above it once the spring has yielded; its history
// survives forced rebuilds and sorts to the bit (and resumes: tests/dem/test_run.cpp); the same
// two-sphere contact in LAMMPS (`pair granular ... rolling sds`) gives the same torque history.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "dem/neighbours.hpp"
#include "helpers.hpp"
#include "tests/support/files.hpp"

namespace cf::dem {
namespace {

using namespace test;

// EPSD on particles and walls with mu_r and eta_r; sliding friction mu; the spin free otherwise.
Model epsd_model(double mu_r, double eta_r, double mu) {
  Model m = linear_model(0.75, mu);
  m.rolling_resistance = RollingResistances::index<EpsdRollingResistance>;
  for (auto* c : {&m.particle, &m.wall}) {
    c->rolling_friction = mu_r;
    c->rolling_damping = eta_r;
    c->shear_damping_ratio = 0.3;
  }
  return m;
}

// tan 10 deg = 0.18 < mu_r = 0.3: the rolling spring holds the torque r m g sin(zeta) of the
// friction at theta = r m g sin(zeta) / k_r = 5e-4 rad (k_r = 2.25 k_n mu_r^2 r^2 at a wall, R* =
// r), so the centre moves r theta + m g sin(zeta) / k_s = 1.6e-6 m and stops (eta_r = 0.3
// damps the rolling oscillation of period 7 ms). Free, it would roll 0.6 m in the second.
TEST(Epsd, ASphereRestsOnATenDegreePlane) {
  const Slide r = incline_run(10.0, epsd_model(0.3, 0.3, 0.8), 0.5, 1.0);
  EXPECT_LT(r.moved, 5e-6);
  EXPECT_LT(std::abs(r.v1), 1e-5);
  EXPECT_LT(std::abs(r.v2), 1e-5);
}

// tan 25 deg = 0.47 > mu_r: once the spring has yielded (within 10 ms) the torque is mu_r r F_n
// and the sphere rolls without slip (mu = 0.8 > the 0.35 that rolling needs) at
// a = 5/7 g (sin zeta - mu_r cos zeta) = 1.056 m/s^2. The 2 % allow for the dashpots' share.
TEST(Epsd, OnTwentyFiveDegreesItRollsAtFiveSeventhsOfTheNetSlope) {
  const double zeta = deg_to_rad(25.0);
  const Slide r = incline_run(25.0, epsd_model(0.3, 0.3, 0.8), 0.1, 0.3);
  const double a = (r.v2 - r.v1) / 0.2, expected = 5.0 / 7.0 * 9.81 * (std::sin(zeta) - 0.3 * std::cos(zeta));
  EXPECT_NEAR(a, expected, 0.02 * expected);
  // Without the resistance: 5/7 g sin(zeta), which the test above would not mistake for it.
  Model free = epsd_model(0.0, 0.0, 0.8);
  const Slide f = incline_run(25.0, free, 0.1, 0.3);
  EXPECT_NEAR((f.v2 - f.v1) / 0.2, 5.0 / 7.0 * 9.81 * std::sin(zeta), 0.02 * 5.0 / 7.0 * 9.81 * std::sin(zeta));
}

// The rolling history of a pack in a cap (60 spheres on a 40 degree plane; a spatial sort every
// 500 steps in both runs) with rebuilds forced every 7th step against the same run without: the
// same trajectory and the same rolling springs, to the bit (a lost or misplaced spring changes
// the torques).
TEST(Epsd, RollingHistorySurvivesForcedRebuildsAndSortsBitForBit) {
  const Chute chute = plane_chute(40.0, false, 0.02);
  Model m = epsd_model(0.3, 0.2, 0.5);
  m.particle.normal_damping_ratio = m.wall.normal_damping_ratio = exact_damping_ratio(0.5);
  System a = bouncing_cap(chute, m, 60), b = bouncing_cap(chute, m, 60);
  for (int k = 0; k < 3000; ++k) {
    step(a);
    if (k % 7 == 0) build_neighbours(b);
    step(b);
  }
  const std::vector<std::size_t> ia = id_order(a.p), ib = id_order(b.p);
  for (std::size_t k = 0; k < ia.size(); ++k) {
    ASSERT_EQ(a.p.position[ia[k]].x, b.p.position[ib[k]].x) << "particle " << k;
    ASSERT_EQ(a.p.omega[ia[k]].y, b.p.omega[ib[k]].y) << "particle " << k;
  }
  const ContactHistory ha = contact_history(a.p, a.nl), hb = contact_history(b.p, b.nl);
  ASSERT_EQ(ha.size(), hb.size());
  ASSERT_EQ(ha.rolling.size(), ha.size());
  double largest = 0.0;
  for (std::size_t lo = 0; lo + 1 < ha.start.size(); ++lo)
    for (int q = ha.start[lo]; q < ha.start[lo + 1]; ++q) {
      const int p = find_contact(hb, static_cast<int>(lo), ha.partner[static_cast<std::size_t>(q)]);
      ASSERT_GE(p, 0);
      const V3 x = ha.rolling[static_cast<std::size_t>(q)], y = hb.rolling[static_cast<std::size_t>(p)];
      EXPECT_TRUE(x.x == y.x && x.y == y.y && x.z == y.z);
      largest = std::max(largest, norm(x));
    }
  EXPECT_GT(largest, 1e-5);  // the springs carry load (rad)
  double wall = 0.0;
  for (const V3& w : a.p.wall_rolling) wall = std::max(wall, norm(w));
  EXPECT_GT(wall, 1e-5);
}

// Two spheres (d = 5 mm, 2900 kg/m^3, k_n = 1200 N/m) pressed together by a fixed overlap of
// 10 um, the lower one frozen, the upper one held in place but free to turn, set spinning at
// omega0 about an axis in the contact plane; no sliding friction, no gravity. The rolling
// torque on the upper sphere every 10 steps, here and in LAMMPS. LAMMPS's `rolling sds k_roll
// gamma_roll mu_roll` is this model with k_r = k_roll R*^2 and C_r = gamma_roll R*^2, but caps
// spring and dashpot together where model C caps the spring and drops the dashpot, so the two
// cases each compare one part: the plastic cap without a dashpot (omega0 = 30 rad/s: the spring
// yields, the spin stops and the sphere rocks about its new rest angle) and the dashpot below
// the cap (omega0 = 5 rad/s, eta_r = 0.3).
constexpr double roll_r = 0.0025, roll_overlap = 1e-5, roll_dt = 2.2e-6, roll_mu = 0.3;
constexpr int roll_steps = 7000, roll_every = 10;

std::vector<double> torque_history_here(double omega0, double eta_r) {
  const Chute chute = plane_chute(0.0);
  Model m = epsd_model(roll_mu, eta_r, 0.0);
  m.particle.normal_damping_ratio = 0.0;
  m.gravity = {};
  m.dt = roll_dt;
  System s = make_system(chute, m);
  s.p.add({0.0, 0.0, 0.5}, roll_r, density);
  s.p.add({0.0, 0.0, 0.5 + 2 * roll_r - roll_overlap}, roll_r, density);
  s.p.inv_mass[0] = s.p.inv_inertia[0] = 0.0;  // frozen
  s.p.inv_mass[1] = 0.0;                       // held in place, free to turn
  start(s);
  s.p.omega[1] = {0.0, omega0, 0.0};  // after the setup forces, as LAMMPS's setup (no history step)
  std::vector<double> out{s.p.torque[1].y};
  for (int k = 1; k <= roll_steps; ++k) {
    step(s);
    if (k % roll_every == 0) out.push_back(s.p.torque[1].y);
  }
  return out;
}

// LAMMPS's history of the same contact, or empty if `lmp` cannot run it.
std::vector<double> torque_history_lammps(double omega0, double eta_r, std::string& why) {
  const double m = sphere_mass(roll_r), reff = 0.5 * roll_r;
  const double k_roll = 2.25 * k_n * roll_mu * roll_mu;  // k_r / R*^2
  const double inertia = 0.7 * m * roll_r * roll_r;      // I_r of two equal spheres, (7/5 m r^2) / 2
  const double gamma_roll = 2.0 * eta_r * std::sqrt(inertia * k_roll * reff * reff) / (reff * reff);
  const auto dir = cf::test::fresh_dir("lmp_roll");
  std::ofstream(dir / "in.roll") << "units si\natom_style sphere\nboundary f f f\natom_modify map array\n"
                                    "comm_modify vel yes\nregion box block -0.01 0.01 -0.01 0.01 -0.01 0.02\n"
                                    "create_box 1 box\ncreate_atoms 1 single 0 0 0\n"
                                 << "create_atoms 1 single 0 0 " << fmt::format("{:.17g}", 2 * roll_r - roll_overlap)
                                 << "\nset atom * diameter " << 2 * roll_r << "\nset atom * density " << density
                                 << "\nset atom 2 omega 0 " << omega0
                                 << " 0\ngroup fixed id 1\ngroup spinner id 2\npair_style granular\n"
                                 << fmt::format(
                                        "pair_coeff * * hooke {} 0 tangential linear_history {} 0 0 rolling sds "
                                        "{:.17g} {:.17g} {} damping mass_velocity\n",
                                        k_n, k_n, k_roll, gamma_roll, roll_mu)
                                 << "neighbor 0.001 bin\nneigh_modify delay 0\nfix 1 all nve/sphere\n"
                                    "fix 2 fixed freeze\nfix 3 spinner setforce 0 0 0\n"
                                 << fmt::format("timestep {:.17g}\n", roll_dt) << "dump 1 spinner custom " << roll_every
                                 << " roll.dump id tqy\ndump_modify 1 format float %.17g\nrun " << roll_steps << "\n";
  const Result r = run_shell("cd " + dir.string() + " && lmp -in in.roll -log none -screen none");
  std::vector<double> out;
  std::ifstream dump(dir / "roll.dump");
  for (std::string line; std::getline(dump, line);)
    if (line.rfind("ITEM: ATOMS", 0) == 0 && std::getline(dump, line)) {
      std::istringstream ss(line);
      int id = 0;
      double t = 0.0;
      if (ss >> id >> t) out.push_back(t);
    }
  if (r.code != 0 || out.size() != roll_steps / roll_every + 1) {
    why = fmt::format("lmp exited {} with {} records: {}", r.code, out.size(), r.out.substr(0, 400));
    out.clear();
  }
  std::filesystem::remove_all(dir);
  return out;
}

// Within 1 % of the largest torque at every record: the two codes integrate the spin alike
// (velocity Verlet) but our dashpots and springs see omega* (dem/system.hpp, StarMotion), a
// prediction of omega(n+1), where LAMMPS uses omega(n+1/2): that shifts the spring by
// dt/2 (omega - omega0), 0.3 % of the cap here. Record 0 is each code's setup evaluation:
// LAMMPS's sees the dashpot at omega0, ours was made before the spin was set.
TEST(Epsd, TheSameTwoSphereContactGivesLammpsTorqueHistoryWithinOnePercent) {
  if (run_shell("command -v lmp").code != 0) GTEST_SKIP() << "lmp (LAMMPS) is not installed: comparison skipped";
  for (const auto& [omega0, eta_r] : {std::pair{30.0, 0.0}, std::pair{5.0, 0.3}}) {
    std::string why;
    const std::vector<double> theirs = torque_history_lammps(omega0, eta_r, why);
    ASSERT_FALSE(theirs.empty()) << why;
    const std::vector<double> ours = torque_history_here(omega0, eta_r);
    ASSERT_EQ(ours.size(), theirs.size());
    double peak = 0.0, worst = 0.0;
    for (std::size_t k = 1; k < ours.size(); ++k) {  // (0: the setup's forces, before ours spin)
      peak = std::max(peak, std::abs(theirs[k]));
      worst = std::max(worst, std::abs(ours[k] - theirs[k]));
    }
    const double cap = roll_mu * 0.5 * roll_r * k_n * roll_overlap;  // mu_r R* F_n
    if (eta_r == 0.0) {
      EXPECT_NEAR(peak, cap, 1e-9 * cap);  // yielded: the cap
    } else {
      EXPECT_LT(peak, 0.9 * cap);  // stayed elastic
    }
    EXPECT_LT(worst, 0.01 * peak) << "omega0 = " << omega0 << ", eta_r = " << eta_r << ": peak " << peak;
  }
}

}  // namespace
}  // namespace cf::dem
