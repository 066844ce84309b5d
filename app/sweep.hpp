#pragma once
// `chuteflow sweep SWEEP.toml --out DIR`: paired runs over lists of case keys.
//
//   base = "../chiou45_P2_h80.toml"   # relative to the sweep file; absent: the default case
//   [sweep]
//   mode = "product"                  # or "zip" (lists of equal length, taken together)
//   [sweep.parameters]
//   "dam.height" = [0.02, 0.04, 0.08]
//   [set]                             # fixed overrides for every run
//   "output.end_time" = 2.0
//
// Each run is a `chuteflow paired` child in DIR/<NN>_<key>=<value>...; finished runs are
// skipped, unfinished or broken ones (re)done. DIR/summary.csv has one row per run and every
// scalar metric; DIR/summary.html plots each metric against each swept parameter.
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/case.hpp"
#include "core/run_options.hpp"

namespace cf::app {

struct SweepRun {
  std::string name;                                         // directory name in DIR
  std::vector<std::pair<std::string, std::string>> values;  // swept key, value as TOML text
  std::vector<std::string> overrides;                       // [set] then swept, as key=value
};

struct Sweep {
  std::filesystem::path source;  // the sweep file
  std::filesystem::path base;    // "" = the embedded default case
  std::string mode;              // "product" | "zip"
  std::vector<std::string> keys;
  std::vector<SweepRun> runs;
};

// Parse and expand (pure; InputError naming `source` and the key on bad input). Does not
// check the keys against the case: validate_sweep does.
Sweep parse_sweep(std::string_view text, const std::filesystem::path& source);
Sweep read_sweep_file(const std::filesystem::path& path);
// Load every run's case (base + overrides): an unknown key or bad value is an InputError.
void validate_sweep(const Sweep& s, const std::vector<std::string>& cli_overrides);

// How many paired runs at once and how many DEM threads each, on `cores` cores.
// dem_threads_requested: dem.threads given in the sweep (0 = not given); jobs_requested: --jobs
// (0 = not given).
struct SweepSlots {
  int jobs = 1;
  int dem_threads = 1;
};
SweepSlots sweep_slots(int cores, std::size_t runs, long dem_threads_requested, int jobs_requested = 0);
// The cores this process may run on (its CPU affinity: a batch system's allocation, taskset),
// at least 1.
int usable_cores();

// The file name a value takes in a run directory name ([A-Za-z0-9.+-], others '_').
std::string name_part(std::string_view text);

// The `chuteflow paired` command line of one run in `dir` (this executable first); `sh_from` and
// `dem_from`, if not empty, the run directories whose SH and DEM it takes (paired --sh-from,
// --dem-from).
std::vector<std::string> paired_argv(const Sweep& s, const SweepRun& run, const std::filesystem::path& dir,
                                     const std::vector<std::string>& cli, int dem_threads, bool force,
                                     const std::filesystem::path& sh_from = {},
                                     const std::filesystem::path& dem_from = {});

// Per run, the first earlier run with the same SH case (every section but [dem] and [compare],
// app/stamp.hpp), or -1: a sweep over [dem] keys runs the SH once and the other runs take it.
std::vector<long> shared_sh_runs(const std::vector<Case>& cases);

// jobs: paired runs at once (0: usable_cores() / dem.threads, one DEM thread each by default).
// sh_from: run directories (of another sweep or run) whose SH the first run of each SH case may
// take (paired --sh-from), the first that holds its case; the later runs of that case take the
// first's. dem_from: a run directory whose finished DEM each run takes if it is of that run's DEM
// case (paired --dem-from). DIR/sweep_runs.toml is rewritten as runs start ("running") and end,
// so that it says at any time which runs are done, running or not started.
int sweep_run(const Sweep& s, const std::filesystem::path& dir, const std::vector<std::string>& cli_overrides,
              const RunOptions& o, int jobs = 0, const std::vector<std::filesystem::path>& sh_from = {},
              const std::filesystem::path& dem_from = {});

// `--emit slurm`: DIR/sweep.slurm, a Slurm job array of one `chuteflow paired` run per task into
// the same DIR/<run> directories (app/sweep_slurm.cpp); `chuteflow sweep` afterwards skips the
// finished runs and writes summary.csv as always. Returns the script's path.
std::filesystem::path sweep_emit_slurm(const Sweep& s, const std::filesystem::path& dir,
                                       const std::vector<std::string>& cli_overrides);

}  // namespace cf::app
