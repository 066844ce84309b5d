#pragma once
// `chuteflow sh`: the Savage-Hutter simulation of a case (issue: SH solver).
#include "core/case.hpp"
#include "core/run_options.hpp"
#include "savage_hutter/settings.hpp"

namespace cf::sh {

// Runs the case and writes o.out_dir/sh.nc. Honours o.should_stop() (writes what it has and
// returns false); true when the run reached output.end_time. Throws InputError for bad input
// and RunError when the run fails.
bool run(const Case& c, const Settings& s, const RunOptions& o);

}  // namespace cf::sh
