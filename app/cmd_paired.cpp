// `chuteflow paired [CASE] --out DIR`: dem and sh at the same time, then compare and report
// (app/paired.hpp); with --closure the second SH run with the fitted closure. Prints the path of
// DIR/report.html.
#include "app/commands.hpp"
#include "app/paired.hpp"

namespace cf::app {

int run_paired(const CommonArgs& a) {
  PairedRequest req;
  req.case_path = a.case_path;
  req.overrides = a.overrides;
  req.dir = a.out_dir;
  req.closure = a.closure;
  req.sh_from = a.sh_from;
  req.dem_from = a.dem_from;
  return paired_run(req, a.run_options());
}

}  // namespace cf::app
