#pragma once
// The subcommands of `chuteflow`, one file each (app/cmd_*.cpp). Each returns the exit code
// and throws InputError (exit 2) or RunError (exit 3).
#include <string>
#include <vector>

#include "core/run_options.hpp"

namespace cf::app {

// Options every command shares.
struct CommonArgs {
  std::string case_path;  // empty: the embedded default case
  std::string out_dir = ".";
  std::vector<std::string> overrides;
  bool verbose = false;
  bool quiet = false;
  bool resume = false;                    // dem: continue from DIR/checkpoint.nc
  bool force = false;                     // paired, sweep: redo finished parts
  std::string emit;                       // sweep: "slurm" writes a job-array script instead of running
  int jobs = 0;                           // sweep: paired runs at once (0: the usable cores / dem.threads)
  std::vector<std::string> fragments;     // --with: case fragments merged before --set (fragment_overrides)
  bool closure = false;                   // paired: a second SH run with the fitted closure
  std::string sh_from;                    // paired: take a finished sh.nc of the same SH case from this run directory
  std::vector<std::string> sh_from_dirs;  // sweep: --sh-from, repeatable; each run takes the first of its SH case
  std::string dem_from;  // paired, sweep: take a finished dem.nc of the same DEM case (or its first records)
  RunOptions run_options() const;
};

// `chuteflow compare [DIR] [--dem FILE] [--sh FILE] [--out FILE|DIR]`.
struct CompareArgs {
  std::string dir;             // DIR: dem.nc and sh.nc in it, compare.nc written there
  std::string dem_file;        // overrides DIR/dem.nc
  std::string sh_file;         // overrides DIR/sh.nc
  bool allow_running = false;  // accept inputs whose status is still "running"
};

int run_check(const CommonArgs& a);
// `chuteflow keys [FILE]` (hidden): the key tables as Markdown, or FILE (docs/case-files.md)
// with its "<!-- keys SECTION -->" blocks regenerated, on stdout.
int run_keys(const std::string& file);
int run_geometry(const CommonArgs& a);
int run_dem(const CommonArgs& a);
int run_sh(const CommonArgs& a);
int run_compare(const CommonArgs& a, const CompareArgs& c);
int run_report(const CommonArgs& a);  // a.out_dir is the run directory
int run_paired(const CommonArgs& a);
int run_sweep(const CommonArgs& a);  // a.case_path is the sweep file
// `chuteflow closure DIR` (docs/closure.md).
int run_closure(const CommonArgs& a, const std::string& dir);

// Make DIR (and parents); InputError if it exists and is not a directory.
void prepare_out_dir(const std::string& dir);
// A command that a later issue provides.
int not_available(const char* name);

}  // namespace cf::app
