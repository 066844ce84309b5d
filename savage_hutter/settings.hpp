#pragma once
// The [sh] section of a case (docs/case-files.md) and the quantities derived from it.
#include <filesystem>
#include <string>
#include <vector>

#include "core/case.hpp"
#include "core/keys.hpp"
#include "core/run_options.hpp"
#include "savage_hutter/friction.hpp"

namespace cf::sh {

enum class Scheme { noc, central_upwind };
enum class Limiter { minmod, superbee, woodward, vanleer };
enum class EarthPressure { savage_hutter, isotropic };

struct Settings {
  long cells_s = 383;  // about 5 mm on the 1.915 m chute
  long cells_y = 220;  // about 5 mm across 1.1 m
  Scheme scheme = Scheme::central_upwind;
  Limiter limiter = Limiter::minmod;
  double cfl = 0.45;
  double dry_depth = 1e-4;  // m
  EarthPressure earth_pressure = EarthPressure::savage_hutter;
  FrictionLaw friction = Coulomb{};    // sh.friction with its parameters (friction.hpp)
  std::filesystem::path initial_file;  // netCDF with h (and u, v) on s, y
  long threads = 0;
};

// The keys of [sh], declared once (core/keys.hpp).
extern const KeyTable key_table;

Settings read_settings(Case& c);
double cell_length_s(const Case& c, const Settings& s);
double cell_length_y(const Case& c, const Settings& s);
// A CFL step from an estimate of the largest wave speed (free fall from the cap to the foot
// of the incline plus the gravity wave speed of the initial heap).
double estimated_cfl_step(const Case& c, const Settings& s);

std::vector<DerivedLine> describe(const Case& c, const Settings& s);

}  // namespace cf::sh
