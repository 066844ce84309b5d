#include "core/case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include "core/case_keys.hpp"
#include "core/error.hpp"
#include "core/section_reader.hpp"

namespace cf::embedded {
std::string_view default_case_toml();
}

namespace cf {

std::string_view default_case_text() { return embedded::default_case_toml(); }

ProfileDefaults table1_defaults(double inclination_deg) {
  // Table 1 (mm). At other angles: the 40° radius, the same run-out and total length 1915 mm,
  // and the cap the same distance upstream of the arc as in Table 1.
  if (std::abs(inclination_deg - 40.0) < 1e-9) return {0.9335, 0.1465, 0.835, 0.3095};
  if (std::abs(inclination_deg - 45.0) < 1e-9) return {0.936, 0.144, 0.835, 0.312};
  const double radius40 = 0.1465 / deg_to_rad(40.0);
  const double l2 = radius40 * deg_to_rad(inclination_deg);
  const double l3 = 0.835;
  const double l1 = 1.915 - l3 - l2;
  return {l1, l2, l3, l1 - 0.624};
}

namespace {

std::string_view trimmed(std::string_view t) {
  const auto a = t.find_first_not_of(" \t");
  if (a == std::string_view::npos) return {};
  return t.substr(a, t.find_last_not_of(" \t") - a + 1);
}

}  // namespace

std::string override_key(std::string_view assignment) {
  return std::string(trimmed(assignment.substr(0, assignment.find('='))));
}

namespace {

void apply_override(Case& c, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string key = override_key(assignment);
  if (eq == std::string::npos || key.empty())
    throw InputError(fmt::format("--set '{}': expected key=value, e.g. --set dem.time_step=2e-5", assignment));
  const std::string text(trimmed(std::string_view(assignment).substr(eq + 1)));
  if (assignment.find_first_of("\n\r") != std::string::npos)
    throw InputError(fmt::format("--set {}: the value holds a line break; a --set value is one line", key));
  if (toml_nesting(text) > max_toml_nesting)
    throw InputError(fmt::format("--set {}: arrays and inline tables nested {} deep; at most {} levels are read", key,
                                 toml_nesting(text), max_toml_nesting));
  TomlValue value;
  try {
    value = parse_toml("v = " + text, "--set").as_table().at("v");
  } catch (const std::exception&) {
    value = TomlValue(text);  // bare words are strings: --set dem.contact=hertz_mindlin
  }
  std::vector<std::string> path;
  std::string part;
  std::istringstream ks(key);
  while (std::getline(ks, part, '.')) {
    if (part.empty()) throw InputError(fmt::format("--set '{}': empty key component", assignment));
    path.push_back(part);
  }
  TomlValue* node = &c.raw;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    auto& table = node->as_table();
    auto& child = table[path[i]];
    if (child.is_uninitialized()) child = TomlTable{};
    if (!child.is_table()) throw InputError(fmt::format("--set {}: '{}' is a value, not a section", key, path[i]));
    node = &child;
  }
  node->as_table()[path.back()] = value;
  c.overridden.push_back(key);
}

constexpr double max_records = 1e6;  // output records of one run (each holds every particle or cell)

void read_top(Case& c, SectionReader& r) {
  c.name = r.text("name");
  c.description = r.text("description");
}

void read_chute(Case& c, SectionReader& r) {
  auto& p = c.chute;
  p.shape = r.choice("shape") == "plane" ? ChuteShape::plane : ChuteShape::profile;
  p.inclination_deg = r.real("inclination_deg");
  if (p.shape == ChuteShape::profile && p.inclination_deg == 0.0)
    r.fail("inclination_deg",
           fmt::format("must be {} (degrees) for shape \"profile\"", Range::open_closed(0.0, 89.0).describe()));
  const ProfileDefaults d = table1_defaults(p.inclination_deg);
  if (p.shape == ChuteShape::plane) {
    p.upper_length = r.real("length");
    p.transition_length = 0.0;
    p.runout_length = 0.0;
  } else {
    p.upper_length = r.real("upper_length", d.upper_length);
    p.transition_length = r.real("transition_length", d.transition_length);
    p.runout_length = r.real("runout_length", d.runout_length);
  }
  p.width = r.real("width");
  p.side_walls = r.flag("side_walls");
}

void read_release(Case& c, SectionReader& r) {
  auto& p = c.release;
  const ProfileDefaults d = table1_defaults(c.chute.inclination_deg);
  p.kind = r.choice("kind") == "cap" ? ReleaseKind::cap : ReleaseKind::particles;
  c.cap.position = r.real("cap_position", c.chute.shape == ChuteShape::plane ? 0.3 : d.cap_position);
  c.cap.radius = r.real("cap_radius");
  p.lift_speed = r.real_or_word("lift_speed");
  p.particles = r.integer("particles");
  p.fill_solid_fraction = r.real("fill_solid_fraction");
  p.seed = r.integer("seed");
  const std::string file = r.text("particles_file");
  if (!file.empty()) {
    std::filesystem::path f(file);
    if (f.is_relative() && c.source.front() != '<') f = std::filesystem::path(c.source).parent_path() / f;
    p.particles_file = f;
  }
  if (p.kind == ReleaseKind::particles && p.particles_file.empty())
    r.fail("particles_file", "required when release.kind = \"particles\": a CSV file x,y,z,vx,vy,vz,wx,wy,wz,diameter");
  if (p.kind == ReleaseKind::cap) {
    const double lo = c.cap.position - c.cap.radius, hi = c.cap.position + c.cap.radius;
    if (c.cap.radius > 0.5 * c.chute.width)
      r.fail("cap_radius", fmt::format("the cap must fit across the chute (width {} m)", c.chute.width));
    if (lo < 0.0 || hi > c.chute.upper_length)
      r.fail("cap_position",
             fmt::format("the cap (radius {} m) must lie on the incline, s in [0, {}] m; it spans [{}, {}] m",
                         c.cap.radius, c.chute.upper_length, lo, hi));
  }
}

void read_dam(Case& c, SectionReader& r) {
  auto& p = c.dam;
  p.position = r.real("position");
  p.height = r.real("height");
  p.width = r.real("width");
  p.thickness = r.real("thickness");
  if (p.position + p.thickness > c.chute.upper_length)
    r.fail("position",
           fmt::format("the dam must stand on the incline: position + thickness <= {} m", c.chute.upper_length));
  if (p.width > c.chute.width) r.fail("width", fmt::format("must not exceed the chute width {} m", c.chute.width));
  if (c.release.kind == ReleaseKind::cap) {
    const double lo = c.cap.position - c.cap.radius, hi = c.cap.position + c.cap.radius;
    if (p.position < hi && p.position + p.thickness > lo)
      r.fail("position", fmt::format("the dam [{}, {}] m overlaps the cap [{}, {}] m", p.position,
                                     p.position + p.thickness, lo, hi));
  }
}

void read_material(Case& c, SectionReader& r) {
  auto& p = c.material;
  p.density = r.real("density");
  p.diameter_min = r.real("diameter_min");
  p.diameter_max = r.real("diameter_max");
  if (p.diameter_min > p.diameter_max)
    r.fail("diameter_min", fmt::format("must not exceed material.diameter_max = {} m", p.diameter_max));
  p.internal_friction_deg = r.real("internal_friction_deg");
  p.basal_friction_deg = r.real("basal_friction_deg");
  if (p.basal_friction_deg > p.internal_friction_deg)
    r.fail("basal_friction_deg", fmt::format("delta must not exceed the internal friction angle phi = {} degrees "
                                             "(the Savage-Hutter earth pressure needs delta <= phi)",
                                             p.internal_friction_deg));
  p.restitution = r.real("restitution");
  p.bulk_solid_fraction = r.real("bulk_solid_fraction");
}

void read_output(Case& c, SectionReader& r) {
  auto& p = c.output;
  p.end_time = r.real("end_time");
  p.interval = r.real("interval");
  if (p.end_time / p.interval > max_records)
    r.fail("interval", fmt::format("gives {:.3g} output records to end_time = {} s; at most {:.0e}",
                                   p.end_time / p.interval, p.end_time, max_records));
  p.snapshot_times = r.reals("snapshot_times");
  p.retained_length = r.real("retained_length");
  p.rest_speed = r.real("rest_speed");
  p.stop_at_rest = r.flag("stop_at_rest");
  p.rest_energy_fraction = r.real("rest_energy_fraction");
  p.rest_hold_time = r.real("rest_hold_time");
  p.checkpoint_interval = r.real("checkpoint_interval");
  p.vtk = r.flag("vtk");
}

Case read_case(TomlValue raw, std::string source, const std::vector<std::string>& overrides) {
  Case c;
  c.source = std::move(source);
  c.raw = std::move(raw);
  c.resolved = TomlTable{};
  for (const auto& o : overrides) apply_override(c, o);
  static const std::vector<std::string> sections = {"chute",  "release", "dam", "material",
                                                    "output", "dem",     "sh",  "compare"};
  for (const auto& [k, v] : c.raw.as_table()) {
    if (v.is_table() && std::find(sections.begin(), sections.end(), k) == sections.end()) {
      const auto set = std::find_if(c.overridden.begin(), c.overridden.end(),
                                    [&](const std::string& o) { return o.rfind(k + ".", 0) == 0; });
      throw InputError(
          fmt::format("{}: unknown section [{}]; sections are [chute], [release], [dam], [material], "
                      "[output], [dem], [sh], [compare]",
                      set != c.overridden.end() ? fmt::format("--set {} (case {})", *set, c.source) : c.source, k));
    }
  }
  // Each section's keys read and checked, then anything else in it refused (SectionReader::finish).
  auto section = [&c](const KeyTable& keys, void (*read)(Case&, SectionReader&)) {
    SectionReader r(c, keys);
    read(c, r);
    r.finish();
  };
  section(case_keys::top, read_top);
  section(case_keys::chute, read_chute);
  section(case_keys::release, read_release);
  c.dam.present = c.raw.as_table().count("dam") > 0;
  if (c.dam.present) section(case_keys::dam, read_dam);
  section(case_keys::material, read_material);
  section(case_keys::output, read_output);
  // A cap that holds no grain (release.particles = 0 fills it; a given count needs one to fit).
  if (c.release.kind == ReleaseKind::cap && (c.cap.radius < cap_lattice_min_spacing * c.material.diameter_max ||
                                             (c.release.particles == 0 && released_particle_estimate(c) < 1.0)))
    throw InputError(
        fmt::format("{}: release.cap_radius = {} m holds no grain of material.diameter_min .. "
                    "diameter_max = {} .. {} m: give a larger cap or smaller grains",
                    c.source, c.cap.radius, c.material.diameter_min, c.material.diameter_max));
  return c;
}

}  // namespace

Case read_case_text(std::string_view text, std::string source, const std::vector<std::string>& overrides) {
  TomlValue raw = parse_toml(text, source);
  return read_case(std::move(raw), std::move(source), overrides);
}

Case read_case_file(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the case file", path.string()));
  std::ostringstream os;
  os << in.rdbuf();
  return read_case_text(os.str(), path.string(), overrides);
}

Case default_case(const std::vector<std::string>& overrides) {
  return read_case_text(default_case_text(), "<embedded default case cases/chiou40_P1_h80.toml>", overrides);
}

std::vector<double> Case::output_times() const {
  std::vector<double> t;
  const double T = output.end_time;
  const long n = static_cast<long>(std::floor(T / output.interval + 1e-9));
  for (long i = 0; i <= n; ++i) t.push_back(static_cast<double>(i) * output.interval);
  for (double s : output.snapshot_times)
    if (s <= T) t.push_back(s);
  t.push_back(T);
  std::sort(t.begin(), t.end());
  std::vector<double> out;
  for (double x : t)
    if (out.empty() || x - out.back() > 1e-9) out.push_back(x);
  return out;
}

std::string Case::resolved_text() const {
  std::ostringstream os;
  // No line wrapping; 15 significant digits reproduce every decimal a case file holds.
  os << toml::format(resolved, std::numeric_limits<std::size_t>::max(), 15);
  return os.str();
}

double mean_particle_volume(const MaterialParams& m) {
  // E[d^3] for d uniform in [a, b] is (b^4 - a^4) / (4 (b - a)).
  const double a = m.diameter_min, b = m.diameter_max;
  const double d3 = b > a ? (b * b * b * b - a * a * a * a) / (4.0 * (b - a)) : a * a * a;
  return std::numbers::pi / 6.0 * d3;
}

double released_particle_estimate(const Case& c) {
  if (c.release.particles > 0) return static_cast<double>(c.release.particles);
  const double cap_volume = 2.0 / 3.0 * std::numbers::pi * std::pow(c.cap.radius, 3);
  return cap_volume * c.release.fill_solid_fraction / mean_particle_volume(c.material);
}

double released_mass_estimate(const Case& c) {
  return released_particle_estimate(c) * mean_particle_volume(c.material) * c.material.density;
}

double released_bulk_volume(const Case& c) {
  return released_mass_estimate(c) / (c.material.density * c.material.bulk_solid_fraction);
}

double retained_region_start(const Case& c) {
  const double start = c.dam.position - c.output.retained_length;
  if (c.release.kind != ReleaseKind::cap) return start;
  return std::max(start, c.cap.position + c.cap.radius);  // a dam above the cap: an empty region
}

bool in_retained_region(const Case& c, double s, double y) {
  if (!c.dam.present) return false;
  const double face = c.dam.position;
  return s <= face && s >= retained_region_start(c) && std::abs(y) <= 0.5 * c.dam.width + 2.0 * c.dam.height;
}

}  // namespace cf
