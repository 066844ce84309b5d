// The CLI: exit codes, --help on every level, --version, check on every case, geometry.nc
// readable by ncdump.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "tests/support/cli.hpp"
#include "tests/support/files.hpp"

namespace fs = std::filesystem;

namespace {

using Result = cf::test::CliResult;
Result run(const std::string& args) { return cf::test::run_cli(args); }

using cf::test::TempDir;

}  // namespace

TEST(Cli, HelpOnEveryLevelAndVersion) {
  EXPECT_EQ(run("--help").code, 0);
  for (const char* sub : {"check", "geometry", "dem", "sh", "compare", "report", "paired", "sweep"}) {
    const Result r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("--set"), std::string::npos) << sub;
  }
  const Result v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("git"), std::string::npos);
}

TEST(Cli, CheckPrintsTheDerivedQuantitiesForEveryCase) {
  for (const auto& e : fs::directory_iterator(CHUTEFLOW_SOURCE_DIR "/cases")) {
    if (e.path().extension() != ".toml") continue;
    const Result r = run("check " + e.path().string());
    EXPECT_EQ(r.code, 0) << e.path() << r.out;
    for (const char* what : {"particles", "released mass", "contact time", "time step", "grid", "CFL step"})
      EXPECT_NE(r.out.find(what), std::string::npos) << e.path() << " lacks " << what;
    const bool plane = r.out.find("shape                          plane") != std::string::npos;  // cases/repose.toml
    EXPECT_EQ(r.out.find("transition radius") != std::string::npos, !plane) << e.path() << r.out;
  }
  // The paper's parameters: t_c = 6.3e-4 s, automatic step t_c / 10 (docs/physics.md §2).
  const Result r = run("check");
  EXPECT_NE(r.out.find("6.32e-04 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("6.32e-05 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("R = l2 / zeta0 = 209.8 mm"), std::string::npos) << r.out;
  EXPECT_NE(run("check " CHUTEFLOW_SOURCE_DIR "/cases/chiou45_P2_h20.toml").out.find("183.3 mm"), std::string::npos);
}

TEST(Cli, BadInputExitsWith2AndNamesTheProblem) {
  Result r = run("check --set material.restitution=1.5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("material.restitution"), std::string::npos) << r.out;
  r = run("check /nonexistent.toml");
  EXPECT_EQ(r.code, 2);
  r = run("check --no-such-option");
  EXPECT_EQ(r.code, 2);
  r = run("frobnicate");
  EXPECT_EQ(r.code, 2);
  const TempDir d("bad");
  {
    FILE* f = fopen((d / "bad.toml").c_str(), "w");
    fputs("[material]\ndensity = -1\n", f);
    fclose(f);
  }
  r = run("check " + (d / "bad.toml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find((d / "bad.toml").string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("material.density"), std::string::npos) << r.out;
}

TEST(Cli, GeometryWritesAFileNcdumpReads) {
  const TempDir d("geometry");
  const Result r = run("geometry --out " + d.string() + " -q");
  ASSERT_EQ(r.code, 0) << r.out;
  const Result dump = cf::test::run_shell("ncdump -h " + (d / "geometry.nc").string());
  ASSERT_EQ(dump.code, 0) << dump.out;
  for (const char* name : {"double s(s)", "double y(y)", "double X(s)", "double Z(s)", "double zeta(s)",
                           "double kappa(s)", "dam_mask(y, s)", "Conventions = \"CF-1.10\"", "units"})
    EXPECT_NE(dump.out.find(name), std::string::npos) << name;
  // Nothing but the final file is left in the directory.
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++files;
  EXPECT_EQ(files, 1);
}

// What a careless user types (found by trying): each refused with exit 2 and a message naming
// the option, the file or the key, before anything is run or written.
TEST(Cli, CarelessInputIsRefusedBeforeAnythingIsWritten) {
  const TempDir d("careless");
  auto write = [&](const std::string& name, const std::string& text) {
    FILE* f = fopen((d / name).c_str(), "w");
    fputs(text.c_str(), f);
    fclose(f);
    return (d / name).string();
  };
  auto refused = [&](const std::string& args, const std::string& said) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(said), std::string::npos) << args << "\n" << r.out;
    return r;
  };
  // A word that is no command: the commands listed.
  refused("frobnicate", "unknown command 'frobnicate'; the commands are check");
  // --set: blanks around '=' are TOML's and accepted; a new section is blamed on the --set; a
  // value is quoted on one line.
  EXPECT_EQ(run("check --set ' material.restitution = 0.5 '").code, 0);
  refused("check --set foo.bar=1", "--set foo.bar (case");
  const Result arr = refused("check --set 'chute.inclination_deg=[40, 41]'", "= [40, 41]:");
  EXPECT_EQ(arr.out.find("[\n"), std::string::npos) << arr.out;
  // Options that would be ignored, a fragment that is a directory.
  refused("check --out " + d.string(), "--out");
  refused("report " + d.string() + " --out " + d.string(), "--out");
  refused("check --with " + d.string(), "is a directory");
  // A cap that holds no grain; a particles file that is not there.
  refused("check --set release.cap_radius=0.003", "release.cap_radius = 0.003 m holds no grain");
  refused("check --set material.diameter_min=0.5 --set material.diameter_max=0.5", "holds no grain");
  refused("check --set release.kind=particles --set release.particles_file=" + d.string() + "/none.csv", "none.csv");
  // A particle 100 m downstream, past the chute's end, where the first step would remove it.
  const std::string far = write("far.csv",
                                "x,y,z,vx,vy,vz,wx,wy,wz,diameter\n0.3,0,0.01,0,0,0,0,0,0,0.005\n"
                                "100,0,-5,0,0,0,0,0,0,0.005\n");
  refused("check --set release.kind=particles --set release.particles_file=" + far,
          "the particle of data line 2 (header and comments not counted) lies off the chute");
  // compare writing over its input; a directory that is not there.
  const std::string a = write("a.nc", "x"), b = write("b.nc", "y");
  refused("compare --dem " + a + " --sh " + b + " --out " + a, "that is the input");
  EXPECT_EQ(cf::test::read_text(a), "x");
  refused("compare " + d.string() + "/none", "no such directory");
  // --resume where there is no run: nothing created.
  refused("dem --resume --out " + d.string() + "/none -q", "no such directory");
  EXPECT_FALSE(fs::exists(d / "none"));
  // An output file's place taken by a directory: refused at the start, not at the end of the run.
  fs::create_directories(d / "g" / "geometry.nc");
  refused("geometry --out " + d.string() + "/g -q", "is a directory");
  // The report's own files taken by a directory and a file: the run's files untouched.
  write("sh.nc", "z");
  fs::create_directories(d / "report.html");
  refused("report -q " + d.string(), "report.html is there but is not a file");
  fs::remove(d / "report.html");
  write("figures", "f");
  refused("report -q " + d.string(), "figures is there but is not a directory");
  EXPECT_FALSE(fs::exists(d / "report.html"));
  // A sweep: a swept key also given with --set (every run would be mislabelled), a value twice.
  const std::string sw =
      write("s.toml", "[sweep]\nmode = \"product\"\n[sweep.parameters]\n\"dam.height\" = [0.04, 0.08]\n");
  refused("sweep " + sw + " --out " + d.string() + "/sw --set dam.height=0.02", "the sweep varies dam.height");
  const std::string twice =
      write("t.toml", "[sweep]\nmode = \"product\"\n[sweep.parameters]\n\"dam.height\" = [0.04, 0.04]\n");
  refused("sweep " + twice + " --out " + d.string() + "/sw", "lists 0.04 twice");
  EXPECT_FALSE(fs::exists(d / "sw" / "01_dam.height=0.04"));
}
