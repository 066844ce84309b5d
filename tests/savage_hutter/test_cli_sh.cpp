// `chuteflow sh`: bad input exits 2 naming the key; a short run writes sh.nc with the contract.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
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

}  // namespace

TEST(ShCli, BadInputExitsTwoNamingTheKey) {
  const fs::path d = fresh_dir("bad");
  const std::string out = " --out " + d.string() + " -q";
  struct Bad {
    std::string set, key;
  };
  for (const Bad& b :
       {Bad{"sh.cfl=0.6", "sh.cfl"}, Bad{"sh.cells_s=2", "sh.cells_s"}, Bad{"sh.cells_y=2", "sh.cells_y"},
        Bad{"sh.limiter=koren", "sh.limiter"}, Bad{"material.basal_friction_deg=40", "material.basal_friction_deg"}}) {
    const Result r = run("sh --set " + b.set + out);
    EXPECT_EQ(r.code, 2) << b.set << ": " << r.out;
    EXPECT_NE(r.out.find(b.key), std::string::npos) << b.set << ": " << r.out;
  }
  // An initial file on another grid (10 x 10 cells) than the run's (383 x 220).
  const fs::path f = d / "initial.nc";
  {
    cf::nc::Writer w(f);
    w.dim("s", 10);
    w.dim("y", 10);
    const int vs = w.var({"s", NC_DOUBLE, {"s"}, "m", "s", "", {}, false});
    const int vy = w.var({"y", NC_DOUBLE, {"y"}, "m", "y", "", {}, false});
    const int vh = w.var({"h", NC_DOUBLE, {"y", "s"}, "m", "h", "", {}, false});
    w.end_define();
    std::vector<double> x(10, 0.0), h(100, 0.01);
    w.put(vs, x.data());
    w.put(vy, x.data());
    w.put(vh, h.data());
    w.commit();
  }
  const Result r = run("sh --set sh.initial_file=\"" + f.string() + "\"" + out);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("sh.initial_file"), std::string::npos) << r.out;
  fs::remove_all(d);
}

TEST(ShCli, DefaultCaseWritesTheContract) {
  const fs::path d = fresh_dir("run");
  const Result r =
      run("sh --out " + d.string() +
          " -q --set output.end_time=0.1 --set output.interval=0.05 --set sh.cells_s=96 --set sh.cells_y=55");
  ASSERT_EQ(r.code, 0) << r.out;
  cf::nc::Reader f(d / "sh.nc");
  EXPECT_EQ(f.dim("time"), 3u);  // 0, 0.05, 0.1
  EXPECT_EQ(f.dim("s"), 96u);
  EXPECT_EQ(f.dim("y"), 55u);
  for (const char* v : {"s", "y", "X", "Z"}) EXPECT_TRUE(f.has_var(v)) << v;
  for (const char* v : {"h", "u", "v", "froude"})
    EXPECT_EQ(f.var_dims(v), (std::vector<std::string>{"time", "y", "s"})) << v;
  for (const char* v : {"b", "solid"}) EXPECT_EQ(f.var_dims(v), (std::vector<std::string>{"y", "s"})) << v;
  for (const char* v : {"mass", "mass_outflow", "mass_retained", "front_s", "time_step"})
    EXPECT_EQ(f.var_dims(v), std::vector<std::string>{"time"}) << v;
  ASSERT_NO_FATAL_FAILURE(cf::test::expect_described(f, {"s", "y", "X", "Z", "h", "u", "v", "froude", "b", "mass",
                                                         "mass_outflow", "mass_retained", "front_s", "time_step"}));
  EXPECT_EQ(f.att_text("Conventions"), "CF-1.10");
  const auto mass = f.get_double("mass");
  EXPECT_NEAR(mass[2], mass[0], 1e-12 * mass[0]);  // nothing leaves by 0.1 s
  EXPECT_NEAR(mass[0], 3.644, 0.001);
  // The heap at rest in the cap is not held back by the dam (core's retained region starts at
  // the cap's lower edge), so nothing is retained at t = 0 although the heap is at rest.
  EXPECT_EQ(f.get_double("mass_retained").front(), 0.0);
  fs::remove_all(d);
}
