// `chuteflow check [CASE]`: validate a case and print what follows from it; `chuteflow keys`:
// the key tables of docs/case-files.md.
#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "app/commands.hpp"
#include "app/full_case.hpp"
#include "core/error.hpp"
#include "dem/release.hpp"

namespace cf::app {

namespace {

std::vector<DerivedLine> describe_geometry(const Case& c) {
  const Chute ch = c.chute_geometry();
  std::vector<DerivedLine> out;
  auto add = [&](std::string name, std::string value) {
    out.push_back({"geometry", std::move(name), std::move(value)});
  };
  add("shape", c.chute.shape == ChuteShape::profile ? "profile (plane - arc - run-out)" : "plane");
  add("inclination", fmt::format("{} degrees ({:.6f} rad)", c.chute.inclination_deg, ch.inclination()));
  if (c.chute.shape == ChuteShape::profile) {
    add("lengths",
        fmt::format("l1 = {:.1f} mm, l2 = {:.1f} mm, l3 = {:.1f} mm, total {:.1f} mm", 1e3 * ch.upper_length(),
                    1e3 * ch.transition_length(), 1e3 * ch.runout_length(), 1e3 * ch.length()));
    add("transition radius", fmt::format("R = l2 / zeta0 = {:.1f} mm", 1e3 * ch.radius()));
    add("height of fall", fmt::format("{:.1f} mm from the top edge to the run-out", -1e3 * ch.Z(ch.length())));
  } else {
    add("length", fmt::format("{:.1f} mm", 1e3 * ch.length()));
  }
  add("width", fmt::format("{:.1f} mm, side walls {}", 1e3 * ch.width(), ch.side_walls() ? "on" : "off"));
  if (c.release.kind == ReleaseKind::cap)
    add("cap", fmt::format("l4 = {:.1f} mm, radius {:.1f} mm, {}", 1e3 * c.cap.position, 1e3 * c.cap.radius,
                           c.release.lift_speed ? fmt::format("lifted at {} m/s", *c.release.lift_speed)
                                                : std::string("removed at t = 0")));
  else
    add("release", fmt::format("particles from {}", c.release.particles_file.string()));
  if (c.dam.present) {
    add("dam", fmt::format("upstream face at s = {:.1f} mm, height {:.1f} mm, width {:.1f} mm, thickness {:.1f} mm",
                           1e3 * c.dam.position, 1e3 * c.dam.height, 1e3 * c.dam.width, 1e3 * c.dam.thickness));
    add("retained region",
        fmt::format("s in [{:.1f}, {:.1f}] mm, |y| <= {:.1f} mm, slower than {} m/s", 1e3 * retained_region_start(c),
                    1e3 * c.dam.position, 1e3 * (0.5 * c.dam.width + 2 * c.dam.height), c.output.rest_speed));
  } else {
    add("dam", "none");
  }
  add("output",
      fmt::format("to t = {} s every {} s, {} records", c.output.end_time, c.output.interval, c.output_times().size()));
  return out;
}

void print(const std::vector<DerivedLine>& lines) {
  std::string section;
  for (const auto& l : lines) {
    if (l.section != section) {
      section = l.section;
      fmt::print("[{}]\n", section);
    }
    fmt::print("  {:<30} {}\n", l.name, l.value);
  }
}

}  // namespace

int run_keys(const std::string& file) {
  if (file.empty()) {
    for (const KeyTable* t : key_tables())
      fmt::print("## {}\n\n{}\n", t->section.empty() ? "top level" : fmt::format("[{}]", t->section),
                 markdown_table(*t));
    return 0;
  }
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("{}: cannot open the file", file));
  std::ostringstream os;
  os << in.rdbuf();
  try {
    const std::string text = os.str();
    const std::vector<std::string> missing = sections_without_block(text, key_tables());
    if (!missing.empty()) throw InputError(fmt::format("{}: no '<!-- keys {} -->' block", file, missing.front()));
    fmt::print("{}", regenerate_key_blocks(text, key_tables()));
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const InputError*>(&e)) throw;
    throw InputError(fmt::format("{}: {}", file, e.what()));
  }
  return 0;
}

int run_check(const CommonArgs& a) {
  const FullCase fc = load_case(a.case_path, a.overrides);
  if (fc.base.release.kind == ReleaseKind::particles) {  // the file read as the DEM reads it
    dem::Particles p;
    dem::read_released_particles(fc.base, fc.base.chute_geometry(), p);
  }
  fmt::print("case {} ({}): valid\n", fc.base.name, fc.base.source);
  if (!fc.base.description.empty()) fmt::print("  {}\n", fc.base.description);
  print(describe_geometry(fc.base));
  print(dem::describe(fc.base, fc.dem));
  print(sh::describe(fc.base, fc.sh));
  print(compare::describe(fc.base, fc.compare));
  const MemoryEstimate m = memory_estimate(fc);
  print({{"machine", "memory",
          fmt::format("DEM about {:.0f} MB, SH about {:.0f} MB, of {:.1f} GB", m.dem / 1e6, m.sh / 1e6,
                      machine_memory() / 1e9)}});
  if (a.verbose) fmt::print("\n# resolved case\n{}", annotated_case(fc.base.resolved, key_tables()));
  return 0;
}

}  // namespace cf::app
