#pragma once
// The sweep's summary: every scalar metric of each run, read from its netCDF files.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace cf::app {

using Metrics = std::vector<std::pair<std::string, double>>;

struct RunRecord {
  std::string name;
  std::vector<std::pair<std::string, std::string>> values;  // swept key, value (TOML text)
  std::string status;                                       // "done", "failed", "not run"
  std::string error;                                        // why it failed
  Metrics metrics;
};

// Every scalar metric of a finished run directory: numeric global attributes of compare.nc
// (run-out, overlap, ...), the final value of each per-time variable of compare.nc
// (<name>_final), of dem.nc (dem_<name>_final) and sh.nc (sh_<name>_final), numeric global
// attributes of dem.nc and sh.nc (dem_<att>, sh_<att>) and the wall times in run_times.toml
// (wall_seconds_<part>). Missing files give fewer metrics, never an error.
Metrics run_metrics(const std::filesystem::path& run_dir);

// CSV text: run, status, error, the swept keys, then the union of the metric names in order of
// first appearance; empty cells where a run lacks a metric. Values with 10 significant digits.
std::string summary_csv(const std::vector<std::string>& keys, const std::vector<RunRecord>& runs);

// DIR/sweep_runs.toml: the swept keys and each run's directory, values and status (read by
// `report.py summary` to draw summary.html).
std::string sweep_manifest(const std::string& source, const std::string& mode, const std::vector<std::string>& keys,
                           const std::vector<RunRecord>& runs);

}  // namespace cf::app
