#pragma once
// Shared by the module tests: the CF description every output variable must carry.
#include <gtest/gtest.h>

#include <initializer_list>
#include <string_view>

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

}  // namespace cf::test
