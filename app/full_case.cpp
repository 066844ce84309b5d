#include "app/full_case.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/section_reader.hpp"
#include "core/toml_value.hpp"

namespace cf::app {

namespace {

// What one particle holds in the DEM (state, forces, wall contacts, its neighbour-list rows and
// contact history, its output buffers): about 1.5 kB, counted from dem/system.hpp with about
// 15 neighbours in the skin. What one Savage-Hutter cell holds (the fields of both staggered
// grids, the scratch of the scheme, the topography): about 50 doubles.
constexpr double bytes_per_particle = 1500.0;
constexpr double bytes_per_cell = 400.0;

// The case's sizes must fit in the machine's memory: refused here, naming the key, rather than
// by std::bad_alloc after the settling.
void check_memory(Case& c, const FullCase& fc) {
  const MemoryEstimate m = memory_estimate(fc);
  const double have = machine_memory();
  auto gb = [](double b) { return b / 1e9; };
  if (m.sh > have) {
    SectionReader r(c, sh::key_table);
    r.fail("cells_s", fmt::format("a grid of {} x {} cells needs about {:.3g} GB; the machine has {:.3g} GB",
                                  fc.sh.cells_s, fc.sh.cells_y, gb(m.sh), gb(have)));
  }
  if (m.dem > have) {
    SectionReader r(c, case_keys::release);
    r.fail(c.release.particles > 0 ? "particles" : "cap_radius",
           fmt::format("{:.3g} particles need about {:.3g} GB in the DEM; the machine has {:.3g} GB",
                       m.dem / bytes_per_particle, gb(m.dem), gb(have)));
  }
}

}  // namespace

MemoryEstimate memory_estimate(const FullCase& fc) {
  MemoryEstimate m;
  const bool known = fc.base.release.kind == ReleaseKind::cap || fc.base.release.particles > 0;
  m.dem = known ? bytes_per_particle * released_particle_estimate(fc.base) : 0.0;
  m.sh = bytes_per_cell * static_cast<double>(fc.sh.cells_s) * static_cast<double>(fc.sh.cells_y);
  return m;
}

double machine_memory() {
  double bytes = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  std::ifstream cg("/sys/fs/cgroup/memory.max");  // cgroup v2; "max" when unlimited
  double limit = 0.0;
  if (cg >> limit && limit > 0.0) bytes = std::min(bytes, limit);
  return bytes;
}

FullCase complete_case(Case c) {
  FullCase fc;
  fc.dem = dem::read_settings(c);
  fc.sh = sh::read_settings(c);
  fc.compare = compare::read_settings(c);
  check_memory(c, fc);
  fc.base = std::move(c);
  return fc;
}

FullCase load_case(const std::string& case_path, const std::vector<std::string>& overrides) {
  return complete_case(case_path.empty() ? default_case(overrides) : read_case_file(case_path, overrides));
}

std::span<const KeyTable* const> key_tables() {
  static constexpr const KeyTable* tables[] = {&case_keys::top, &case_keys::chute,    &case_keys::release,
                                               &case_keys::dam, &case_keys::material, &case_keys::output,
                                               &dem::key_table, &sh::key_table,       &compare::key_table};
  return tables;
}

Grid sh_grid(const FullCase& fc) {
  const auto& ch = fc.base.chute;
  return make_grid(ch.upper_length + ch.transition_length + ch.runout_length, ch.width,
                   static_cast<std::size_t>(fc.sh.cells_s), static_cast<std::size_t>(fc.sh.cells_y));
}

std::vector<std::string> fragment_overrides(const std::string& file) {
  if (std::filesystem::is_directory(file))
    throw InputError(fmt::format("--with {}: is a directory; give a case fragment (a TOML file of sections)", file));
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("--with {}: cannot read the file", file));
  std::ostringstream text;
  text << in.rdbuf();
  const TomlValue v = parse_toml(text.str(), file);
  std::vector<std::string> out;
  for (const auto& [section, keys] : v.as_table()) {
    if (!keys.is_table())
      throw InputError(
          fmt::format("--with {}: '{}' is not a section; a case fragment holds sections of keys such "
                      "as [sh]",
                      file, section));
    for (const auto& [k, value] : keys.as_table()) out.push_back(fmt::format("{}.{}={}", section, k, toml_text(value)));
  }
  return out;
}

}  // namespace cf::app
