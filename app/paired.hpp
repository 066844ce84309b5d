#pragma once
// `chuteflow paired`: dem and sh on one case at the same time (child processes of this
// executable, so the pair costs the DEM's time), then compare, then report. Finished parts
// are reused (app/stamp.hpp); an interrupted DEM resumes from DIR/checkpoint.nc.
#include <filesystem>
#include <string>
#include <vector>

#include "app/stamp.hpp"
#include "core/run_options.hpp"

namespace cf::app {

// What to do with each part, decided from the state of DIR (a pure function, tested).
struct PairedPlan {
  bool run_dem = false, resume_dem = false, run_sh = false, run_compare = false, run_report = false;
};

struct PairedState {
  OutputState dem, sh, compare;
  bool checkpoint_matches = false;  // DIR/checkpoint.nc exists and is from this case
  bool compare_newer = false;       // compare.nc is newer than dem.nc and sh.nc
  bool report_newer = false;        // report.html is newer than compare.nc and of this version
};

PairedPlan plan_paired(const PairedState& s, bool force);

struct PairedRequest {
  std::string case_path;               // "" = embedded default
  std::vector<std::string> overrides;  // --set, passed to every child
  std::filesystem::path dir;
  bool report = true;
  bool sh_log = true;    // sh's output to DIR/sh.log (the DEM keeps the terminal)
  bool dem_log = false;  // dem's output to DIR/dem.log
  // After compare: `closure DIR` (DIR/closure.toml), then SH with it in DIR/closure/ (sh.nc,
  // sh.log) and its comparison with the DEM there (compare.nc); docs/closure.md.
  bool closure = false;
  // Another run directory whose sh.nc this run may take instead of running the SH: hard-linked
  // once it is finished there with this run's SH case (app/stamp.hpp), waited for while a run
  // holds that directory's lock; the SH runs here when it is neither.
  std::filesystem::path sh_from;
  // Another run directory whose dem.nc this run takes instead of running the DEM when it is a
  // finished run of the same DEM case to an end time at least this run's: hard-linked, or its
  // first records copied (paired.cpp, dem_prefix). The DEM runs here when it is not.
  std::filesystem::path dem_from;
};

// Make DIR (and parents); InputError naming DIR if it exists and is not a directory.
void ensure_run_dir(const std::filesystem::path& dir);

// Runs what plan_paired says; returns the exit code (0, 2, 3, or exit_interrupted).
int paired_run(const PairedRequest& req, const RunOptions& o);

}  // namespace cf::app

namespace cf {
struct Case;
}

namespace cf::app {

// DIR holds a finished paired run of case c: dem.nc, sh.nc, compare.nc reusable and, when
// `with_report`, report.html newer than compare.nc.
bool paired_complete(const std::filesystem::path& dir, const Case& c, bool with_report);

// DIR/sh.nc is a finished SH run of case c (its status complete, its stamp c's SH case).
bool sh_finished_in(const std::filesystem::path& dir, const Case& c);

// DIR/sh.nc holds case c's SH: a finished SH run of it, or of the same SH case to a later end
// time (its first records are this one's; paired --sh-from takes them).
bool sh_held_in(const std::filesystem::path& dir, const Case& c);

// Put `from` at `to` as a hard link (else a copy), through a temporary and a rename, so that
// `to` is whole or absent; false (and nothing left behind) if neither could be made.
bool link_or_copy(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace cf::app
