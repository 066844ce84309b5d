// `chuteflow sweep SWEEP.toml --out DIR` (app/sweep.hpp).
#include <fmt/format.h>

#include "app/commands.hpp"
#include "app/sweep.hpp"
#include "core/error.hpp"

namespace cf::app {

int run_sweep(const CommonArgs& a) {
  if (a.case_path.empty())
    throw InputError("sweep: give the sweep file, e.g. chuteflow sweep cases/sweeps/dam_height.toml");
  const Sweep s = read_sweep_file(a.case_path);
  if (a.emit == "slurm") {
    const auto script = sweep_emit_slurm(s, a.out_dir, a.overrides);
    fmt::print("{}\n", script.string());
    return exit_ok;
  }
  const std::vector<std::filesystem::path> sh_from(a.sh_from_dirs.begin(), a.sh_from_dirs.end());
  return sweep_run(s, a.out_dir, a.overrides, a.run_options(), a.jobs, sh_from, a.dem_from);
}

}  // namespace cf::app
