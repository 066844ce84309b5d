#pragma once
// Shared by the module tests: the CF description every output variable must carry, and the
// first difference between two netCDF files.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "core/netcdf.hpp"

namespace cf::test {

// Each variable is in the file, with units and a long_name (CF-1.10). Stops at the first
// missing variable: call it inside ASSERT_NO_FATAL_FAILURE to stop the test there too.
inline void expect_described(const nc::Reader& r, std::initializer_list<std::string_view> names) {
  for (std::string_view v : names) {
    ASSERT_TRUE(r.has_var(v)) << v;
    EXPECT_FALSE(r.att_text(v, "units").empty()) << v;
    EXPECT_FALSE(r.att_text(v, "long_name").empty()) << v;
  }
}

// The attributes of varid (NC_GLOBAL or a variable) as "name type = bytes" lines, in the
// file's order.
inline std::vector<std::string> attribute_lines(int ncid, int varid) {
  std::vector<std::string> out;
  int n = 0;
  nc_inq_varnatts(ncid, varid, &n);
  for (int k = 0; k < n; ++k) {
    char name[NC_MAX_NAME + 1];
    nc_inq_attname(ncid, varid, k, name);
    nc_type type = NC_NAT;
    std::size_t len = 0, size = 0;
    nc_inq_att(ncid, varid, name, &type, &len);
    nc_inq_type(ncid, type, nullptr, &size);
    std::string bytes(len * size, '\0');
    nc_get_att(ncid, varid, name, bytes.data());
    out.push_back(fmt::format("{} {} = {}", name, static_cast<int>(type), bytes));
  }
  return out;
}

// The first difference between two netCDF files of atomic types, "" if none: dimensions,
// variables (name, type, dimensions, every value to the bit, fill values included) and the
// attributes in their order (or in any order), except the global attributes named in `skip`
// (e.g. history).
inline std::string first_difference(const std::filesystem::path& a, const std::filesystem::path& b,
                                    std::initializer_list<std::string_view> skip = {}, bool attribute_order = true) {
  int fa = -1, fb = -1;
  if (nc_open(a.c_str(), NC_NOWRITE, &fa) != NC_NOERR) return "cannot open " + a.string();
  if (nc_open(b.c_str(), NC_NOWRITE, &fb) != NC_NOERR) {
    nc_close(fa);
    return "cannot open " + b.string();
  }
  auto describe = [](int f) {
    std::vector<std::string> out;
    int ndims = 0, nvars = 0;
    nc_inq_ndims(f, &ndims);
    nc_inq_nvars(f, &nvars);
    for (int d = 0; d < ndims; ++d) {
      char name[NC_MAX_NAME + 1];
      std::size_t len = 0;
      nc_inq_dim(f, d, name, &len);
      out.push_back(fmt::format("dimension {} = {}", name, len));
    }
    for (int v = 0; v < nvars; ++v) {
      char name[NC_MAX_NAME + 1];
      nc_type type = NC_NAT;
      int nd = 0;
      int dims[NC_MAX_VAR_DIMS];
      nc_inq_var(f, v, name, &type, &nd, dims, nullptr);
      std::size_t count = 1, size = 0;
      std::string shape;
      for (int d = 0; d < nd; ++d) {
        std::size_t len = 0;
        nc_inq_dimlen(f, dims[d], &len);
        count *= len;
        shape += fmt::format(" {}", len);
      }
      nc_inq_type(f, type, nullptr, &size);
      std::string values(count * size, '\0');
      if (count > 0) nc_get_var(f, v, values.data());
      out.push_back(fmt::format("variable {} {} [{} ] values {}", name, static_cast<int>(type), shape,
                                std::hash<std::string>{}(values)));
      for (auto& line : attribute_lines(f, v)) out.push_back(fmt::format("  {}:{}", name, line));
    }
    for (auto& line : attribute_lines(f, NC_GLOBAL)) out.push_back(":" + line);
    return out;
  };
  std::vector<std::string> da = describe(fa), db = describe(fb);
  nc_close(fa);
  nc_close(fb);
  auto skipped = [&](std::vector<std::string>& lines) {
    std::erase_if(lines, [&](const std::string& l) {
      return std::any_of(skip.begin(), skip.end(),
                         [&](std::string_view s) { return l.rfind(fmt::format(":{} ", s), 0) == 0; });
    });
  };
  skipped(da);
  skipped(db);
  if (!attribute_order) {
    std::sort(da.begin(), da.end());
    std::sort(db.begin(), db.end());
  }
  for (std::size_t k = 0; k < std::max(da.size(), db.size()); ++k) {
    const std::string x = k < da.size() ? da[k] : "(nothing)", y = k < db.size() ? db[k] : "(nothing)";
    if (x != y) return fmt::format("line {}: {} | {}", k, x.substr(0, 200), y.substr(0, 200));
  }
  return "";
}

}  // namespace cf::test
