// Whole runs: restart gives identical snapshots, bad input stops with exit 2 naming the
// problem, the CLI writes every contract name of dem.nc with units.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "app/full_case.hpp"
#include "core/error.hpp"
#include "core/netcdf.hpp"
#include "dem/release.hpp"
#include "dem/run.hpp"
#include "helpers.hpp"
#include "tests/support/files.hpp"
#include "tests/support/netcdf.hpp"

namespace fs = std::filesystem;

namespace cf::dem {
namespace {

using cf::test::fresh_dir;

using test::Result;
using test::run_shell;

using cf::test::run_cli;

// A small cap (150 particles) on the default case, short settling.
std::vector<std::string> small(double end_time) {
  return {"release.particles=150", "dem.settle_max_time=0.3", "output.interval=0.01",
          "output.end_time=" + std::to_string(end_time)};
}

void run_case(const std::vector<std::string>& overrides, const fs::path& dir, bool resume) {
  const app::FullCase fc = app::load_case("", overrides);
  RunOptions o;
  o.out_dir = dir;
  o.log.verbosity = Verbosity::quiet;
  o.resume = resume;
  run(fc.base, fc.dem, o);
}

// A run to 0.06 s against one to 0.03 s resumed to 0.06 s: the same records to the bit.
void expect_resume_repeats_the_run(const std::vector<std::string>& model, const std::string& name) {
  const fs::path a = fresh_dir(name + "full"), b = fresh_dir(name + "halves");
  auto with = [&](double end_time) {
    std::vector<std::string> o = small(end_time);
    o.insert(o.end(), model.begin(), model.end());
    return o;
  };
  run_case(with(0.06), a, false);
  fs::copy_file(a / "settled.nc", b / "settled.nc");  // and the cache is reused
  run_case(with(0.03), b, false);
  run_case(with(0.06), b, true);
  const nc::Reader ra(a / "dem.nc"), rb(b / "dem.nc");
  ASSERT_EQ(ra.dim("time"), 7u);
  ASSERT_EQ(rb.dim("time"), 7u);
  EXPECT_EQ(ra.get_double("time"), rb.get_double("time"));
  const std::size_t n = ra.dim("particle");
  for (const char* v : {"x", "y", "z", "u", "v", "w", "omega_x", "omega_y", "omega_z", "base_force_n"}) {
    const auto fa = ra.get_float(v, {0, 0}, {7, n}), fb = rb.get_float(v, {0, 0}, {7, n});
    EXPECT_EQ(fa, fb) << v;
  }
  EXPECT_EQ(ra.get_double("kinetic_energy"), rb.get_double("kinetic_energy"));
  // A resume of another case is refused.
  std::vector<std::string> other = with(0.08);
  other.push_back("material.restitution=0.5");
  EXPECT_THROW(run_case(other, b, true), InputError);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Run, ResumedRunRepeatsTheUninterruptedOneExactly) { expect_resume_repeats_the_run({}, "plain"); }

// The rolling springs of "epsd" are in the checkpoint (contact_rolling, wall_rolling).
TEST(Run, ResumedRunWithEpsdRollingResistanceRepeatsItExactly) {
  expect_resume_repeats_the_run(
      {"dem.rolling_resistance=epsd", "dem.rolling_friction=0.3", "dem.rolling_damping=0.3", "dem.rolling=free"},
      "epsd");
}

// Checkpoints every few milliseconds of wall time (nc::Writer::checkpoint goes on in the
// previous dem.nc each time): the dem.nc of a run checkpointed only at its start and end, and
// resumed from the last one, the dem.nc of the uninterrupted run; no temporary left behind.
TEST(Run, FrequentCheckpointsGiveTheSameDemNcAndResumeFromTheLast) {
  const fs::path a = fresh_dir("ckpt_rare"), b = fresh_dir("ckpt_often");
  auto often = [](double end_time) {
    std::vector<std::string> o = small(end_time);
    o.push_back("output.checkpoint_interval=0.002");
    return o;
  };
  run_case(small(0.03), a, false);
  fs::copy_file(a / "settled.nc", b / "settled.nc");
  run_case(often(0.03), b, false);
  // The case text holds the checkpoint interval; history the time of writing.
  EXPECT_EQ(cf::test::first_difference(a / "dem.nc", b / "dem.nc", {"history", "case"}), "");
  run_case(small(0.06), a, false);
  run_case(often(0.06), b, true);
  // A resumed file has had its status and stop attributes rewritten: the same attributes, in
  // another order.
  EXPECT_EQ(cf::test::first_difference(a / "dem.nc", b / "dem.nc", {"history", "case"}, false), "");
  for (const auto& e : fs::directory_iterator(b))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  fs::remove_all(a);
  fs::remove_all(b);
}

// Stop at rest (output.stop_at_rest): a sphere dropped 0.1 mm onto the flat run-out comes to
// rest within milliseconds (restitution 0.75), so the run ends at the first record at which the
// rest criterion has held for rest_hold_time, long before end_time, with that record its last
// and the stop time and reason in dem.nc; with stop_at_rest = false it runs to end_time.
TEST(Run, ASphereAtRestEndsTheRunAfterTheHoldTime) {
  const fs::path d = fresh_dir("rest");
  const app::FullCase fc = app::load_case("", {});
  const Chute chute = fc.base.chute_geometry();
  const Vec3 x = chute.to_lab({chute.length() - 0.05, 0.0, 0.0025 + 1e-4});
  std::ofstream(d / "p.csv") << "x,y,z,vx,vy,vz,wx,wy,wz,diameter\n"
                             << fmt::format("{},{},{},0,0,0,0,0,0,0.005\n", x[0], x[1], x[2]);
  auto with = [&](const std::string& stop) {
    return std::vector<std::string>{"release.kind=particles",     "release.particles_file=" + (d / "p.csv").string(),
                                    "output.interval=0.01",       "output.end_time=1.0",
                                    "output.rest_hold_time=0.05", "output.stop_at_rest=" + stop};
  };
  run_case(with("true"), d / "rest", false);
  const nc::Reader r(d / "rest" / "dem.nc");
  const std::vector<double> t = r.get_double("time");
  EXPECT_EQ(r.att_text("stop_reason"), "at_rest");
  EXPECT_EQ(r.att_text("status"), "complete");
  EXPECT_NEAR(r.att_double("stop_time"), t.back(), 1e-12);
  // Records every 0.01 s: at rest within the first one or two, then 0.05 s of hold.
  EXPECT_GE(t.back(), 0.05 - 1e-9);
  EXPECT_LE(t.back(), 0.1);
  const auto u = r.get_float("u", {t.size() - 1, 0}, {1, 1}), w = r.get_float("w", {t.size() - 1, 0}, {1, 1});
  EXPECT_LT(std::hypot(u[0], w[0]), 0.02);
  run_case(with("false"), d / "full", false);
  const nc::Reader f(d / "full" / "dem.nc");
  EXPECT_EQ(f.att_text("stop_reason"), "end_time");
  EXPECT_NEAR(f.get_double("time").back(), 1.0, 1e-4);
  fs::remove_all(d);
}

std::string input_error(const std::vector<std::string>& overrides) {
  try {
    app::load_case("", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(BadInput, NamesTheKeyAndWhatIsAllowed) {
  EXPECT_NE(input_error({"dem.normal_stiffness=-5"}).find("dem.normal_stiffness"), std::string::npos);
  EXPECT_NE(input_error({"material.density=0"}).find("material.density"), std::string::npos);
  const std::string dt = input_error({"dem.time_step=1e-3"});
  EXPECT_NE(dt.find("dem.time_step"), std::string::npos) << dt;
  EXPECT_NE(dt.find("contact time"), std::string::npos) << dt;
  EXPECT_NE(input_error({"material.restitution=0.1"}).find("restitution_model"), std::string::npos);
}

TEST(BadInput, ParticlesFileWithAMissingColumnOrOverlaps) {
  const fs::path d = fresh_dir("csv");
  auto error_of = [&](const std::string& text) {
    std::ofstream(d / "p.csv") << text;
    Particles p;
    try {
      read_particles_file(d / "p.csv", 2900.0, p);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string missing = error_of("x,y,z,vx,vy,vz,wx,wy,diameter\n0.3,0,0.01,0,0,0,0,0,0.005\n");
  EXPECT_NE(missing.find("missing column 'wz'"), std::string::npos) << missing;
  const std::string short_row = error_of("0.3,0,0.01,0,0,0,0,0,0.005\n");
  EXPECT_NE(short_row.find("line 1"), std::string::npos) << short_row;
  const std::string overlap = error_of(
      "x,y,z,vx,vy,vz,wx,wy,wz,diameter\n0.3,0,0.01,0,0,0,0,0,0,0.005\n"
      "0.304,0,0.01,0,0,0,0,0,0,0.005\n");
  EXPECT_NE(overlap.find("lines 2 and 3"), std::string::npos) << overlap;
  EXPECT_NE(overlap.find("overlap"), std::string::npos) << overlap;
  EXPECT_EQ(error_of("x,y,z,vx,vy,vz,wx,wy,wz,diameter\n0.3,0,0.01,0,0,0,0,0,0,0.005\n"
                     "0.306,0,0.01,0,0,0,0,0,0,0.005\n"),
            "");
  // Through the CLI: exit 2 with the file named.
  std::ofstream(d / "case.toml") << "name = \"csv\"\n[chute]\ninclination_deg = 40.0\n[release]\nkind = \"particles\"\n"
                                    "particles_file = \"p.csv\"\n[output]\nend_time = 0.01\n";
  std::ofstream(d / "p.csv") << "x,y,z,vx,vy,vz,wx,wy,wz,diameter\n0.3,0,0.01,0,0,0,0,0,0,0.005\n"
                                "0.304,0,0.01,0,0,0,0,0,0,0.005\n";
  const Result r = run_cli("dem " + (d / "case.toml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("p.csv"), std::string::npos) << r.out;
  fs::remove_all(d);
}

TEST(Cli, DefaultCaseWritesEveryContractNameWithUnits) {
  const fs::path d = fresh_dir("cli");
  const Result r = run_cli("dem " CHUTEFLOW_SOURCE_DIR
                           "/cases/chiou40_P1_h80.toml --set output.end_time=0.3 "
                           "--set release.particles=300 --set dem.settle_max_time=0.3 --set output.vtk=true -q --out " +
                           d.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const nc::Reader nc(d / "dem.nc");
  ASSERT_NO_FATAL_FAILURE(cf::test::expect_described(nc, {"time",
                                                          "particle_id",
                                                          "diameter",
                                                          "mass",
                                                          "x",
                                                          "y",
                                                          "z",
                                                          "u",
                                                          "v",
                                                          "w",
                                                          "omega_x",
                                                          "omega_y",
                                                          "omega_z",
                                                          "s",
                                                          "n",
                                                          "contacts",
                                                          "base_force_s",
                                                          "base_force_y",
                                                          "base_force_n",
                                                          "active",
                                                          "kinetic_energy",
                                                          "mass_on_chute",
                                                          "mass_retained",
                                                          "front_s",
                                                          "dam_force_s",
                                                          "dam_force_y",
                                                          "dam_force_n"}));
  EXPECT_EQ(nc.att_text("Conventions"), "CF-1.10");
  EXPECT_EQ(nc.att_double("particle_count"), 300.0);
  EXPECT_GT(nc.att_double("time_step"), 0.0);
  EXPECT_EQ(nc.dim("particle"), 300u);
  // 0.3 s every 0.02 s (the snapshot 0.28 s is on that grid): 16 records; the front moves down.
  const auto front = nc.get_double("front_s");
  ASSERT_EQ(front.size(), 16u);
  EXPECT_GT(front.back(), front.front() + 0.05);
  // The heap at rest in the cap is not held back by the dam (core's retained region starts at
  // the cap's lower edge): nothing counts as retained at t = 0, although every particle is at rest.
  EXPECT_EQ(nc.get_double("mass_retained").front(), 0.0);
  const Result dump = run_shell("ncdump -h " + (d / "dem.nc").string());
  EXPECT_NE(dump.out.find("base_force_n:units = \"N\""), std::string::npos) << dump.out;
  EXPECT_TRUE(fs::exists(d / "settled.nc"));
  EXPECT_TRUE(fs::exists(d / "checkpoint.nc"));
  EXPECT_TRUE(fs::exists(d / "dem.pvd"));
  EXPECT_TRUE(fs::exists(d / "vtk" / "dem_0015.vtu"));
  fs::remove_all(d);
}

TEST(Cli, ARunawayParticleStopsWithExit3AndKeepsTheOutputs) {
  const fs::path d = fresh_dir("runaway");
  // Two spheres released on the 40 degree incline exceed 0.3 m/s after about 0.05 s.
  std::ofstream(d / "p.csv") << "x,y,z,vx,vy,vz,wx,wy,wz,diameter\n0.3,0,0.01,0,0,0,0,0,0,0.005\n"
                                "0.306,0,0.01,0,0,0,0,0,0,0.005\n";
  std::ofstream(d / "case.toml") << "name = \"runaway\"\n[chute]\ninclination_deg = 40.0\n[release]\nkind = "
                                    "\"particles\"\nparticles_file = \"p.csv\"\n[output]\nend_time = 0.3\n"
                                    "interval = 0.01\n[dem]\nmax_speed = 0.3\n";
  const Result r = run_cli("dem " + (d / "case.toml").string() + " -q --out " + (d / "out").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("moves at"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(d / "out" / "checkpoint.nc"));
  EXPECT_TRUE(fs::exists(d / "out" / "failed_state.nc"));
  const nc::Reader nc(d / "out" / "dem.nc");
  EXPECT_GE(nc.dim("time"), 2u);  // the records before the failure are kept
  fs::remove_all(d);
}

// SIGTERM while the cap settles (issue 25): the settling polls the stop flag every 50 steps, so
// the run exits 130 at once and leaves no file behind (no settled.nc, dem.nc or checkpoint).
// The case cannot settle early (settle_energy 1e-12): unpolled it would run its 3 s of
// settling, minutes here. The bound of 5 s only separates the two; the latency is printed.
TEST(Cli, SigtermDuringTheSettlingStopsAtOnceAndWritesNothing) {
  const fs::path d = fresh_dir("sigterm");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl(CHUTEFLOW_EXE, CHUTEFLOW_EXE, "dem", "--set", "release.particles=4000", "--set", "dem.settle_max_time=3",
          "--set", "dem.settle_energy=1e-12", "--set", "dem.threads=1", "-q", "--out", d.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_FALSE(fs::exists(d / "settled.nc"));  // still settling
  kill(pid, SIGTERM);
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  waitpid(pid, &status, 0);
  const double latency = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("exit %.3f s after SIGTERM\n", latency);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_LT(latency, 5.0);
  for (const char* f : {"settled.nc", "dem.nc", "checkpoint.nc"}) EXPECT_FALSE(fs::exists(d / f)) << f;
  fs::remove_all(d);
}

TEST(Cli, CheckExplainsTheRestitutionModelsAndTheRodStiffness) {
  const Result r = run_cli("check");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("restitutes 0.7626"), std::string::npos) << r.out;  // (P1) without tension
  EXPECT_NE(r.out.find("restitutes 0.7500"), std::string::npos) << r.out;  // exact
  EXPECT_NE(r.out.find("1194 N/m"), std::string::npos) << r.out;           // (P4, P5)
}

}  // namespace
}  // namespace cf::dem
