#include "compare/settings.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/section_reader.hpp"

namespace cf::compare {

Settings read_settings(Case& c) {
  SectionReader r(c, "compare");
  Settings s;
  s.kernel = r.get_choice("kernel", "gaussian", {"gaussian", "lucy"}) == "gaussian" ? Kernel::gaussian : Kernel::lucy;
  s.width = r.get_double("width", 0.005, Range::positive(), "m (kernel standard deviation)");
  s.layers = r.get_int("layers", 10, 1, 1000);
  s.column_extent = r.get_double("column_extent", 1.25, Range::closed(1.0, 4.0));
  s.surface_solid_fraction = r.get_double("surface_solid_fraction", 0.3, Range::open(0.0, 0.74));
  s.wet_depth = r.get_double("wet_depth", 0.001, Range::positive(), "m");
  s.min_speed = r.get_double("min_speed", 0.05, Range::non_negative(), "m/s");
  s.pressure_curvature = r.get_bool("pressure_curvature", true);
  s.alpha_threshold = r.get_double("alpha_threshold", 0.1, Range::positive());
  s.pressure_threshold = r.get_double("pressure_threshold", 0.2, Range::positive());
  s.depth_threshold = r.get_double("depth_threshold", 0.5, Range::positive());
  s.depth_scale = r.get_double("depth_scale", 0.0, Range::non_negative(), "m, 0 = automatic");
  s.normal_velocity_threshold = r.get_double("normal_velocity_threshold", 0.1, Range::positive());
  s.near_dam_distance = r.get_double("near_dam_distance", 0.1, Range::positive(), "m");
  s.shadow_length = r.get_double("shadow_length", 0.3, Range::positive(), "m");
  const double length = c.chute.upper_length + c.chute.transition_length + c.chute.runout_length;
  s.stations = r.get_doubles("stations", {}, Range::closed(0.0, length));
  s.threads = r.get_int("threads", 0, 0, 1024);
  r.finish();
  return s;
}

std::vector<double> station_positions(const Case& c, const Settings& s) {
  if (!s.stations.empty()) return s.stations;
  const double foot = c.chute.upper_length + c.chute.transition_length;
  const double runout = foot + std::min(0.2, 0.5 * c.chute.runout_length);
  if (c.dam.present) {
    const double face = c.dam.position;
    return {std::max(0.0, face - 0.15), std::max(0.0, face - 0.01), face + c.dam.thickness + 0.05, runout};
  }
  // No dam: the same stations as for the P1 dam (paper Table 2), clipped to the incline.
  const double l1 = c.chute.upper_length;
  return {std::min(0.5, l1), std::min(0.64, l1), std::min(0.71, l1), runout};
}

std::vector<DerivedLine> describe(const Case& c, const Settings& s) {
  std::vector<DerivedLine> out;
  auto add = [&](std::string name, std::string value) {
    out.push_back({"compare", std::move(name), std::move(value)});
  };
  const double cutoff = s.kernel == Kernel::gaussian ? 3.0 * s.width : std::sqrt(56.0 / 5.0) * s.width;
  add("kernel", fmt::format("{} of std {} m, cut at {:.4g} m", s.kernel == Kernel::gaussian ? "gaussian" : "lucy",
                            s.width, cutoff));
  add("profiles", fmt::format("{} layers over the column", s.layers));
  std::string st;
  for (double x : station_positions(c, s)) st += fmt::format("{}{:.3f}", st.empty() ? "" : ", ", x);
  add("stations", "s = " + st + " m");
  return out;
}

}  // namespace cf::compare
