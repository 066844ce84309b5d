#pragma once
// Reuse of finished outputs. Every output stores the resolved case it was made from (its
// `case` attribute, TOML text). An output is reused when that stored case matches the current
// resolved case in the sections the output depends on:
//   dem.nc     every section but [sh] and [compare]
//   sh.nc      every section but [dem] and [compare]
//   compare.nc the shared sections and [compare] (the case it stores); the solver sections
//              are covered by dem.nc and sh.nc, which must be older than compare.nc
// Keys that do not change results (changes_results = false in their key table, core/keys.hpp:
// thread counts, the wall-time checkpoint interval, dem.max_speed) are ignored everywhere, so a sweep (one DEM thread
// per run) reuses a paired run's outputs.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/toml_value.hpp"

namespace cf::app {

enum class Output { dem, sh, compare };

struct StampRule {
  std::vector<std::string> ignored_sections;
  std::vector<std::string> ignored_keys;  // "section.key"
};

StampRule stamp_rule(Output o);
// The rule for an output whose records may begin those of a run of the same case to another end
// time (a checkpoint to resume, another run's records to take): stamp_rule without
// output.end_time, which the solvers read only to stop.
StampRule prefix_stamp_rule(Output o);

// Parse a stored `case` attribute; an unparsable text parses to an empty table.
TomlValue parse_stamp(std::string_view text);

// True when `stored` (the case in an output) matches the current case. `current_resolved` is
// the current resolved case; `current_raw` the case as given, used for sections this binary
// does not resolve (there, every key given must equal the stored value; keys not given are
// assumed to be at the default the writer stored).
bool stamp_matches(const TomlValue& stored, const TomlValue& current_resolved, const TomlValue& current_raw,
                   const StampRule& rule);

// The first difference found, "" when they match (for log messages).
std::string stamp_difference(const TomlValue& stored, const TomlValue& current_resolved, const TomlValue& current_raw,
                             const StampRule& rule);

// A solver output is complete when its last time is within this of output.end_time, s.
inline constexpr double completion_tolerance = 1e-3;

struct OutputState {
  bool exists = false;
  bool matches = false;   // stamp matches
  bool complete = false;  // last `time` record reaches output.end_time
  std::string why;        // why it is not reusable
  bool reusable() const { return exists && matches && complete; }
};

// Inspect a finished output file (never throws: unreadable files are not reusable).
OutputState inspect_output(const std::filesystem::path& file, Output kind, const TomlValue& current_resolved,
                           const TomlValue& current_raw, double end_time);

}  // namespace cf::app
