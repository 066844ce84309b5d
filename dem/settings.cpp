#include "dem/settings.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "core/section_reader.hpp"

namespace cf::dem {

Settings read_settings(Case& c) {
  SectionReader r(c, "dem");
  Settings s;
  s.contact = r.get_choice("contact", "linear", {"linear", "hertz_mindlin"}) == "linear" ? ContactModel::linear
                                                                                         : ContactModel::hertz_mindlin;
  s.restitution_model = r.get_choice("restitution_model", "exact", {"exact", "paper"}) == "exact"
                            ? RestitutionModel::exact
                            : RestitutionModel::paper;
  s.normal_stiffness = r.get_double("normal_stiffness", 1200.0, Range::positive(), "N/m");
  s.shear_stiffness = r.get_double("shear_stiffness", s.normal_stiffness, Range::positive(), "N/m");
  s.ball_normal_stiffness = r.get_double("ball_normal_stiffness", 0.0, Range::non_negative(), "N/m, 0 = unused");
  s.ball_shear_stiffness = r.get_double("ball_shear_stiffness", 0.0, Range::non_negative(), "N/m, 0 = unused");
  if (s.ball_normal_stiffness > 0) {  // (P6) for two equal balls: k = k_B / 2
    s.normal_stiffness = 0.5 * s.ball_normal_stiffness;
    s.shear_stiffness = s.ball_shear_stiffness > 0 ? 0.5 * s.ball_shear_stiffness : s.normal_stiffness;
  }
  s.shear_damping_ratio = r.get_double("shear_damping_ratio", 0.0912, Range::closed(0.0, 1.0));
  s.shear_modulus = r.get_double("shear_modulus", 2.9e10, Range::positive(), "Pa");
  s.poisson_ratio = r.get_double("poisson_ratio", 0.3, Range::open(-1.0, 0.5));
  s.youngs_modulus = r.get_double("youngs_modulus", 7.6e10, Range::positive(), "Pa");
  s.hertz_overlap = r.get_double("hertz_overlap", 1e-8, Range::positive(), "m");
  const std::string rolling = r.get_choice("rolling", "constraint", {"constraint", "torque", "free"});
  s.rolling = rolling == "constraint" ? RollingModel::constraint
              : rolling == "torque"   ? RollingModel::torque
                                      : RollingModel::free;
  s.rolling_exponent = r.get_double("rolling_exponent", 0.75, Range::non_negative());
  s.retarding_time = r.get_double("retarding_time", 0.01, Range::positive(), "s");
  s.rolling_friction = r.get_double("rolling_friction", 0.0, Range::non_negative(), "m");
  s.local_damping = r.get_double("local_damping", 0.0, Range::closed(0.0, 1.0));
  s.time_step_fraction = r.get_double("time_step_fraction", 0.05, Range::open_closed(0.0, 0.2));
  s.time_step = r.get_double("time_step", 0.0, Range::non_negative(), "s, 0 = automatic");
  const double bound = 0.2 * contact_time(c.material, s);
  if (s.time_step > bound)
    r.fail("time_step", fmt::format("exceeds 0.2 of the smallest contact time t_c = pi sqrt(m*/k_n) = {:.3g} s; "
                                    "the largest stable step here is {:.3g} s (0 chooses {:.3g} s)",
                                    contact_time(c.material, s), bound, automatic_time_step(c.material, s)));
  s.threads = r.get_int("threads", 0, 0, 1024);
  r.finish();
  return s;
}

double min_reduced_mass(const MaterialParams& m) {
  const double d = m.diameter_min;
  return 0.5 * m.density * std::numbers::pi / 6.0 * d * d * d;
}

double contact_time(const MaterialParams& m, const Settings& s) {
  return std::numbers::pi * std::sqrt(min_reduced_mass(m) / s.normal_stiffness);
}

double automatic_time_step(const MaterialParams& m, const Settings& s) {
  return s.time_step > 0 ? s.time_step : s.time_step_fraction * contact_time(m, s);
}

double damping_ratio_paper(double e) {
  const double l = std::log(e);
  return -l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

double rod_stiffness(double E, double d, double u) {
  const double h = 0.5 * u;                      // (P5)
  const double rc2 = 2.0 * h * d / 2.0 - h * h;  // r_c^2
  return rc2 * std::numbers::pi * E / d;         // (P4)
}

std::vector<DerivedLine> describe(const Case& c, const Settings& s) {
  std::vector<DerivedLine> out;
  auto add = [&](std::string name, std::string value) { out.push_back({"dem", std::move(name), std::move(value)}); };
  const double n = released_particle_estimate(c);
  const double mass = released_mass_estimate(c);
  add("particles", fmt::format("{:.0f} ({})", n,
                               c.release.particles > 0
                                   ? "release.particles"
                                   : fmt::format("cap filled at solid fraction {}", c.release.fill_solid_fraction)));
  add("released mass", fmt::format("{:.3f} kg", mass));
  add("particle mass", fmt::format("{:.3g} .. {:.3g} kg", 2.0 * min_reduced_mass(c.material),
                                   c.material.density * std::numbers::pi / 6.0 * std::pow(c.material.diameter_max, 3)));
  add("contact stiffness", fmt::format("k_n = {:.4g} N/m, k_s = {:.4g} N/m", s.normal_stiffness, s.shear_stiffness));
  add("contact time", fmt::format("{:.2e} s (pi sqrt(m*/k_n), m* = {:.3g} kg)", contact_time(c.material, s),
                                  min_reduced_mass(c.material)));
  add("time step",
      fmt::format("{:.2e} s ({})", automatic_time_step(c.material, s),
                  s.time_step > 0 ? "given" : fmt::format("{} of the contact time", s.time_step_fraction)));
  add("steps",
      fmt::format("{:.0f} to t = {} s", c.output.end_time / automatic_time_step(c.material, s), c.output.end_time));
  add("damping ratio (P1)",
      fmt::format("{:.4f} for e = {}", damping_ratio_paper(c.material.restitution), c.material.restitution));
  add("Hertz rod stiffness (P4, P5)",
      fmt::format("{:.0f} N/m for E = {:.3g} Pa, d = {} m, u = {:.3g} m (E = 2G(1+nu) = {:.3g} Pa gives {:.0f} N/m)",
                  rod_stiffness(s.youngs_modulus, 0.005, s.hertz_overlap), s.youngs_modulus, 0.005, s.hertz_overlap,
                  2 * s.shear_modulus * (1 + s.poisson_ratio),
                  rod_stiffness(2 * s.shear_modulus * (1 + s.poisson_ratio), 0.005, s.hertz_overlap)));
  add("friction", fmt::format("mu particle = tan {} = {:.3f}, mu wall = tan {} = {:.3f}",
                              c.material.internal_friction_deg, std::tan(deg_to_rad(c.material.internal_friction_deg)),
                              c.material.basal_friction_deg, std::tan(deg_to_rad(c.material.basal_friction_deg))));
  return out;
}

}  // namespace cf::dem
