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
  // The paper's parameters: t_c = 6.3e-4 s, automatic step about 3e-5 s (docs/physics.md §2).
  const Result r = run("check");
  EXPECT_NE(r.out.find("6.32e-04 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3.16e-05 s"), std::string::npos) << r.out;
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
