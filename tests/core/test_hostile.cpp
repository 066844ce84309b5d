// Hostile but realistic input (issue 25, items 2, 3, 7, 9, 10): each is refused at once with
// exit 2 and a message naming the file or the key, never a crash, a silent clamp or a run
// that does nothing.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "app/full_case.hpp"
#include "app/stamp.hpp"
#include "core/case.hpp"
#include "core/error.hpp"
#include "errors.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/files.hpp"

using namespace cf;
namespace fs = std::filesystem;

namespace {

using cf::test::fresh_dir;

using test::error_of;

std::string deep(int depth, bool table) {
  std::string s;
  for (int i = 0; i < depth; ++i) s += table ? "{a = " : "[";
  s += "1";
  for (int i = 0; i < depth; ++i) s += table ? "}" : "]";
  return s;
}

using Outcome = cf::test::CliResult;

// At most 120 s (a hang exits 124).
Outcome run(const std::string& args) {
  return cf::test::run_shell("timeout 120 " + std::string(CHUTEFLOW_EXE) + " " + args);
}

}  // namespace

// Item 2: toml11's parser recurses per level; 4,000 inline tables or 10,000 arrays overflowed
// its stack (exit 139) from a case file, a --set value, or the case stored in dem.nc.
TEST(Hostile, DeepNestingIsRefusedBeforeParsing) {
  for (const auto& [depth, table] : {std::pair{4000, true}, std::pair{10000, false}}) {
    const std::string value = deep(depth, table);
    try {
      read_case_text("name = \"x\"\n[dem]\nx = " + value + "\n", "deep.toml");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("deep.toml: arrays and inline tables nested"), std::string::npos)
          << e.what();
    }
    EXPECT_NE(error_of({"dem.x=" + value}).find("--set dem.x: arrays and inline tables nested"), std::string::npos);
    // compare reads the case attribute of dem.nc with read_case_text; paired with parse_stamp.
    try {
      read_case_text("x = " + value, "run/dem.nc (attribute case)");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("run/dem.nc (attribute case)"), std::string::npos);
    }
    EXPECT_TRUE(app::parse_stamp("x = " + value).as_table().empty());
  }
  // Brackets inside strings and comments are not nesting; 64 levels are still read.
  EXPECT_EQ(toml_nesting("a = \"[[[[\" # {{{{\nb = '[[[['\nc = \"\"\"\n[[[[\"\"\"\n"), 0u);
  EXPECT_NO_THROW(parse_toml("a = " + deep(static_cast<int>(max_toml_nesting), false), "ok.toml"));
  const fs::path d = fresh_dir("deep");
  std::ofstream(d / "deep.toml") << "[dem]\nx = " << deep(4000, true) << "\n";
  const Outcome r = run("check " + (d / "deep.toml").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("deep.toml: arrays and inline tables nested 4000 deep"), std::string::npos) << r.out;
  fs::remove_all(d);
}

// Item 3: values at the edge of the doubles ran and exited 0 with empty or meaningless output.
TEST(Hostile, EveryNumberHasAPhysicalRange) {
  // 1e999 was read as 1.8e308.
  EXPECT_NE(error_of({"output.end_time=1e999"}).find("beyond the range of a double"), std::string::npos);
  EXPECT_NE(error_of({"output.end_time=1e308"}).find("--set output.end_time"), std::string::npos);
  EXPECT_NE(error_of({"material.density=1e308"}).find("--set material.density"), std::string::npos);
  EXPECT_NE(error_of({"dem.normal_stiffness=1e-300"}).find("--set dem.normal_stiffness"), std::string::npos);
  EXPECT_NE(error_of({"dem.time_step_fraction=1e-300"}).find("--set dem.time_step_fraction"), std::string::npos);
  // A given step that leaves more steps than can run, or fewer than one.
  const std::string tiny = error_of({"dem.time_step=1e-300"});
  EXPECT_NE(tiny.find("--set dem.time_step"), std::string::npos) << tiny;
  EXPECT_NE(tiny.find("DEM steps"), std::string::npos) << tiny;
  const std::string none = error_of({"output.end_time=1e-9", "output.interval=1e-9", "output.snapshot_times=[]"});
  EXPECT_NE(none.find("DEM steps"), std::string::npos) << none;
  // A record interval that would allocate 1e306 output times.
  EXPECT_NE(error_of({"output.interval=1e-300"}).find("output records"), std::string::npos);
  // The default case is inside every range.
  EXPECT_EQ(error_of({}), "");
}

TEST(Hostile, MemoryIsEstimatedAndWhatCannotFitRefused) {
  const app::FullCase fc = app::load_case("", {});
  const app::MemoryEstimate m = app::memory_estimate(fc);
  // 18,500 particles and 383 x 220 cells: tens of MB, far below any machine.
  EXPECT_GT(m.dem, 1e6);
  EXPECT_LT(m.dem, 1e9);
  EXPECT_GT(m.sh, 1e6);
  EXPECT_LT(m.sh, 1e9);
  EXPECT_GT(app::machine_memory(), 1e8);
  // 1e10 cells (at least 80 GB for h alone) passed check and died with std::bad_alloc.
  const std::string grid = error_of({"sh.cells_s=100000", "sh.cells_y=100000"});
  EXPECT_NE(grid.find("--set sh.cells_s"), std::string::npos) << grid;
  EXPECT_NE(grid.find("GB"), std::string::npos) << grid;
  const Outcome r = run("check --set sh.cells_s=100000 --set sh.cells_y=100000");
  EXPECT_EQ(r.code, 2) << r.out;
  const Outcome ok = run("check");
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_NE(ok.out.find("memory"), std::string::npos) << ok.out;
}

// Item 7: an unwritable --out was found after the settling (exit 3), an SH grid too large
// after the allocation.
TEST(Hostile, BadOutputDirectoryAndHugeGridAreFoundAtOnce) {
  // /proc/self is a directory in which nobody, root included, can create a file.
  const Outcome dem = run("dem --out /proc/self --set release.particles=300");
  EXPECT_EQ(dem.code, 2) << dem.out;
  EXPECT_NE(dem.out.find("--out /proc/self: cannot write"), std::string::npos) << dem.out;
  EXPECT_EQ(dem.out.find("settled"), std::string::npos) << dem.out;  // before any work
  const fs::path d = fresh_dir("huge-grid");
  const Outcome sh = run("sh --out " + d.string() + " --set sh.cells_s=100000 --set sh.cells_y=100000");
  EXPECT_EQ(sh.code, 2) << sh.out;
  EXPECT_NE(sh.out.find("sh.cells_s"), std::string::npos) << sh.out;
  fs::remove_all(d);
}

// Item 9: messages that blamed the wrong thing or hid a clamp.
TEST(Hostile, MessagesNameTheRealCause) {
  const fs::path d = fresh_dir("dir-case");
  const Outcome dir = run("check " + d.string());
  EXPECT_EQ(dir.code, 2);
  EXPECT_NE(dir.out.find("is a directory"), std::string::npos) << dir.out;
  fs::remove_all(d);
  // A huge width blamed "sh.cells_y = (missing)".
  const std::string width = error_of({"chute.width=1e308"});
  EXPECT_NE(width.find("--set chute.width"), std::string::npos) << width;
  // A 20-digit count was clamped to 9223372036854775807 silently.
  const std::string count = error_of({"release.particles=99999999999999999999"});
  EXPECT_NE(count.find("beyond the range of a 64-bit integer"), std::string::npos) << count;
  // "(0 chooses 1e+300 s)": the automatic step is the fraction of the contact time, 0.1 t_c =
  // 0.1 pi sqrt(m*/k_n) = 6.3e-05 s for the 4 mm spheres at 1200 N/m.
  const std::string step = error_of({"dem.time_step=0.5"});
  EXPECT_EQ(step.find("0 chooses 0.5"), std::string::npos) << step;
  EXPECT_NE(step.find("0 chooses 6.32e-05"), std::string::npos) << step;
  EXPECT_NE(error_of({"dem.time_step=1e300"}).find("--set dem.time_step"), std::string::npos);
  // A max_speed stop blamed "the contact stiffness or time step".
  const fs::path out = fresh_dir("max-speed");
  const Outcome stop = run("dem --out " + out.string() +
                           " --set release.particles=50 --set dem.max_speed=1e-6 --set output.end_time=0.01");
  EXPECT_EQ(stop.code, 3) << stop.out;
  EXPECT_NE(stop.out.find("faster than dem.max_speed = 1e-06 m/s"), std::string::npos) << stop.out;
  fs::remove_all(out);
}

// Item 10: a --set value with a line break was cut at it silently.
TEST(Hostile, SetValueWithALineBreakIsRefused) {
  const std::string e = error_of({"output.end_time=0.3\ninterval = 0.1"});
  EXPECT_NE(e.find("--set output.end_time: the value holds a line break"), std::string::npos) << e;
  EXPECT_NE(error_of({"name=\"a\rb\""}).find("line break"), std::string::npos);
}
