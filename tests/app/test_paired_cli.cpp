// `chuteflow paired` and `sweep` end to end with the real solvers on a tiny case (20
// particles, 0.02 s, a coarse SH grid): the outputs, the reuse of finished parts, and bad
// input (exit 2).
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/netcdf.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/files.hpp"
#include "tests/support/netcdf.hpp"

namespace fs = std::filesystem;

namespace {

using cf::test::fresh_dir;

using Result = cf::test::CliResult;
Result run(const std::string& args) { return cf::test::run_cli(args); }

void write(const fs::path& f, const std::string& text) { std::ofstream(f) << text; }

// The [dem] table of DIR/run_times.toml, as text.
// The [part] table of DIR/run_times.toml ("" if none).
std::string part_times(const fs::path& dir, const std::string& part) {
  const std::string t = cf::test::read_text(dir / "run_times.toml");
  const auto at = t.find("[" + part + "]");
  return at == std::string::npos ? "" : t.substr(at, t.find("\n[", at + 1) - at);
}
std::string dem_times(const fs::path& dir) { return part_times(dir, "dem"); }

const std::string tiny =
    " --set output.end_time=0.02 --set release.particles=20 --set sh.cells_s=64 --set sh.cells_y=16";

}  // namespace

TEST(PairedCli, RunsBothModelsThenReusesWhatIsFinished) {
  const fs::path d = fresh_dir("run");
  Result r = run("paired --out " + d.string() + tiny);
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"dem.nc", "sh.nc", "compare.nc", "report.html", "run_times.toml", "sh.log"})
    EXPECT_TRUE(fs::exists(d / f)) << f;
  EXPECT_NE(r.out.find((d / "report.html").string()), std::string::npos) << r.out;
  const auto dem_time = fs::last_write_time(d / "dem.nc");
  // The same case again: nothing runs.
  r = run("paired --out " + d.string() + tiny);
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* part : {"dem: reusing", "sh: reusing", "compare: reusing", "report: reusing"})
    EXPECT_NE(r.out.find(part), std::string::npos) << r.out;
  EXPECT_EQ(fs::last_write_time(d / "dem.nc"), dem_time);
  // A report written by another version of chuteflow (its generator tag) is redone, though it
  // is newer than compare.nc: the report's code may have changed.
  {
    std::string html = cf::test::read_text(d / "report.html");
    const std::string tag = "<meta name='generator' content='chuteflow ";
    const auto at = html.find(tag);
    ASSERT_NE(at, std::string::npos) << html.substr(0, 300);
    html.insert(at + tag.size(), "0.0.0-older ");
    write(d / "report.html", html);
  }
  r = run("paired --out " + d.string() + tiny);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("report: running"), std::string::npos) << r.out;
  EXPECT_EQ(cf::test::read_text(d / "report.html").find("0.0.0-older"), std::string::npos);
  // An SH key changed: the DEM output is still valid, the SH and the comparison are redone.
  r = run("paired --out " + d.string() + tiny + " --set sh.cfl=0.4");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("dem: reusing"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("sh: reusing"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("compare: running"), std::string::npos) << r.out;
  EXPECT_EQ(fs::last_write_time(d / "dem.nc"), dem_time);
  // No temporary file is left behind.
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  fs::remove_all(d);
}

TEST(PairedCli, RunsThatEndAtRestBeforeTheEndTimeAreFinished) {
  // On a 10° chute the 25° basal friction holds the cap: both solvers come to rest within
  // 0.3 s and end there (output.stop_at_rest), far before the 2 s asked.
  const fs::path d = fresh_dir("rest");
  const std::string args =
      " --set output.end_time=2.0 --set release.particles=20 --set sh.cells_s=64 "
      "--set sh.cells_y=16 --set chute.inclination_deg=10";
  Result r = run("paired --out " + d.string() + args);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(d / "report.html"));
  for (const char* f : {"dem.nc", "sh.nc"}) {
    const cf::nc::Reader nc(d / f);
    EXPECT_EQ(nc.att_text(cf::nc::att_stop_reason), cf::nc::stop_at_rest) << f;
    EXPECT_LT(nc.att_double(cf::nc::att_stop_time), 1.0) << f;
  }
  // sh.nc holds the wall time its run spent (docs/savage-hutter.md).
  EXPECT_GT(cf::nc::Reader(d / "sh.nc").att_double(cf::nc::att_wall_time), 0.0);
  // Finished: the same command reuses both.
  r = run("paired --out " + d.string() + args);
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* part : {"dem: reusing", "sh: reusing", "compare: reusing"})
    EXPECT_NE(r.out.find(part), std::string::npos) << r.out;
  fs::remove_all(d);
}

TEST(PairedCli, BadInputExitsWith2) {
  const fs::path d = fresh_dir("bad");
  write(d / "file", "x");
  Result r = run("paired --out " + (d / "file").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("not a directory"), std::string::npos) << r.out;
  r = run("paired --out " + (d / "p").string() + " --set dam.hieght=0.04");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("hieght"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "p" / "dem.nc"));
  // Sweeps: a key that does not exist, an empty list, a DIR that is a file.
  write(d / "key.toml", "[sweep]\n[sweep.parameters]\n\"dam.hieght\" = [0.02, 0.04]\n");
  r = run("sweep " + (d / "key.toml").string() + " --out " + (d / "s").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("dam.hieght"), std::string::npos) << r.out;
  write(d / "empty.toml", "[sweep]\n[sweep.parameters]\n\"dam.height\" = []\n");
  r = run("sweep " + (d / "empty.toml").string() + " --out " + (d / "s").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("empty list"), std::string::npos) << r.out;
  write(d / "ok.toml", "[sweep]\n[sweep.parameters]\n\"dam.height\" = [0.04]\n");
  r = run("sweep " + (d / "ok.toml").string() + " --out " + (d / "file").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("not a directory"), std::string::npos) << r.out;
  r = run("sweep --out " + (d / "s").string());
  EXPECT_EQ(r.code, 2) << r.out;
  // Every sweep file in the repository is valid.
  for (const auto& e : fs::directory_iterator(CHUTEFLOW_SOURCE_DIR "/cases/sweeps")) {
    r = run("sweep " + e.path().string() + " --out " + (d / "file").string());
    EXPECT_EQ(r.code, 2) << e.path() << r.out;  // rejected only for the DIR
    EXPECT_NE(r.out.find("not a directory"), std::string::npos) << e.path() << r.out;
  }
  fs::remove_all(d);
}

// A sweep over a key the settling does not read (the dam) settles the cap once: the second run
// is given the first run's settled.nc and its DEM reuses it (the same settling note, wall time
// included, in both dem.nc). Over a key it reads (the stiffness) the second run settles anew.
TEST(PairedCli, ASweepOverTheDamSettlesTheCapOnce) {
  const fs::path d = fresh_dir("sweep_settle");
  write(d / "dam.toml", "[sweep]\n[sweep.parameters]\n\"dam.height\" = [0.04, 0.08]\n");
  Result r = run("sweep " + (d / "dam.toml").string() + " --jobs 1 -q --out " + (d / "dam").string() + tiny);
  ASSERT_EQ(r.code, 0) << r.out;
  const fs::path a = d / "dam" / "01_dam.height=0.04", b = d / "dam" / "02_dam.height=0.08";
  EXPECT_TRUE(fs::equivalent(a / "settled.nc", b / "settled.nc"));
  const std::string note = cf::nc::Reader(a / "dem.nc").att_text("release");
  EXPECT_NE(note.find("wall time"), std::string::npos) << note;
  EXPECT_EQ(cf::nc::Reader(b / "dem.nc").att_text("release"), note);
  write(d / "k.toml", "[sweep]\n[sweep.parameters]\n\"dem.normal_stiffness\" = [1200.0, 2400.0]\n");
  r = run("sweep " + (d / "k.toml").string() + " --jobs 1 -q --out " + (d / "k").string() + tiny);
  ASSERT_EQ(r.code, 0) << r.out;
  const fs::path c = d / "k" / "01_dem.normal_stiffness=1200.0", e = d / "k" / "02_dem.normal_stiffness=2400.0";
  EXPECT_FALSE(fs::equivalent(c / "settled.nc", e / "settled.nc"));
  EXPECT_NE(cf::nc::Reader(e / "dem.nc").att_text("release"), cf::nc::Reader(c / "dem.nc").att_text("release"));
  fs::remove_all(d);
}

// A sweep over [dem] keys runs the SH once: every later run takes the first run's sh.nc (the
// same file, hard-linked), also when the two run at once (the second waits for the first's SH),
// and says so in run_times.toml. A sweep over a key the SH reads (the dam) runs each SH, or takes
// each from the --sh-from directory that holds its case.
TEST(PairedCli, ASweepOverDemKeysRunsTheShOnce) {
  const fs::path d = fresh_dir("sweep_sh");
  write(d / "k.toml", "[sweep]\n[sweep.parameters]\n\"dem.normal_stiffness\" = [1200.0, 2400.0, 3600.0]\n");
  Result r = run("sweep " + (d / "k.toml").string() + " --jobs 2 -q --out " + (d / "k").string() + tiny);
  ASSERT_EQ(r.code, 0) << r.out;
  const fs::path first = d / "k" / "01_dem.normal_stiffness=1200.0";
  for (const char* other : {"02_dem.normal_stiffness=2400.0", "03_dem.normal_stiffness=3600.0"}) {
    const fs::path o = d / "k" / other;
    EXPECT_TRUE(fs::equivalent(first / "sh.nc", o / "sh.nc")) << other;
    const std::string times = cf::test::read_text(o / "run_times.toml");
    EXPECT_NE(times.find("taken_from = \"../01_dem.normal_stiffness=1200.0\""), std::string::npos) << times;
    EXPECT_TRUE(fs::exists(o / "compare.nc")) << other;
  }
  EXPECT_EQ(cf::test::read_text(first / "run_times.toml").find("taken_from"), std::string::npos);
  // Another sweep over [dem] keys with --sh-from that run: every run takes its SH.
  write(d / "mu.toml", "[sweep]\n[sweep.parameters]\n\"dem.rolling_friction\" = [0.1, 0.3]\n");
  r = run("sweep " + (d / "mu.toml").string() + " --jobs 2 -q --out " + (d / "mu").string() + " --sh-from " +
          first.string() + tiny);
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* other : {"01_dem.rolling_friction=0.1", "02_dem.rolling_friction=0.3"})
    EXPECT_TRUE(fs::equivalent(first / "sh.nc", d / "mu" / other / "sh.nc")) << other;
  r = run("sweep " + (d / "mu.toml").string() + " -q --out " + (d / "mu2").string() + " --sh-from " +
          (d / "absent").string() + tiny);
  EXPECT_EQ(r.code, 2) << r.out;
  write(d / "dam.toml", "[sweep]\n[sweep.parameters]\n\"dam.height\" = [0.04, 0.08]\n");
  r = run("sweep " + (d / "dam.toml").string() + " --jobs 2 -q --out " + (d / "dam").string() + tiny);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_FALSE(fs::equivalent(d / "dam" / "01_dam.height=0.04" / "sh.nc", d / "dam" / "02_dam.height=0.08" / "sh.nc"));
  // sweep --sh-from twice, given in the other order: each run takes the SH of its own case.
  r = run("sweep " + (d / "dam.toml").string() + " --jobs 2 -q --out " + (d / "dam2").string() + " --sh-from " +
          (d / "dam" / "02_dam.height=0.08").string() + " --sh-from " + (d / "dam" / "01_dam.height=0.04").string() +
          tiny);
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* run : {"01_dam.height=0.04", "02_dam.height=0.08"})
    EXPECT_TRUE(fs::equivalent(d / "dam" / run / "sh.nc", d / "dam2" / run / "sh.nc")) << run;
  // paired --sh-from: a directory of another SH case is not taken; a missing one is bad input.
  r = run("paired --out " + (d / "own").string() + " --sh-from " + (d / "dam" / "01_dam.height=0.04").string() + tiny +
          " --set dam.height=0.06 -v");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("sh: taking"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::equivalent(d / "own" / "sh.nc", d / "dam" / "01_dam.height=0.04" / "sh.nc"));
  r = run("paired --out " + (d / "none").string() + " --sh-from " + (d / "absent").string() + tiny);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--sh-from"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "none" / "dem.nc"));
  fs::remove_all(d);
}

// paired --dem-from and --sh-from: a run of the same DEM (SH) case to a later end time holds this
// run's DEM (SH) in its first records, to the bit (both solvers read their end time only to
// stop); the same case to the same end is hard-linked; another DEM case, or a run that ends too
// early, is not taken and the DEM runs here. sweep --dem-from gives it to each run, which takes
// it only for its own DEM case; sweep --sh-from, the SH's first records to the runs of its case.
TEST(PairedCli, ARunTakesTheFirstRecordsOfALongerRunOfItsDemAndShCases) {
  const fs::path d = fresh_dir("dem_from");
  const std::string to = " --set output.end_time=";
  Result r = run("paired --out " + (d / "long").string() + tiny + to + "0.04 -q");
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("paired --out " + (d / "direct").string() + tiny + " -q");
  ASSERT_EQ(r.code, 0) << r.out;
  r = run("paired --out " + (d / "cut").string() + tiny + " --dem-from " + (d / "long").string() + " --sh-from " +
          (d / "long").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("dem: taking the first"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sh: taking the first"), std::string::npos) << r.out;
  // Apart from what the runs' own clocks and thread counts wrote: the history, dem.nc's `release`
  // (the settling's wall time), sh.nc's `wall_time` and `case` (the SH child's has the paired
  // run's thread split, sh.threads, a key without effect that the stamps ignore).
  for (const auto& [f, own] : {std::pair{"dem.nc", "release"}, std::pair{"sh.nc", "case"}}) {
    EXPECT_EQ(cf::test::first_difference(d / "direct" / f, d / "cut" / f, {"history", own, cf::nc::att_wall_time}), "")
        << f;
    EXPECT_LT(cf::nc::Reader(d / "cut" / f).dim("time"), cf::nc::Reader(d / "long" / f).dim("time")) << f;
  }
  EXPECT_NE(dem_times(d / "cut").find("taken_from = \"../long\""), std::string::npos);
  EXPECT_NE(part_times(d / "cut", "sh").find("taken_from = \"../long\""), std::string::npos);
  r = run("paired --out " + (d / "cut").string() + tiny);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("dem: reusing"), std::string::npos) << r.out;
  r = run("paired --out " + (d / "same").string() + tiny + to + "0.04 -q --dem-from " + (d / "long").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::equivalent(d / "same" / "dem.nc", d / "long" / "dem.nc"));
  for (const std::string& other : {std::string(" --set dem.normal_stiffness=2400"), to + "0.06"}) {
    const fs::path o = d / "other";
    fs::remove_all(o);
    r = run("paired --out " + o.string() + tiny + other + " -v --dem-from " + (d / "long").string());
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("dem: not taking"), std::string::npos) << other << r.out;
    EXPECT_NE(r.out.find("dem: running"), std::string::npos) << other << r.out;
    EXPECT_EQ(dem_times(o).find("taken_from"), std::string::npos) << other;
  }
  write(d / "k.toml", "[sweep]\n[sweep.parameters]\n\"dem.normal_stiffness\" = [1200.0, 2400.0]\n");
  r = run("sweep " + (d / "k.toml").string() + " -q --out " + (d / "k").string() + tiny + " --dem-from " +
          (d / "long").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(cf::test::first_difference(d / "direct" / "dem.nc", d / "k" / "01_dem.normal_stiffness=1200.0" / "dem.nc",
                                       {"history", "case", "release"}),
            "");
  EXPECT_EQ(dem_times(d / "k" / "02_dem.normal_stiffness=2400.0").find("taken_from"), std::string::npos);
  // sweep --sh-from a longer run: the sweep's SH case is that run's, so its first run takes the
  // first records and the second shares them.
  r = run("sweep " + (d / "k.toml").string() + " -q --out " + (d / "ks").string() + tiny + " --sh-from " +
          (d / "long").string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* k : {"01_dem.normal_stiffness=1200.0", "02_dem.normal_stiffness=2400.0"})
    EXPECT_EQ(cf::test::first_difference(d / "direct" / "sh.nc", d / "ks" / k / "sh.nc",
                                         {"history", "case", cf::nc::att_wall_time}),
              "")
        << k;
  EXPECT_NE(part_times(d / "ks" / "01_dem.normal_stiffness=1200.0", "sh").find("taken_from = \"../../long\""),
            std::string::npos);
  r = run("paired --out " + (d / "none").string() + tiny + " --dem-from " + (d / "absent").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--dem-from"), std::string::npos) << r.out;
  r = run("sweep " + (d / "k.toml").string() + " -q --out " + (d / "k2").string() + tiny + " --dem-from " +
          (d / "absent").string());
  EXPECT_EQ(r.code, 2) << r.out;
  fs::remove_all(d);
}
