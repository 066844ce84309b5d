#pragma once
// `chuteflow dem`: the discrete-element simulation of a case (issue: DEM solver).
#include <optional>
#include <string>
#include <vector>

#include "core/case.hpp"
#include "core/run_options.hpp"
#include "dem/settings.hpp"
#include "dem/system.hpp"

namespace cf::dem {

// Runs the case and writes o.out_dir/dem.nc (plus settled.nc and checkpoint.nc next to it).
// Honours o.resume and o.should_stop() (checkpoint, then return false). Returns true when the
// run reached output.end_time or came to rest (output.stop_at_rest). Throws InputError for bad input and RunError when
// the run fails (NaN, runaway particle, I/O), after writing what it can.
bool run(const Case& c, const Settings& s, const RunOptions& o);

// Shared with the LAMMPS engine (dem/lammps/): what a checkpoint depends on; the released state
// at t = 0 (particles file, DIR/settled.nc, or a fresh settling), returning its description
// (none when a signal stopped the settling);
// the step of each output record.
std::string run_key(const Case& c);
std::optional<std::string> release(const Case& c, const Settings& st, const Chute& chute, System& s,
                                   const RunOptions& o);
std::vector<long> record_steps(const Case& c, double dt);

}  // namespace cf::dem
