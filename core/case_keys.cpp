// The keys of the shared sections, declared once (core/keys.hpp); read in core/case.cpp.
#include "core/case_keys.hpp"

#include "core/constants.hpp"

namespace cf::case_keys {

namespace {

using enum KeyType;

// Bounds that keep every length and time physical (and every derived count finite): a chute
// of at most 100 m, an avalanche of at most an hour.
constexpr double max_chute_length = 100.0;  // m
constexpr double max_end_time = 3600.0;     // s

constexpr std::string_view shapes[] = {"profile", "plane"};
constexpr std::string_view release_kinds[] = {"cap", "particles"};

constexpr KeySpec top_keys[] = {
    {.name = "name",
     .type = string,
     .text = "unnamed",
     .changes_results = false,
     .meaning = "short name, used in reports"},
    {.name = "description", .type = string, .changes_results = false, .meaning = "one line"},
};

// docs/physics.md §1, paper §2 and Table 1.
constexpr KeySpec chute_keys[] = {
    {.name = "shape",
     .type = choice,
     .choices = shapes,
     .meaning = "plane-arc-run-out, or one incline (analytic tests)"},
    {.name = "inclination_deg",
     .number = 40.0,
     .unit = "degrees",
     .range = Range::closed(0.0, 89.0),
     .meaning = "zeta0 of the inclined part",
     .allowed_doc = "> 0 for shape \"profile\""},
    {.name = "upper_length",
     .unit = "m",
     .range = Range::open_closed(0.0, max_chute_length),
     .meaning = "l1, the incline",
     .default_doc = "Table 1"},
    {.name = "transition_length",
     .unit = "m",
     .range = Range::closed(0.0, max_chute_length),
     .meaning = "l2, the arc; its radius is R = l2 / zeta0",
     .default_doc = "Table 1"},
    {.name = "runout_length",
     .unit = "m",
     .range = Range::closed(0.0, max_chute_length),
     .meaning = "l3, the run-out",
     .default_doc = "Table 1"},
    {.name = "length",
     .number = 2.0,
     .unit = "m",
     .range = Range::open_closed(0.0, max_chute_length),
     .meaning = "shape \"plane\" only: length of the incline"},
    {.name = "width",
     .number = 1.1,
     .unit = "m",
     .range = Range::open_closed(0.0, max_chute_length),
     .meaning = "across the chute"},
    {.name = "side_walls", .type = boolean, .number = 1.0, .meaning = "walls at y = +-width/2"},
};

constexpr KeySpec release_keys[] = {
    {.name = "kind",
     .type = choice,
     .choices = release_kinds,
     .meaning = "a filled hemispherical cap, or particles from a file"},
    {.name = "cap_position",
     .unit = "m",
     .range = Range::closed(0.0, max_chute_length),
     .meaning = "centre of the cap's flat face along the incline from the top edge",
     .default_doc = "Table 1 l4 (\"plane\": 0.3)",
     .allowed_doc = "the cap on the incline"},
    {.name = "cap_radius",
     .number = 0.1,
     .unit = "m",
     .range = Range::open_closed(0.0, 10.0),
     .meaning = "radius of the hemispherical cap",
     .allowed_doc = "fits across the chute"},
    {.name = "lift_speed",
     .type = real_or_word,
     .text = "instant",
     .unit = "m/s",
     .range = Range::open_closed(0.0, 100.0),
     .meaning = "speed of the cap along the normal; \"instant\" removes it at t = 0"},
    {.name = "particles",
     .type = integer,
     .unit = "count",
     .range = Range::closed(0.0, 1e8),
     .meaning = "particle count; 0 fills the cap"},
    {.name = "fill_solid_fraction",
     .number = 0.6,
     .range = Range::open(0.0, max_solid_fraction),
     .meaning = "solid fraction used to estimate the particles that fill the cap"},
    {.name = "seed",
     .type = integer,
     .number = 1.0,
     .range = Range::non_negative(),
     .meaning = "random insertion seed"},
    {.name = "particles_file",
     .type = string,
     .meaning = "columns x,y,z,vx,vy,vz,wx,wy,wz,diameter in the lab frame; relative to the case file",
     .allowed_doc = "CSV file, required for kind \"particles\""},
};

// Paper Table 2.
constexpr KeySpec dam_keys[] = {
    {.name = "position",
     .number = 0.65,
     .unit = "m",
     .range = Range::closed(0.0, max_chute_length),
     .meaning = "upstream face along the incline from the top edge (P1 = 0.65, P2 = 0.81)",
     .allowed_doc = "on the incline, not over the cap"},
    {.name = "height",
     .number = 0.08,
     .unit = "m",
     .range = Range::open_closed(0.0, 10.0),
     .meaning = "along the normal (Table 2: 0.02, 0.04, 0.08)"},
    {.name = "width",
     .number = 0.16,
     .unit = "m",
     .range = Range::open_closed(0.0, max_chute_length),
     .meaning = "across the chute, centred",
     .allowed_doc = "<= chute width"},
    {.name = "thickness",
     .number = 0.01,
     .unit = "m",
     .range = Range::open_closed(0.0, 10.0),
     .meaning = "along the incline"},
};

// Paper §2 and §4; phi and delta are chosen (docs/case-files.md).
constexpr KeySpec material_keys[] = {
    {.name = "density",
     .number = 2900.0,
     .unit = "kg/m3",
     .range = Range::closed(1.0, 3e4),
     .meaning = "particle density (fitted to the released mass in the paper)"},
    {.name = "diameter_min",
     .number = 0.004,
     .unit = "m",
     .range = Range::closed(1e-6, 1.0),
     .meaning = "smallest diameter; diameters are uniform in [min, max]",
     .allowed_doc = "<= diameter_max"},
    {.name = "diameter_max",
     .number = 0.006,
     .unit = "m",
     .range = Range::closed(1e-6, 1.0),
     .meaning = "largest diameter"},
    {.name = "internal_friction_deg",
     .number = 35.0,
     .unit = "degrees",
     .range = Range::open(0.0, 90.0),
     .meaning = "phi: DEM mu_pp = tan phi, SH earth pressure"},
    {.name = "basal_friction_deg",
     .number = 25.0,
     .unit = "degrees",
     .range = Range::closed(0.0, 90.0),
     .meaning = "delta: DEM mu_pw = tan delta, SH basal friction",
     .allowed_doc = "<= internal_friction_deg"},
    {.name = "restitution",
     .number = 0.75,
     .range = Range::open_closed(0.0, 1.0),
     .meaning = "normal restitution coefficient"},
    {.name = "bulk_solid_fraction",
     .number = 0.6,
     .range = Range::open_closed(0.0, max_solid_fraction),
     .meaning = "solid fraction of the bulk: SH volume = mass / (density x this)"},
};

constexpr double default_snapshots[] = {0.28, 0.56, 0.84, 1.8, 8.2};  // paper Fig. 8 and the end

constexpr KeySpec output_keys[] = {
    {.name = "end_time",
     .number = 8.2,
     .unit = "s",
     .range = Range::open_closed(0.0, max_end_time),
     .meaning = "simulated time"},
    {.name = "interval",
     .number = 0.02,
     .unit = "s",
     .range = Range::open_closed(0.0, max_end_time),
     .meaning = "time between output records"},
    {.name = "snapshot_times",
     .type = reals,
     .unit = "s",
     .range = Range::closed(0.0, max_end_time),
     .numbers = default_snapshots,
     .meaning = "written as well (those after end_time are skipped)"},
    {.name = "retained_length",
     .number = 0.3,
     .unit = "m",
     .range = Range::open_closed(0.0, max_chute_length),
     .meaning = "retained region: at most this far upstream of the dam face (never into the cap)"},
    {.name = "rest_speed",
     .number = 0.02,
     .unit = "m/s",
     .range = Range::open_closed(0.0, 100.0),
     .meaning = "material in the retained region slower than this counts as retained"},
    {.name = "stop_at_rest",
     .type = boolean,
     .number = 1.0,
     .changes_results = false,
     .meaning = "end each solver before end_time once its flow is at rest (docs/dem.md, docs/compare.md)"},
    {.name = "rest_energy_fraction",
     .number = 0.01,
     .range = Range::open(0.0, 1.0),
     .changes_results = false,
     .meaning = "DEM at rest: kinetic energy below this fraction of its peak (and no particle faster than rest_speed)"},
    {.name = "rest_hold_time",
     .number = 0.2,
     .unit = "s",
     .range = Range::open_closed(0.0, max_end_time),
     .changes_results = false,
     .meaning = "DEM and SH at rest: the rest criterion has held this long"},
    {.name = "checkpoint_interval",
     .number = 300.0,
     .unit = "s",
     .range = Range::open_closed(0.0, 1e6),
     .changes_results = false,
     .meaning = "DEM checkpoint every this many seconds of wall time"},
    {.name = "vtk", .type = boolean, .changes_results = false, .meaning = "also write VTK files of the DEM particles"},
};

}  // namespace

const KeyTable top{"", top_keys};
const KeyTable chute{"chute", chute_keys};
const KeyTable release{"release", release_keys};
const KeyTable dam{"dam", dam_keys};
const KeyTable material{"material", material_keys};
const KeyTable output{"output", output_keys};

}  // namespace cf::case_keys
