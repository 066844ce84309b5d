// `chuteflow closure DIR`: the Pouliquen-Forterre law fitted to DIR/compare.nc's DEM basal
// friction, the measured K and alpha (closure/run.hpp, docs/closure.md); DIR/closure.toml,
// DIR/closure.nc and the figures DIR/figures/closure_*.png.
#include <fmt/format.h>

#include <filesystem>

#include "app/child.hpp"
#include "app/commands.hpp"
#include "app/report_tool.hpp"
#include "app/run_lock.hpp"
#include "closure/run.hpp"
#include "core/error.hpp"

namespace cf::app {

namespace fs = std::filesystem;

int run_closure(const CommonArgs& a, const std::string& dir) {
  if (dir.empty()) throw InputError("closure: give the run directory DIR (with compare.nc)");
  if (!fs::is_directory(dir))
    throw InputError(fmt::format("closure {}: {}", dir, fs::exists(dir) ? "not a directory" : "no such directory"));
  const fs::path compare = fs::path(dir) / "compare.nc";
  if (!fs::is_regular_file(compare))
    throw InputError(fmt::format("closure: {}: {} (run `chuteflow compare {}` first)", compare.string(),
                                 fs::exists(compare) ? "not a file" : "no such file", dir));
  require_finished_file(compare);
  const RunOptions o = a.run_options();
  {
    const RunLock lock(dir, "closure", "", "");
    closure::run(dir, o);
  }
  const int rc = run_report_script("closure", dir, o.log, o.stop_requested);
  if (rc == exit_interrupted) return rc;
  if (rc != 0) throw RunError(fmt::format("the closure figures (scripts/report.py closure) exited with code {}", rc));
  return exit_ok;
}

}  // namespace cf::app
