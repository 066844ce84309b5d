#pragma once
// Reading dem.nc and sh.nc against their output contracts (docs/compare.md): the case stored
// in each file's `case` attribute, the geometry check between them, the time matching, and
// one snapshot at a time.
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "compare/coarse_grain.hpp"
#include "compare/fields.hpp"
#include "compare/settings.hpp"
#include "core/case.hpp"
#include "core/grid.hpp"
#include "core/netcdf.hpp"
#include "core/netcdf_dem.hpp"
#include "core/netcdf_sh.hpp"

namespace cf::compare {

// The variables of the files' contracts (core/netcdf_dem.hpp, core/netcdf_sh.hpp) that the
// comparison reads; a missing one is an InputError naming it.
inline constexpr const nc::Var* dem_required[] = {&dem_nc::time,
                                                  &dem_nc::mass,
                                                  &dem_nc::diameter,
                                                  &dem_nc::x,
                                                  &dem_nc::y,
                                                  &dem_nc::z,
                                                  &dem_nc::u,
                                                  &dem_nc::v,
                                                  &dem_nc::w,
                                                  &dem_nc::base_force_s,
                                                  &dem_nc::base_force_y,
                                                  &dem_nc::base_force_n,
                                                  &dem_nc::active,
                                                  &dem_nc::mass_retained,
                                                  &dem_nc::front_s};
inline constexpr const nc::Var* sh_required[] = {&sh_nc::time, &grid_nc::s, &grid_nc::y,           &sh_nc::h,
                                                 &sh_nc::u,    &sh_nc::v,   &sh_nc::mass_retained, &sh_nc::front_s};
void require_variables(const nc::Reader& f, std::span<const nc::Var* const> vars, std::string_view what);

// The case stored in a file, with `compare.*` overrides (others are an InputError: the case
// of a result cannot be changed after the run).
Case stored_case(const nc::Reader& f, const std::vector<std::string>& overrides);
// InputError unless both cases have the same chute and dam; names every differing key.
void check_same_geometry(const Case& dem, const Case& sh, const std::string& dem_name, const std::string& sh_name);

struct DemInput {
  std::unique_ptr<nc::Reader> file;
  Case kase;
  std::vector<double> time, mass, radius, mass_retained, front_s;
  std::size_t particles = 0;
  bool at_rest = false;      // the run ended at rest (global attribute stop_reason): held beyond its end
  bool interrupted = false;  // stopped before its end (status "interrupted"): a part of the run
};
DemInput open_dem(const std::filesystem::path& path, const std::vector<std::string>& overrides);
// Active particles of record `k` in the chute frame, with mass, radius and base forces.
void read_snapshot(const DemInput& d, const Chute& chute, std::size_t k, Particles& out);

struct ShInput {
  std::unique_ptr<nc::Reader> file;
  Case kase;
  Grid grid;
  std::vector<double> time, mass_retained, front_s;
  std::vector<std::uint8_t> solid;
  bool at_rest = false;      // as DemInput::at_rest
  bool interrupted = false;  // as DemInput::interrupted
};
// The grid is the file's s, y; InputError unless they are the cell centres of `make_grid`
// over the chute of `expected` (the DEM's case).
ShInput open_sh(const std::filesystem::path& path, const std::vector<std::string>& overrides);
void check_grid(const ShInput& sh, const Case& expected);
void read_sh(const ShInput& sh, std::size_t k, ShFields& out);

// Linear interpolation weights in a sorted time series: value = (1 - w) a[k] + w a[k + 1].
struct Bracket {
  std::size_t k;
  double w;
};
Bracket bracket(std::span<const double> times, double t);
double interpolate(std::span<const double> series, const Bracket& b);

// The comparison times: the DEM records inside the SH time range. InputError if none;
// `exact` tells whether each has an SH record at the same time (within `tolerance`: the DEM
// writes the step nearest each output time, so half a DEM time step; see
// record_time_tolerance). A run that ended at rest (`dem_held`, `sh_held`) is held at its last
// record beyond its end: the DEM records after the SH's end are kept (the SH at its last
// record), the SH times after the DEM's end are added with the DEM's last record.
struct TimeMatch {
  std::vector<std::size_t> dem_records;
  std::vector<double> times;  // per record: the SH time it matches, else the DEM time
  bool exact = true;
};
TimeMatch match_times(std::span<const double> dem, std::span<const double> sh, const std::string& dem_name,
                      const std::string& sh_name, double tolerance = 1e-6, bool dem_held = false, bool sh_held = false);
// Half the DEM time step stored in dem.nc (global attribute `time_step`), at least 1e-6 s.
double record_time_tolerance(const std::filesystem::path& dem_nc);

}  // namespace cf::compare
