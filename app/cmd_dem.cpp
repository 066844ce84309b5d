// `chuteflow dem [CASE] [--out DIR] [--set KEY=VALUE] [--resume]`.
#include <fmt/format.h>

#include <filesystem>

#include "app/child.hpp"
#include "app/commands.hpp"
#include "app/full_case.hpp"
#include "app/lammps_run.hpp"
#include "app/run_lock.hpp"
#include "core/error.hpp"
#include "dem/run.hpp"

namespace cf::app {

int run_dem(const CommonArgs& a) {
  const FullCase fc = load_case(a.case_path, a.overrides);
  if (a.resume && !std::filesystem::is_directory(a.out_dir))
    throw InputError(fmt::format("--resume: {}: no such directory (the directory of the run to continue)", a.out_dir));
  prepare_out_dir(a.out_dir);
  const RunLock lock(a.out_dir, "dem", fc.base.name, fc.base.resolved_text());
  // Stopped by a signal: dem.nc and checkpoint.nc are written; 130 tells the caller it is not done.
  const bool done = fc.dem.engine == dem::Engine::lammps ? run_dem_lammps(fc.base, fc.dem, a.run_options())
                                                         : dem::run(fc.base, fc.dem, a.run_options());
  return done ? exit_ok : exit_interrupted;
}

}  // namespace cf::app
