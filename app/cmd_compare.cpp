// `chuteflow compare [DIR] [--dem FILE] [--sh FILE] [--out FILE|DIR]`: the DEM coarse-grained
// onto the SH grid and compared with the SH result (docs/compare.md). The case is the one
// stored in the files; --set may change [compare] keys only.
#include <fmt/format.h>

#include <filesystem>

#include "app/commands.hpp"
#include "app/report_tool.hpp"
#include "app/run_lock.hpp"
#include "compare/run.hpp"
#include "core/error.hpp"

namespace cf::app {

namespace fs = std::filesystem;

int run_compare(const CommonArgs& a, const CompareArgs& c) {
  if (c.dir.empty() && (c.dem_file.empty() || c.sh_file.empty()))
    throw InputError("compare: give the run directory DIR (with dem.nc and sh.nc), or both --dem FILE and --sh FILE");
  if (!c.dir.empty() && !fs::is_directory(c.dir))
    throw InputError(fmt::format("compare {}: {}", c.dir, fs::exists(c.dir) ? "not a directory" : "no such directory"));
  const fs::path dir = c.dir.empty() ? fs::path(".") : fs::path(c.dir);
  const fs::path dem = c.dem_file.empty() ? dir / "dem.nc" : fs::path(c.dem_file);
  const fs::path sh = c.sh_file.empty() ? dir / "sh.nc" : fs::path(c.sh_file);
  // --out: a .nc file, or a directory for compare.nc; by default DIR (or the DEM file's directory).
  fs::path out;
  if (fs::path(a.out_dir).extension() == ".nc") {
    out = a.out_dir;
    if (out.has_parent_path()) prepare_out_dir(out.parent_path().string());
  } else if (a.out_dir != ".") {
    prepare_out_dir(a.out_dir);
    out = fs::path(a.out_dir) / "compare.nc";
  } else {
    out = (c.dir.empty() ? (dem.has_parent_path() ? dem.parent_path() : fs::path(".")) : dir) / "compare.nc";
  }
  for (const auto& f : {dem, sh}) {
    if (!fs::is_regular_file(f)) throw InputError(fmt::format("compare: {}: no such file", f.string()));
    std::error_code ec;
    if (fs::equivalent(f, out, ec))
      throw InputError(fmt::format("compare --out {}: that is the input {}; give another file or directory",
                                   out.string(), f.string()));
  }
  if (!c.allow_running)
    for (const auto& f : {dem, sh}) require_finished_file(f, "compare --allow-running");
  const RunLock lock(out.has_parent_path() ? out.parent_path() : fs::path("."), "compare", "", "");
  compare::run(dem, sh, out, a.overrides, a.run_options());
  return exit_ok;
}

}  // namespace cf::app
