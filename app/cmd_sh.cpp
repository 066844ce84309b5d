// `chuteflow sh [CASE] --out DIR`: the Savage-Hutter simulation, DIR/sh.nc.
#include "app/commands.hpp"
#include "app/full_case.hpp"
#include "savage_hutter/run.hpp"

namespace cf::app {

int run_sh(const CommonArgs& a) {
  const FullCase fc = load_case(a.case_path, a.overrides);
  prepare_out_dir(a.out_dir);
  const RunOptions o = a.run_options();
  sh::run(fc.base, fc.sh, o);
  o.log.info("wrote {}", (o.out_dir / "sh.nc").string());
  return 0;
}

}  // namespace cf::app
