// The netCDF layer: atomic writes, CF attributes, and geometry.nc's contract names.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "app/full_case.hpp"
#include "core/error.hpp"
#include "core/geometry_output.hpp"
#include "core/netcdf.hpp"
#include "tests/support/files.hpp"
#include "tests/support/netcdf.hpp"

using namespace cf;
namespace fs = std::filesystem;

namespace {
using cf::test::TempDir;
}  // namespace

TEST(NetCDF, AbandonedWriterLeavesNothing) {
  const TempDir d("abandon");
  {
    nc::Writer w(d / "out.nc");
    w.dim("x", 3);
  }
  EXPECT_TRUE(fs::is_empty(d));
}

TEST(NetCDF, CommitRenamesAndKeepsAnOldFileUntilThen) {
  const TempDir d("commit");
  nc::write_text_atomic(d / "out.nc", "old");
  {
    nc::Writer w(d / "out.nc");
    w.dim("x", 2);
    const int v = w.var({"x", NC_DOUBLE, {"x"}, "m", "a coordinate", "", {}, false});
    w.end_define();
    const double data[2] = {1, 2};
    w.put(v, data);
    EXPECT_EQ(fs::file_size(d / "out.nc"), 3u);  // the old file is intact while writing
    w.commit();
  }
  nc::Reader r(d / "out.nc");
  EXPECT_EQ(r.get_double("x")[1], 2.0);
  EXPECT_EQ(r.att_text("x", "units"), "m");
}

TEST(NetCDF, GeometryFileHasTheContractNames) {
  const app::FullCase fc = app::load_case("", {"sh.cells_s=100", "sh.cells_y=20"});
  const TempDir d("geometry");
  write_geometry(fc.base, app::sh_grid(fc), d / "geometry.nc");
  nc::Reader r(d / "geometry.nc");
  EXPECT_EQ(r.dim("s"), 100u);
  EXPECT_EQ(r.dim("y"), 20u);
  ASSERT_NO_FATAL_FAILURE(cf::test::expect_described(r, {"s", "y", "X", "Z", "zeta", "kappa", "dam_mask"}));
  EXPECT_EQ(r.var_dims("dam_mask"), (std::vector<std::string>{"y", "s"}));
  EXPECT_EQ(r.att_text("Conventions"), "CF-1.10");
  EXPECT_NE(r.att_text("source").find("chuteflow"), std::string::npos);
  // The stored case reads back as the same case.
  const app::FullCase again = app::complete_case(read_case_text(r.att_text("case"), "geometry.nc"));
  EXPECT_EQ(again.base.resolved_text(), fc.base.resolved_text());
  // The dam mask covers the dam's footprint: 160 mm x 10 mm is about 3 x 1 cells here.
  const auto mask = r.get_double("dam_mask");
  double cells = 0;
  for (double m : mask) cells += m;
  EXPECT_GE(cells, 1);
  EXPECT_LE(cells, 8);
  const auto kappa = r.get_double("kappa");
  const auto s = r.get_double("s");
  for (size_t i = 0; i < s.size(); ++i)
    if (s[i] > 0.94 && s[i] < 1.07) {
      EXPECT_NEAR(kappa[i], 1.0 / 0.20985, 0.01);
    }
}

TEST(NetCDF, ReaderErrorsAreInputErrors) {
  EXPECT_THROW(nc::Reader("/nonexistent.nc"), InputError);
  const TempDir d("reader");
  nc::write_text_atomic(d / "not.nc", "plain text");
  EXPECT_THROW(nc::Reader(d / "not.nc"), InputError);
}
