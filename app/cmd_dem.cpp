// `chuteflow dem [CASE] [--out DIR] [--set KEY=VALUE] [--resume]`.
#include "app/commands.hpp"
#include "app/full_case.hpp"
#include "core/error.hpp"
#include "dem/run.hpp"

namespace cf::app {

int run_dem(const CommonArgs& a) {
  const FullCase fc = load_case(a.case_path, a.overrides);
  prepare_out_dir(a.out_dir);
  dem::run(fc.base, fc.dem, a.run_options());
  return exit_ok;
}

}  // namespace cf::app
