#pragma once
// A case: one chute, one release, one material, one output schedule, read from a TOML file
// (docs/case-files.md) and shared by both solvers. The solver sections [dem], [sh] and
// [compare] are read by their modules with the same SectionReader; `resolved` holds every
// key with the value used, defaults included, and is written into every output file.
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/chute.hpp"
#include "core/toml_value.hpp"

namespace cf {

enum class ReleaseKind { cap, particles };

struct ReleaseParams {
  ReleaseKind kind = ReleaseKind::cap;
  // Speed at which the cap lifts along the normal, m/s; nullopt = it vanishes at t = 0.
  std::optional<double> lift_speed;
  long particles = 0;                    // count; 0 fills the cap
  std::filesystem::path particles_file;  // CSV x,y,z,vx,vy,vz,wx,wy,wz,diameter (lab frame)
  double fill_solid_fraction = 0.6;      // solid fraction used to estimate the cap's fill
  long seed = 1;                         // random insertion
};

struct MaterialParams {
  double density = 2900.0;  // particle density, kg/m3 (paper §4)
  double diameter_min = 0.004;
  double diameter_max = 0.006;
  double internal_friction_deg = 35.0;  // phi (chosen, see docs/case-files.md)
  double basal_friction_deg = 25.0;     // delta (chosen)
  double restitution = 0.75;
  double bulk_solid_fraction = 0.6;  // solid fraction of the bulk (SH volume = mass / (rho nu_b))
};

struct OutputParams {
  double end_time = 8.2;               // s
  double interval = 0.02;              // s between output records
  std::vector<double> snapshot_times;  // always written as well
  double retained_length = 0.3;        // m upstream of the dam face (at most; not into the cap)
  double rest_speed = 0.02;            // m/s
  bool stop_at_rest = true;            // end before end_time once at rest (rest_energy_fraction, rest_hold_time)
  double rest_energy_fraction = 0.01;  // of the peak kinetic energy (DEM)
  double rest_hold_time = 0.2;         // s
  double checkpoint_interval = 300.0;  // s of wall time
  bool vtk = false;
};

struct Case {
  std::string name;
  std::string description;
  std::string source;  // file path, or "<embedded default case>"
  ChuteParams chute;
  DamParams dam;
  CapParams cap;
  ReleaseParams release;
  MaterialParams material;
  OutputParams output;
  TomlValue raw;       // as read, overrides applied
  TomlValue resolved;  // every key read, with the value used
  // Keys that came from --set (for error messages).
  std::vector<std::string> overridden;

  Chute chute_geometry() const { return Chute(chute, dam, cap); }
  // Output times in [0, end_time]: the interval grid merged with snapshot_times, sorted.
  std::vector<double> output_times() const;
  // The resolved case as TOML text (stored in every output's `case` attribute).
  std::string resolved_text() const;
};

// Parse from a file or from text; apply `key=value` overrides; read and validate the common
// sections. Throws InputError naming the file and the key.
Case read_case_file(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});
// The key of a --set assignment "key=value" (blanks around it dropped, as TOML allows them
// around '='); the whole text when it has no '='.
std::string override_key(std::string_view assignment);
Case read_case_text(std::string_view text, std::string source, const std::vector<std::string>& overrides = {});
// The embedded default case (cases/chiou40_P1_h80.toml).
Case default_case(const std::vector<std::string>& overrides = {});
std::string_view default_case_text();

// Table 1 defaults for an inclination: l1, l2, l3, cap position l4 (m).
struct ProfileDefaults {
  double upper_length, transition_length, runout_length, cap_position;
};
ProfileDefaults table1_defaults(double inclination_deg);

// Mean volume of a sphere with diameter uniform in [diameter_min, diameter_max], m3.
double mean_particle_volume(const MaterialParams& m);
// Particles released: release.particles, or the estimate that fills the cap at
// release.fill_solid_fraction (the DEM reports the actual count after insertion).
double released_particle_estimate(const Case& c);
// The cap is filled on a lattice no finer than this many largest diameters (dem/release.cpp,
// insert_in_cap); a cap of smaller radius holds no grain (refused when the case is read).
inline constexpr double cap_lattice_min_spacing = 0.55;
// Released mass (particle estimate x mean particle mass) and its bulk volume
// mass / (density x bulk_solid_fraction), which the SH initial heap carries.
double released_mass_estimate(const Case& c);
double released_bulk_volume(const Case& c);

// The retained region (shared by both solvers and the comparison): the mass "held back by
// the dam" (paper §7: 17.5 % of the released mass in the experiment; the dead zone in front of
// the dam, Fig. 10a). It is upstream of the dam's upstream face by at most retained_length
// along s, downstream of the cap's lower edge (release kind "cap": the heap at rest in the cap
// is not held back by the dam), and |y| <= dam width/2 + 2 dam height.
bool in_retained_region(const Case& c, double s, double y);
// Its upstream end along s, m: max(dam face - retained_length, cap position + cap radius).
double retained_region_start(const Case& c);

}  // namespace cf
