#pragma once
// The subcommands of `chuteflow`. Each returns the process exit code.
#include <string>
#include <vector>

#include "core/run_options.hpp"

namespace cf::app {

struct CommonArgs {
  std::string case_path;  // empty: the embedded default case
  std::string out_dir = ".";
  std::vector<std::string> overrides;
  bool verbose = false;
  bool quiet = false;
  RunOptions run_options() const;
};

int run_check(const CommonArgs& a);
int run_geometry(const CommonArgs& a);

}  // namespace cf::app
