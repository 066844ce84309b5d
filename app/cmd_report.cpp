// `chuteflow report DIR`: DIR/report.html (self-contained) and DIR/figures/*.png from the
// netCDF files in DIR, by scripts/report.py (app/report_tool.hpp).
#include <fmt/format.h>

#include <filesystem>

#include "app/child.hpp"
#include "app/commands.hpp"
#include "app/report_tool.hpp"
#include "app/run_lock.hpp"
#include "core/error.hpp"

namespace cf::app {

int run_report(const CommonArgs& a) {
  namespace fs = std::filesystem;
  const RunOptions o = a.run_options();
  if (!a.overrides.empty())
    throw InputError("report: --set has no effect here (the report reads the case stored in the files)");
  if (!fs::is_directory(o.out_dir))
    throw InputError(
        fmt::format("report {}: not a directory (a run directory with dem.nc, sh.nc, compare.nc)", o.out_dir.string()));
  const RunLock lock(o.out_dir, "report", "", "");
  const int rc = run_report_script("report", o.out_dir, o.log, o.stop_requested);
  if (rc == exit_interrupted) return rc;
  if (rc != 0) throw RunError(fmt::format("the report script exited with code {}", rc));
  fmt::print("{}\n", (fs::absolute(o.out_dir) / "report.html").lexically_normal().string());
  return exit_ok;
}

}  // namespace cf::app
