#pragma once
// The full DEM state in a netCDF file, exact (double): DIR/settled.nc (the settled cap, reused
// while the release, material and contact settings are unchanged) and DIR/checkpoint.nc
// (restart). Forces, torques and contact springs are stored too, so a resumed run repeats the
// uninterrupted one bit for bit.
#include <filesystem>
#include <string>

#include "core/case.hpp"
#include "dem/system.hpp"

namespace cf::dem {

struct StateInfo {
  std::string key;       // what the state depends on (compared on reuse)
  long record = 0;       // next output record (checkpoint)
  double wall_time = 0;  // s spent so far
  std::string note;      // e.g. settling statistics
  // Stop at rest (core/rest.hpp): the peak kinetic energy of the records so far, J, and the
  // time since which the rest criterion has held (< 0: it does not).
  double rest_peak = 0.0, rest_since = -1.0;
};

void write_state(const std::filesystem::path& path, const Case& c, const System& s, const StateInfo& info,
                 std::string_view title);
// Reads into s (particles, time, step, removed, cap lift); returns the info. InputError on a
// missing or malformed file.
StateInfo read_state(const std::filesystem::path& path, System& s);
// The key stored with a state: the text of the named sections of the resolved case.
std::string state_key(const Case& c, const std::vector<std::string>& sections,
                      const std::vector<std::string>& skip_keys = {});

}  // namespace cf::dem
