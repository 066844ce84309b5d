// The netCDF contracts of dem.nc, sh.nc and compare.nc (core/netcdf_dem.hpp, netcdf_sh.hpp,
// netcdf_compare.hpp) and the breakdown-indicator table (compare/fields.hpp): every entry is
// complete, the files the writers produce hold the contract's variables with its dimensions,
// units and long names, the reader takes them back, and docs/compare.md lists the indicators
// of the table (issue 18, items 4 and 5).
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "app/full_case.hpp"
#include "compare/fields.hpp"
#include "compare/inputs.hpp"
#include "compare/run.hpp"
#include "core/netcdf_compare.hpp"
#include "core/netcdf_dem.hpp"
#include "core/netcdf_sh.hpp"
#include "dem/output.hpp"
#include "dem/system.hpp"
#include "savage_hutter/output.hpp"
#include "savage_hutter/settings.hpp"
#include "synthetic.hpp"
#include "tests/support/files.hpp"

namespace cf::compare {
namespace {

namespace fs = std::filesystem;

// A table row whose first cell is a number: "| 4 | ..." (the indicators' bit column).
bool numbered_row(const std::string& line) {
  std::size_t k = 0;
  auto spaces = [&] {
    while (k < line.size() && line[k] == ' ') ++k;
  };
  if (line.empty() || line[k++] != '|') return false;
  spaces();
  const std::size_t digits = k;
  while (k < line.size() && line[k] >= '0' && line[k] <= '9') ++k;
  if (k == digits) return false;
  spaces();
  return k < line.size() && line[k] == '|';
}
using nc::Var;

template <class Range>
std::vector<const Var*> pointers(const Range& r) {
  std::vector<const Var*> v;
  for (const auto& x : r) {
    if constexpr (std::is_pointer_v<std::decay_t<decltype(x)>>)
      v.push_back(x);
    else
      v.push_back(&x);
  }
  return v;
}

// Every entry has a unique name, units, a long name, and dimensions of its file (an
// unlimited `time` first).
void expect_complete(const std::vector<const Var*>& vars, std::span<const std::string_view> dims, const char* file) {
  std::set<std::string_view> names;
  for (const Var* v : vars) {
    SCOPED_TRACE(std::string(file) + " " + std::string(v->name));
    EXPECT_FALSE(v->name.empty());
    EXPECT_TRUE(names.insert(v->name).second) << "declared twice";
    EXPECT_FALSE(v->units.empty());
    EXPECT_FALSE(v->long_name.empty());
    bool first = true;
    for (std::string_view d : v->dims) {
      if (d.empty()) continue;
      EXPECT_NE(std::find(dims.begin(), dims.end(), d), dims.end()) << "dimension " << d << " not in the file";
      if (d == "time") {
        EXPECT_TRUE(first) << "time must be the slowest dimension";
      }
      first = false;
    }
  }
}

TEST(Contracts, EveryEntryHasNameDimensionsUnitsAndLongName) {
  expect_complete(pointers(dem_nc::all), dem_nc::dims, "dem.nc");
  expect_complete(pointers(sh_nc::all), sh_nc::dims, "sh.nc");
  expect_complete(compare_nc::all(), compare_nc::dims, "compare.nc");
  // One name for the unlimited time of every file (the sweep summary reads them alike).
  static_assert(dem_nc::dim_time == compare_nc::dim_time && sh_nc::dim_time == compare_nc::dim_time);
  static_assert(dem_nc::time.name == compare_nc::time.name && sh_nc::time.name == compare_nc::time.name);
}

TEST(Contracts, TheVariablesAddedThisRoundAreDeclared) {
  auto declared = [](const std::vector<const Var*>& vars, std::string_view name, std::string_view units) {
    for (const Var* v : vars)
      if (v->name == name) return v->units == units && v->dims[0] == "time" && v->dims[1].empty();
    return false;
  };
  for (const char* n : {"dam_force_s", "dam_force_y", "dam_force_n"})
    EXPECT_TRUE(declared(pointers(dem_nc::all), n, "N")) << n;
  EXPECT_TRUE(declared(pointers(sh_nc::all), "mass_over_dam", "kg"));
  EXPECT_TRUE(declared(pointers(sh_nc::all), "dam_force_s", "N"));
}

// Each variable of the file is a contract entry, with the entry's type, dimensions, units and
// long name; returns the names found.
std::set<std::string> expect_file_follows(const fs::path& file, const std::vector<const Var*>& contract) {
  const nc::Reader r(file);
  int ncid = -1, nvars = 0;
  EXPECT_EQ(nc_open(file.c_str(), NC_NOWRITE, &ncid), NC_NOERR);
  nc_inq_nvars(ncid, &nvars);
  std::set<std::string> found;
  for (int id = 0; id < nvars; ++id) {
    char name[NC_MAX_NAME + 1] = {};
    nc_type type{};
    nc_inq_varname(ncid, id, name);
    nc_inq_vartype(ncid, id, &type);
    SCOPED_TRACE(file.filename().string() + " " + name);
    found.insert(name);
    const auto it = std::find_if(contract.begin(), contract.end(), [&](const Var* v) { return v->name == name; });
    EXPECT_NE(it, contract.end()) << "written but not in the contract";
    if (it == contract.end()) continue;
    const Var& v = **it;
    EXPECT_EQ(type, v.type);
    std::vector<std::string> dims;
    for (std::string_view d : v.dims)
      if (!d.empty()) dims.emplace_back(d);
    EXPECT_EQ(r.var_dims(name), dims);
    EXPECT_EQ(r.att_text(name, "units"), v.units);
    EXPECT_EQ(r.att_text(name, "long_name"), v.long_name);
    EXPECT_EQ(r.att_text(name, "standard_name"), v.standard_name);
  }
  nc_close(ncid);
  return found;
}

fs::path scratch(const std::string& name) { return test::fresh_dir("contract_" + name); }

TEST(Contracts, DemWriterFollowsTheContractAndTheReaderTakesItBack) {
  const app::FullCase fc = app::load_case("", {});
  const Case& c = fc.base;
  const Chute chute = c.chute_geometry();
  dem::System s;
  s.walls.chute = &chute;
  s.model.dt = 1e-5;
  // Three spheres on the incline, at s = 0.3, 0.32, 0.34 m on the centre line.
  for (int i = 0; i < 3; ++i) {
    const Vec3 x = chute.to_lab(ChutePoint{0.3 + 0.02 * i, 0.0, 0.003});
    s.p.add({x[0], x[1], x[2]}, 0.0025, c.material.density);
  }
  const fs::path dir = scratch("dem"), file = dir / "dem.nc";
  {
    dem::DemOutput out = dem::open_output(file, c, s, false, "three spheres");
    dem::write_record(out, 0, s, c);
    s.time = 0.1;
    dem::write_record(out, 1, s, c);
    out.writer->commit();
  }
  const auto found = expect_file_follows(file, pointers(dem_nc::all));
  for (const Var* v : dem_required) EXPECT_TRUE(found.count(std::string(v->name))) << v->name;
  const DemInput in = open_dem(file, {});
  ASSERT_EQ(in.particles, 3u);
  ASSERT_EQ(in.time.size(), 2u);
  EXPECT_DOUBLE_EQ(in.time[1], 0.1);
  Particles p;
  read_snapshot(in, chute, 1, p);
  ASSERT_EQ(p.s.size(), 3u);
  // Float32 positions of a few tenths of a metre: 1e-6 m is tens of float ulps.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p.s[i], 0.3 + 0.02 * i, 1e-6);
  fs::remove_all(dir);
}

TEST(Contracts, ShWriterFollowsTheContractAndTheReaderTakesItBack) {
  app::FullCase fc = app::load_case("", {"sh.cells_s=40", "sh.cells_y=8"});
  Case& c = fc.base;
  const sh::Settings st = sh::read_settings(c);
  const sh::Solver S = sh::make_solver(c, st);
  const fs::path dir = scratch("sh"), file = dir / "sh.nc";
  {
    auto out = sh::open_output(c, st, S.model, file);
    sh::write_record(*out, c, S);
    out->file.commit();
  }
  const auto found = expect_file_follows(file, pointers(sh_nc::all));
  for (const Var* v : sh_required) EXPECT_TRUE(found.count(std::string(v->name))) << v->name;
  const ShInput in = open_sh(file, {});
  EXPECT_EQ(in.grid.ns(), 40u);
  EXPECT_EQ(in.grid.ny(), 8u);
  ShFields f;
  read_sh(in, 0, f);
  EXPECT_EQ(f.h.size(), 40u * 8u);
  fs::remove_all(dir);
}

TEST(Contracts, CompareWriterWritesExactlyTheContract) {
  const app::FullCase fc = app::load_case("", {});
  const Grid g = app::sh_grid(fc);
  const Chute chute = fc.base.chute_geometry();
  const fs::path dir = scratch("compare");
  const std::vector<double> times{0.0, 0.1};
  std::vector<test::LabParticles> snaps;
  std::vector<test::ShRecord> sh;
  for (std::size_t k = 0; k < times.size(); ++k) {
    test::Block b{0.3, 0.4, -0.04, 0.04, 0.0025, 0.0025, 4, 0.0025};
    snaps.push_back(test::to_lab(chute, test::make_block(chute, b)));
    sh.push_back({std::vector<double>(g.ns() * g.ny(), 0.01), std::vector<double>(g.ns() * g.ny(), 1.0),
                  std::vector<double>(g.ns() * g.ny(), 0.0)});
  }
  test::write_dem_nc(dir / "dem.nc", fc.base, times, snaps);
  test::write_sh_nc(dir / "sh.nc", fc.base, g, times, sh);
  RunOptions o;
  o.out_dir = dir;
  run(dir / "dem.nc", dir / "sh.nc", dir / "compare.nc", {}, o);
  const auto contract = compare_nc::all();
  const auto found = expect_file_follows(dir / "compare.nc", contract);
  for (const Var* v : contract) EXPECT_TRUE(found.count(std::string(v->name))) << v->name << " not written";
  const nc::Reader r(dir / "compare.nc");
  EXPECT_EQ(r.att_text("breakdown", "flag_meanings"), "shape_factor pressure_ratio depth_discrepancy normal_velocity");
  fs::remove_all(dir);
}

// The breakdown bits are the table's: flag_masks 1, 2, 4, 8 and a threshold key each, read
// from [compare] into the member the computation uses.
TEST(Indicators, ThresholdKeysAreTheSettingsTheComputationUses) {
  for (const Indicator& ind : indicators) {
    SCOPED_TRACE(std::string(ind.threshold_key));
    app::FullCase fc = app::load_case("", {fmt::format("compare.{}=0.37", ind.threshold_key)});
    const Settings s = read_settings(fc.base);
    EXPECT_EQ(s.*ind.threshold, 0.37);
  }
}

TEST(Indicators, EachSetsItsOwnBitAboveItsThreshold) {
  Settings s;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < indicator_count; ++k) {
    double q[indicator_count] = {0, 0, 0, 0};
    q[k] = 1.5 * s.*indicators[k].threshold;  // above the threshold (h_scale = 1 below)
    EXPECT_EQ(breakdown_bits(1.0 + q[0], 1.0 + q[1], q[2], 1.0, q[3], s), indicators[k].bit) << indicators[k].name;
  }
  EXPECT_EQ(breakdown_bits(nan, nan, nan, 1.0, nan, s), 0);
}

// docs/compare.md's table under "## Breakdown indicators" has one row per indicator: its bit,
// its name and its threshold key, in the table's order.
TEST(Indicators, DocsListTheTable) {
  std::ifstream in(fs::path(CHUTEFLOW_SOURCE_DIR) / "docs" / "compare.md");
  ASSERT_TRUE(in) << "docs/compare.md";
  std::string line;
  bool section = false;
  std::vector<std::string> rows;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) section = line == "## Breakdown indicators";
    if (section && numbered_row(line)) rows.push_back(line);
  }
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(indicator_count));
  for (int k = 0; k < indicator_count; ++k) {
    const Indicator& ind = indicators[k];
    const std::string prefix = fmt::format("| {} | {} |", static_cast<int>(ind.bit), ind.name);
    EXPECT_EQ(rows[k].rfind(prefix, 0), 0u) << rows[k] << " should start " << prefix;
    EXPECT_NE(rows[k].find(fmt::format("`{}`", ind.threshold_key)), std::string::npos) << rows[k];
  }
  std::ifstream again(fs::path(CHUTEFLOW_SOURCE_DIR) / "docs" / "compare.md");
  std::stringstream text;
  text << again.rdbuf();
  std::vector<int> bits;
  for (const Indicator& ind : indicators) bits.push_back(ind.bit);
  const std::string masks = fmt::format("{}", fmt::join(bits, ", "));
  EXPECT_NE(text.str().find("`flag_masks` " + masks), std::string::npos) << "docs: flag_masks " << masks;
}

}  // namespace
}  // namespace cf::compare
