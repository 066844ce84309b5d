// dem.engine = "lammps" (docs/scale-out.md): a small case (300 particles, 0.04 s) on both
// engines gives dem.nc files of one contract (variables, dimensions, units) and the same flow;
// two MPI ranks run; what LAMMPS cannot express stops with exit 2 naming the key. Skipped
// when `lmp` is not installed (scripts/install-deps installs it).
#include <gtest/gtest.h>
#include <netcdf.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include "core/netcdf.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/files.hpp"

namespace fs = std::filesystem;

namespace cf::dem {
namespace {

using cf::test::fresh_dir;

bool have_lammps() {
  const char* path = std::getenv("PATH");
  std::istringstream dirs{std::string(path ? path : "")};
  for (std::string d; std::getline(dirs, d, ':');)
    if (::access((fs::path(d) / "lmp").c_str(), X_OK) == 0) return true;
  return false;
}

const std::string small =
    " --set release.particles=300 --set output.end_time=0.04 --set output.interval=0.01 --set dem.rolling=free "
    "--set dem.rolling_resistance=none";

// Every variable: its dimensions (name = length) and units.
std::map<std::string, std::string> contract(const fs::path& file) {
  int nc = 0, nvars = 0;
  EXPECT_EQ(nc_open(file.c_str(), NC_NOWRITE, &nc), NC_NOERR) << file;
  nc_inq_nvars(nc, &nvars);
  std::map<std::string, std::string> out;
  for (int v = 0; v < nvars; ++v) {
    char name[NC_MAX_NAME + 1], dim[NC_MAX_NAME + 1];
    int ndims = 0, dims[NC_MAX_VAR_DIMS];
    nc_inq_var(nc, v, name, nullptr, &ndims, dims, nullptr);
    std::string desc;
    for (int k = 0; k < ndims; ++k) {
      std::size_t len = 0;
      nc_inq_dim(nc, dims[k], dim, &len);
      desc += std::string(dim) + "=" + std::to_string(len) + " ";
    }
    std::size_t ulen = 0;
    std::string units;
    if (nc_inq_attlen(nc, v, "units", &ulen) == NC_NOERR) {
      units.resize(ulen);
      nc_get_att_text(nc, v, "units", units.data());
    }
    out[name] = desc + "[" + units + "]";
  }
  nc_close(nc);
  return out;
}

// Mass-weighted mean s of the active particles in the last record.
double mean_s(const fs::path& file) {
  const nc::Reader r(file);
  const std::size_t n = r.dim("particle"), t = r.dim("time");
  const auto s = r.get_float("s", {t - 1, 0}, {1, n});
  const auto m = r.get_double("mass");
  double sum = 0, mass = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sum += m[i] * s[i];
    mass += m[i];
  }
  return sum / mass;
}

// Centre-of-mass travel along s of the small cap on both engines from the same grains (ours,
// LAMMPS), with the contracts of the two dem.nc files compared.
struct Travel {
  double ours = 0, lammps = 0;
};

Travel travel_on_both(const std::string& name, const std::string& keys) {
  const fs::path ours = fresh_dir(name + "_ours"), theirs = fresh_dir(name + "_lammps");
  const auto a = test::run_cli("dem --out " + ours.string() + small + keys + " -q");
  EXPECT_EQ(a.code, 0) << a.out;
  fs::copy_file(ours / "settled.nc", theirs / "settled.nc");  // the same grains (settled_key ignores the engine)
  const auto b = test::run_cli("dem --out " + theirs.string() + small + keys + " --set dem.engine=lammps -q");
  EXPECT_EQ(b.code, 0) << b.out;
  if (a.code != 0 || b.code != 0) return {};
  const auto ca = contract(ours / "dem.nc"), cb = contract(theirs / "dem.nc");
  EXPECT_EQ(ca, cb);
  EXPECT_EQ(ca.count("front_s"), 1u);
  const nc::Reader ra(ours / "dem.nc");
  const double s0 = [&] {
    const std::size_t n = ra.dim("particle");
    const auto s = ra.get_float("s", {0, 0}, {1, n});
    const auto m = ra.get_double("mass");
    double sum = 0, mass = 0;
    for (std::size_t i = 0; i < n; ++i) sum += m[i] * s[i], mass += m[i];
    return sum / mass;
  }();
  const Travel t{mean_s(ours / "dem.nc") - s0, mean_s(theirs / "dem.nc") - s0};
  fs::remove_all(ours);
  fs::remove_all(theirs);
  return t;
}

// Centre-of-mass travel along s over 0.04 s (about 4 mm: the pack slumps as one body).
// Tolerance 2 % (measured: 0.1 %): the two laws differ only in the first-step dashpot fraction
// and the spring after a slip (dem/lammps/input.hpp); an incline off by 1 degree changes the
// driving g (sin zeta - mu cos zeta) by more than 2 %, a missing wall or wrong unit by far more.
TEST(Lammps, BothEnginesWriteOneContractAndMoveTheCapAlike) {
  if (!have_lammps()) GTEST_SKIP() << "lmp not installed";
  const Travel t = travel_on_both("free", "");
  EXPECT_GT(t.ours, 1e-3);
  EXPECT_NEAR(t.lammps / t.ours, 1.0, 0.02) << "ours " << t.ours << " m, LAMMPS " << t.lammps << " m";
}

// The EPSD rolling resistance (docs/physics.md §6) as `rolling sds` (dem/lammps/input.cpp):
// with mu_r = 0.3 the slumping cap travels less than with free rotation on each engine, and the
// two engines agree within the same 2 % (measured: 0.15 %).
TEST(Lammps, TheEpsdRollingResistanceMapsOntoRollingSds) {
  if (!have_lammps()) GTEST_SKIP() << "lmp not installed";
  const Travel free = travel_on_both("free_ref", "");
  const Travel epsd = travel_on_both("epsd", " --set dem.rolling_resistance=epsd --set dem.rolling_friction=0.3");
  std::printf("travel over 0.04 s: free ours %.6f m, LAMMPS %.6f m; epsd ours %.6f m, LAMMPS %.6f m\n", free.ours,
              free.lammps, epsd.ours, epsd.lammps);
  EXPECT_GT(epsd.ours, 1e-3);
  // Measured: epsd travels 0.74 of free on both engines; an unmapped rolling resistance would
  // leave LAMMPS at 1.0 of free (and outside the 2 % below).
  EXPECT_LT(epsd.ours, 0.9 * free.ours);
  EXPECT_LT(epsd.lammps, 0.9 * free.lammps);
  EXPECT_NEAR(epsd.lammps / epsd.ours, 1.0, 0.02) << "ours " << epsd.ours << " m, LAMMPS " << epsd.lammps << " m";
}

TEST(Lammps, TwoRanksRun) {
  if (!have_lammps()) GTEST_SKIP() << "lmp not installed";
  const fs::path d = fresh_dir("ranks");
  const auto r = test::run_cli("dem --out " + d.string() + small + " --set dem.engine=lammps --set dem.ranks=2 -q");
  ASSERT_EQ(r.code, 0) << r.out;
  const nc::Reader f(d / "dem.nc");
  EXPECT_EQ(f.dim("time"), 5u);
  fs::remove_all(d);
}

TEST(Lammps, TheRollingConstraintIsRefusedNamingTheKey) {
  const auto r = test::run_cli("check --set dem.engine=lammps");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("rolling"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("free"), std::string::npos) << r.out;
}

// One gamma_roll cannot hold each pair's rolling dashpot 2 eta_r sqrt(I_r k_r): refused.
TEST(Lammps, TheRollingDashpotIsRefusedNamingTheKey) {
  const auto r = test::run_cli(
      "check --set dem.engine=lammps --set dem.rolling=free --set dem.rolling_resistance=epsd "
      "--set dem.rolling_friction=0.2 --set dem.rolling_damping=0.3");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("rolling_damping"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace cf::dem
