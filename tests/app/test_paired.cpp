// The orchestration of `paired` and `sweep` as pure functions: the reuse stamp, the plan,
// the sweep file, the slots, the summary; and child processes (exit codes, stop forwarding).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "app/child.hpp"
#include "app/full_case.hpp"
#include "app/paired.hpp"
#include "app/stamp.hpp"
#include "app/summary.hpp"
#include "app/sweep.hpp"
#include "core/error.hpp"
#include "core/netcdf.hpp"
#include "tests/support/files.hpp"

namespace fs = std::filesystem;
using namespace cf;
using namespace cf::app;

namespace {

using cf::test::fresh_dir;

TomlValue stamp_of(const std::vector<std::string>& overrides) {
  return parse_stamp(load_case("", overrides).base.resolved_text());
}

}  // namespace

TEST(Stamp, EachOutputDependsOnItsSectionsOnly) {
  const Case now = load_case("", {}).base;
  const TomlValue cur = parse_stamp(now.resolved_text());
  // The stored text round-trips to the same case: every output is reusable.
  for (Output o : {Output::dem, Output::sh, Output::compare})
    EXPECT_TRUE(stamp_matches(stamp_of({}), cur, now.raw, stamp_rule(o)));
  const TomlValue sh_changed = stamp_of({"sh.cfl=0.3"});
  EXPECT_TRUE(stamp_matches(sh_changed, cur, now.raw, stamp_rule(Output::dem)));
  EXPECT_FALSE(stamp_matches(sh_changed, cur, now.raw, stamp_rule(Output::sh)));
  EXPECT_TRUE(stamp_matches(sh_changed, cur, now.raw, stamp_rule(Output::compare)));  // via sh.nc
  const TomlValue dem_changed = stamp_of({"dem.normal_stiffness=5000"});
  EXPECT_FALSE(stamp_matches(dem_changed, cur, now.raw, stamp_rule(Output::dem)));
  EXPECT_TRUE(stamp_matches(dem_changed, cur, now.raw, stamp_rule(Output::sh)));
  // A shared key (the dam) invalidates both solvers.
  const TomlValue dam = stamp_of({"dam.height=0.04"});
  EXPECT_FALSE(stamp_matches(dam, cur, now.raw, stamp_rule(Output::dem)));
  EXPECT_FALSE(stamp_matches(dam, cur, now.raw, stamp_rule(Output::sh)));
  EXPECT_NE(stamp_difference(dam, cur, now.raw, stamp_rule(Output::dem)).find("dam.height"), std::string::npos);
  // Thread counts and the wall-time checkpoint interval do not change results.
  EXPECT_TRUE(stamp_matches(stamp_of({"dem.threads=1", "sh.threads=1", "output.checkpoint_interval=5"}), cur, now.raw,
                            stamp_rule(Output::compare)));
}

TEST(Stamp, ARemovedDamAndAnUnresolvedSectionAreSeen) {
  const Case nodam = read_case_file(CHUTEFLOW_SOURCE_DIR "/cases/chiou40_P1_nodam.toml");
  const TomlValue cur = parse_stamp(nodam.resolved_text());
  EXPECT_FALSE(stamp_matches(stamp_of({}), cur, nodam.raw, stamp_rule(Output::sh)));
  // A section this binary does not resolve (here "future"): keys given must equal the stored
  // ones; a stored section at defaults matches a case without it.
  TomlValue stored = stamp_of({});
  stored.as_table()["future"] = TomlTable{{"stations", TomlValue(TomlValue::array_type{0.5, 1.2})}};
  const Case now = load_case("", {}).base;
  const TomlValue now_stamp = parse_stamp(now.resolved_text());
  EXPECT_TRUE(stamp_matches(stored, now_stamp, now.raw, stamp_rule(Output::compare)));
  TomlValue raw = now.raw;
  raw.as_table()["future"] = TomlTable{{"stations", TomlValue(TomlValue::array_type{0.5, 1.3})}};
  EXPECT_FALSE(stamp_matches(stored, now_stamp, raw, stamp_rule(Output::compare)));
  raw.as_table()["future"] = TomlTable{{"stations", TomlValue(TomlValue::array_type{0.5, 1.2})}};
  EXPECT_TRUE(stamp_matches(stored, now_stamp, raw, stamp_rule(Output::compare)));
  // [compare] settings do not touch the solvers' outputs.
  const TomlValue cmp = stamp_of({"compare.width=0.01"});
  EXPECT_TRUE(stamp_matches(cmp, now_stamp, now.raw, stamp_rule(Output::dem)));
  EXPECT_FALSE(stamp_matches(cmp, now_stamp, now.raw, stamp_rule(Output::compare)));
  // Integers and floats that are the same number match (1 vs 1.0 in a case file).
  TomlValue a = TomlTable{{"dem", TomlValue(TomlTable{{"k", TomlValue(1)}})}};
  TomlValue b = TomlTable{{"dem", TomlValue(TomlTable{{"k", TomlValue(1.0)}})}};
  EXPECT_TRUE(stamp_matches(a, b, b, stamp_rule(Output::dem)));
  EXPECT_TRUE(stamp_matches(parse_stamp("not = [toml"), TomlTable{}, TomlTable{}, stamp_rule(Output::dem)));
}

TEST(Stamp, InspectOutputNeedsTheWholeTimeRange) {
  const fs::path d = fresh_dir("inspect");
  const Case c = load_case("", {"output.end_time=0.1"}).base;
  const TomlValue cur = parse_stamp(c.resolved_text());
  auto write = [&](const std::vector<double>& times, const Case& from) {
    nc::Writer w(d / "sh.nc");
    w.dim("time", 0);
    const int t = w.var({"time", NC_DOUBLE, {"time"}, "s", "time", "time", {}, true, false});
    w.standard_attributes(from, "test");
    w.end_define();
    w.put(t, {0}, {times.size()}, times.data());
    w.commit();
  };
  EXPECT_FALSE(inspect_output(d / "sh.nc", Output::sh, cur, c.raw, 0.1).exists);
  write({0.0, 0.02, 0.04}, c);  // stopped early: not reusable
  OutputState s = inspect_output(d / "sh.nc", Output::sh, cur, c.raw, 0.1);
  EXPECT_TRUE(s.exists && s.matches && !s.complete) << s.why;
  write({0.0, 0.05, 0.1}, c);
  EXPECT_TRUE(inspect_output(d / "sh.nc", Output::sh, cur, c.raw, 0.1).reusable());
  write({0.0, 0.05, 0.1}, load_case("", {"output.end_time=0.1", "material.restitution=0.5"}).base);
  s = inspect_output(d / "sh.nc", Output::sh, cur, c.raw, 0.1);
  EXPECT_FALSE(s.reusable());
  EXPECT_NE(s.why.find("material.restitution"), std::string::npos) << s.why;
  fs::remove_all(d);
}

TEST(Paired, PlanReusesFinishedPartsAndResumesTheDem) {
  OutputState ok;
  ok.exists = ok.matches = ok.complete = true;
  PairedState s{ok, ok, ok, false, true, true};
  PairedPlan p = plan_paired(s, false);
  EXPECT_FALSE(p.run_dem || p.run_sh || p.run_compare || p.run_report);
  p = plan_paired(s, true);  // --force redoes everything, never resumes
  EXPECT_TRUE(p.run_dem && p.run_sh && p.run_compare && p.run_report && !p.resume_dem);
  s.dem = OutputState{};  // interrupted DEM with a checkpoint of this case
  s.checkpoint_matches = true;
  p = plan_paired(s, false);
  EXPECT_TRUE(p.run_dem && p.resume_dem && !p.run_sh && p.run_compare && p.run_report);
  s.dem = ok;
  s.compare_newer = false;  // dem.nc redone since compare.nc
  p = plan_paired(s, false);
  EXPECT_TRUE(!p.run_dem && p.run_compare && p.run_report);
  s.compare_newer = true;
  s.report_newer = false;
  p = plan_paired(s, false);
  EXPECT_TRUE(!p.run_compare && p.run_report);
}

TEST(Sweep, ProductAndZipExpandInOrder) {
  const fs::path src = "/tmp/s.toml";
  Sweep s = parse_sweep(R"(
[sweep]
mode = "product"
[sweep.parameters]
"dam.height" = [0.02, 0.04, 0.08]
dem.rolling = ["constraint", "free"]
[set]
"output.end_time" = 0.3
)",
                        src);
  ASSERT_EQ(s.runs.size(), 6u);
  ASSERT_EQ(s.keys, (std::vector<std::string>{"dam.height", "dem.rolling"}));
  EXPECT_EQ(s.runs[0].name, "01_dam.height=0.02_dem.rolling=constraint");
  EXPECT_EQ(s.runs[1].overrides,
            (std::vector<std::string>{"output.end_time=0.3", "dam.height=0.02", "dem.rolling=\"free\""}));
  EXPECT_EQ(s.runs[5].values[0].second, "0.08");
  s = parse_sweep(
      "[sweep]\nmode = \"zip\"\n[sweep.parameters]\n\"dam.height\" = [0.02, 0.04]\n"
      "\"dam.position\" = [0.65, 0.81]\n",
      src);
  ASSERT_EQ(s.runs.size(), 2u);
  EXPECT_EQ(s.runs[1].values[1], (std::pair<std::string, std::string>{"dam.position", "0.81"}));
  validate_sweep(s, {});
}

TEST(Sweep, BadSweepFilesAreInputErrorsNamingTheKey) {
  const fs::path src = "/tmp/bad.toml";
  auto message = [&](const std::string& text) {
    try {
      validate_sweep(parse_sweep(text, src), {});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("[sweep]\n[sweep.parameters]\n\"dam.height\" = []\n").find("dam.height\" is an empty list"),
            std::string::npos);
  EXPECT_NE(message("[sweep]\n[sweep.parameters]\n\"dam.hieght\" = [0.02]\n").find("dam.hieght"), std::string::npos);
  EXPECT_NE(message("[sweep]\nmode = \"grid\"\n[sweep.parameters]\na = [1]\n").find("zip"), std::string::npos);
  EXPECT_NE(message("[sweep]\nmode = \"zip\"\n[sweep.parameters]\n\"dam.height\" = [0.02]\n\"dam.width\" = [0.1, "
                    "0.2]\n")
                .find("must be equal"),
            std::string::npos);
  EXPECT_NE(message("[sweep]\n").find("[sweep.parameters]"), std::string::npos);
  EXPECT_NE(message("bsae = 1\n[sweep]\n[sweep.parameters]\na = [1]\n").find("bsae"), std::string::npos);
  EXPECT_NE(message("base = \"nope.toml\"\n[sweep]\n[sweep.parameters]\na = [1]\n").find("no such case file"),
            std::string::npos);
  EXPECT_NE(message("[sweep]\n[sweep.parameters]\n\"material.restitution\" = [0.5, 1.5]\n").find("restitution"),
            std::string::npos);
}

TEST(Sweep, SlotsCountDemThreads) {
  EXPECT_EQ(sweep_slots(2, 4, 0).jobs, 2);
  EXPECT_EQ(sweep_slots(2, 4, 0).dem_threads, 1);
  EXPECT_EQ(sweep_slots(2, 1, 0).jobs, 1);
  EXPECT_EQ(sweep_slots(2, 1, 0).dem_threads, 2);
  EXPECT_EQ(sweep_slots(2, 4, 2).jobs, 1);
  EXPECT_EQ(sweep_slots(8, 3, 2).jobs, 3);
  EXPECT_EQ(sweep_slots(0, 0, 0).jobs, 1);
  // --jobs: that many at once (no more than the runs), the cores shared among them unless
  // dem.threads is given.
  EXPECT_EQ(sweep_slots(2, 4, 0, 1).jobs, 1);
  EXPECT_EQ(sweep_slots(2, 4, 0, 1).dem_threads, 2);
  EXPECT_EQ(sweep_slots(2, 4, 1, 1).dem_threads, 1);
  EXPECT_EQ(sweep_slots(8, 3, 0, 6).jobs, 3);
  EXPECT_EQ(sweep_slots(8, 3, 0, 6).dem_threads, 2);
  EXPECT_EQ(sweep_slots(2, 4, 2, 4).jobs, 4);  // asked for: more threads than cores, as with dem.threads
  EXPECT_GE(usable_cores(), 1);
}

TEST(Sweep, SummaryHasOneRowPerRunAndTheUnionOfMetrics) {
  std::vector<RunRecord> runs = {
      {"01_a=1", {{"a", "1"}}, "done", "", {{"run_out_dem", 1.5}, {"run_out_sh", 1.25}}},
      {"02_a=2", {{"a", "2"}}, "failed", "exit 3: diverged, at t = 0.1", {{"run_out_sh", 2.0}, {"l1_h_final", 0.5}}},
  };
  EXPECT_EQ(summary_csv({"a"}, runs),
            "run,status,error,a,run_out_dem,run_out_sh,l1_h_final\n"
            "01_a=1,done,,1,1.5,1.25,\n"
            "02_a=2,failed,\"exit 3: diverged, at t = 0.1\",2,,2,0.5\n");
  EXPECT_NE(sweep_manifest("x.toml", "zip", {"a"}, runs).find("status = \"failed\""), std::string::npos);
  const fs::path d = fresh_dir("metrics");
  EXPECT_TRUE(run_metrics(d).empty());  // nothing there: no metrics, no error
  fs::remove_all(d);
}

TEST(Child, ExitCodesAndStopForwarding) {
  std::vector<Child> c = {spawn("true", {"/bin/sh", "-c", "exit 0"}), spawn("three", {"/bin/sh", "-c", "exit 3"})};
  EXPECT_FALSE(wait_all(c, nullptr));
  EXPECT_EQ(c[0].exit_code, 0);
  EXPECT_EQ(c[1].exit_code, 3);
  const fs::path d = fresh_dir("child");
  std::atomic<bool> stop{false};
  std::vector<Child> s = {spawn("sleep", {"/bin/sh", "-c", "echo started; exec sleep 30"}, d / "log")};
  std::thread t([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    stop = true;
  });
  const double t0 = steady_seconds();
  EXPECT_TRUE(wait_all(s, &stop));
  t.join();
  EXPECT_LT(steady_seconds() - t0, 10.0);  // SIGTERM reached the child; it did not sleep 30 s
  EXPECT_EQ(s[0].exit_code, 128 + SIGTERM);
  EXPECT_NE(log_tail(d / "log").find("started"), std::string::npos);
  // A child that ignores SIGTERM is killed after the grace period.
  stop = false;
  std::vector<Child> k = {spawn("stubborn", {"/bin/sh", "-c", "trap '' TERM; exec sleep 30"}, d / "log")};
  std::thread t2([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    stop = true;
  });
  const double t1 = steady_seconds();
  EXPECT_TRUE(wait_all(k, &stop, 0.5));
  t2.join();
  EXPECT_LT(steady_seconds() - t1, 10.0);
  EXPECT_EQ(k[0].exit_code, 128 + SIGKILL);
  EXPECT_THROW(spawn("none", {"/nonexistent/program"}), RunError);
  fs::remove_all(d);
}

// A solver stopped by a signal keeps what it wrote and exits 130, not 0: a caller (paired, a
// script) must not take the run for finished.
TEST(Child, AStoppedSolverExits130AndKeepsItsFiles) {
  const fs::path d = fresh_dir("stopped");
  const std::string exe = CHUTEFLOW_EXE;
  // Twenty particles come to rest within a second, and a run at rest ends early with exit 0
  // (output.stop_at_rest): switched off, so that the child is still running when it is stopped.
  const std::vector<std::string> long_run = {"--set", "output.end_time=1000", "--set", "output.stop_at_rest=false",
                                             "-q"};
  auto argv = [&](const std::string& cmd, std::vector<std::string> extra) {
    std::vector<std::string> a = {exe, cmd, "--out", d.string()};
    a.insert(a.end(), long_run.begin(), long_run.end());
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  // Each is stopped once it is in its time loop (its handler installed): the DEM has written
  // settled.nc, the SH model has its (temporary) sh.nc open; both are then far from t = 1000 s.
  auto has = [&](const std::string& part) {
    for (const auto& e : fs::directory_iterator(d))
      if (e.path().filename().string().find(part) != std::string::npos) return true;
    return false;
  };
  for (const auto& [cmd, extra, started, kept] :
       {std::tuple{std::string("dem"), std::vector<std::string>{"--set", "release.particles=20"}, "settled.nc",
                   "checkpoint.nc"},
        std::tuple{std::string("sh"), std::vector<std::string>{"--set", "sh.cells_s=64", "--set", "sh.cells_y=16"},
                   "sh.nc", "sh.nc"}}) {
    std::atomic<bool> stop{false};
    std::vector<Child> c = {spawn(cmd, argv(cmd, extra), d / (cmd + ".log"))};
    std::thread t([&, started = started] {
      const double t0 = steady_seconds();
      while (!has(started) && steady_seconds() - t0 < 60.0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      stop = true;
    });
    EXPECT_TRUE(wait_all(c, &stop));
    t.join();
    EXPECT_EQ(c[0].exit_code, exit_interrupted) << cmd << ": " << log_tail(d / (cmd + ".log"));
    EXPECT_TRUE(fs::exists(d / kept)) << cmd;
  }
  fs::remove_all(d);
}
