#include "dem/settings.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "core/section_reader.hpp"
#include "dem/restitution.hpp"

namespace cf::dem {

namespace {

using enum KeyType;

constexpr std::string_view restitution_models[] = {"exact", "paper"};
constexpr std::string_view engines[] = {"chuteflow", "lammps"};
constexpr std::string_view spin_phases[] = {"after_kick", "before_kick"};

// docs/physics.md §2; paper §3 and §4.
constexpr KeySpec keys[] = {
    {.name = "contact", .type = choice, .choices = ContactLaws::names, .meaning = "contact law"},
    {.name = "restitution_model",
     .type = choice,
     .choices = restitution_models,
     .meaning = "damping ratio solved so that the no-tension contact restitutes material.restitution, or (P1) as "
                "printed"},
    {.name = "normal_stiffness",
     .number = 1200.0,
     .unit = "N/m",
     .range = Range::closed(1e-3, 1e12),
     .meaning = "contact stiffness k_n"},
    {.name = "shear_stiffness",
     .unit = "N/m",
     .range = Range::closed(1e-3, 1e12),
     .meaning = "k_s",
     .default_doc = "normal_stiffness"},
    {.name = "ball_normal_stiffness",
     .unit = "N/m",
     .range = Range::closed(0.0, 1e12),
     .meaning = "when > 0: contact stiffness from the ball stiffness (P6), k_n = k_B / 2"},
    {.name = "ball_shear_stiffness",
     .unit = "N/m",
     .range = Range::closed(0.0, 1e12),
     .meaning = "when > 0 with ball_normal_stiffness: k_s = k_B / 2"},
    {.name = "shear_damping_ratio",
     .number = 0.0912,
     .range = Range::closed(0.0, 1.0),
     .meaning = "viscous shear damping eta_s"},
    {.name = "shear_modulus",
     .number = 2.9e10,
     .unit = "Pa",
     .range = Range::closed(1e3, 1e12),
     .meaning = "G of Hertz-Mindlin (P3)"},
    {.name = "poisson_ratio", .number = 0.3, .range = Range::open(-1.0, 0.5), .meaning = "nu of Hertz-Mindlin (P3)"},
    {.name = "youngs_modulus",
     .number = 7.6e10,
     .unit = "Pa",
     .range = Range::closed(1e3, 1e12),
     .meaning = "E of the rod stiffness derivation (P4), printed by check"},
    {.name = "hertz_overlap",
     .number = 1e-8,
     .unit = "m",
     .range = Range::open_closed(0.0, 1e-3),
     .meaning = "mean overlap u of (P5), printed by check"},
    {.name = "rolling",
     .type = choice,
     .choices = SpinModels::names,
     .meaning = "rolling constraint (P7, P8), rolling torque (P9), or free rotation"},
    {.name = "rolling_exponent", .number = 0.75, .range = Range::closed(0.0, 10.0), .meaning = "n of (P7)"},
    {.name = "retarding_time",
     .number = 0.01,
     .unit = "s",
     .range = Range::open_closed(0.0, 1e3),
     .meaning = "lambda of (P8)"},
    {.name = "spin_phase",
     .type = choice,
     .choices = spin_phases,
     .meaning = "the rolling model's spin phase (the constraint (P8) or the torque (P9)) after the second half "
                "kick, or before it (on the spin of the last half step)"},
    {.name = "rolling_friction",
     .range = Range::closed(0.0, 1.0),
     .meaning = "mu_r, dimensionless: the largest rolling torque of a contact is mu_r R* F_n, for rolling = "
                "\"torque\" (P9) and rolling_resistance = \"epsd\""},
    {.name = "rolling_resistance",
     .type = choice,
     .choices = RollingResistances::names,
     .meaning = "elastic-plastic spring-dashpot rolling resistance per contact (docs/dem.md), combines with rolling"},
    {.name = "rolling_damping",
     .range = Range::closed(0.0, 1.0),
     .meaning = "eta_r of the epsd rolling dashpot, C_r = eta_r 2 sqrt(I_r k_r)"},
    {.name = "local_damping",
     .range = Range::closed(0.0, 1.0),
     .meaning = "PFC local damping, 0 for gravity-driven flow (paper §3)"},
    {.name = "time_step_fraction",
     .number = default_time_step_fraction,
     .range = Range::closed(1e-4, 0.2),
     .meaning = "automatic step as a fraction of the smallest contact time t_c = pi sqrt(m*/k_n)"},
    {.name = "time_step",
     .unit = "s",
     .range = Range::closed(0.0, 1.0),
     .meaning = "0 = automatic",
     .allowed_doc = "<= 0.2 t_c"},
    threads_key,
    {.name = "engine",
     .type = choice,
     .choices = engines,
     .meaning = "the flowing phase on our engine, or on LAMMPS with MPI after our settling (docs/scale-out.md)",
     .allowed_doc = "\"lammps\": rolling \"free\", contact \"linear\", local_damping 0, rolling_damping 0"},
    {.name = "ranks",
     .type = integer,
     .number = 1.0,
     .range = Range::closed(1.0, 65536.0),
     .changes_results = false,
     .meaning = "MPI ranks of a LAMMPS run (mpirun -np ranks lmp)"},
    {.name = "neighbour_skin",
     .unit = "m",
     .range = Range::open_closed(0.0, 1.0),
     .meaning = "Verlet skin of the neighbour list; rebuilt when a particle moved by half of it",
     .default_doc = "0.5 x material.diameter_min"},
    {.name = "settle_energy",
     .number = 1e-4,
     .range = Range::open_closed(0.0, 1e3),
     .meaning = "the cap is settled when the mean kinetic energy per particle is below this x m g d (mean mass and "
                "diameter)"},
    {.name = "settle_max_time",
     .number = 3.0,
     .unit = "s",
     .range = Range::open_closed(0.0, 3600.0),
     .meaning = "simulated settling time at most (a warning if the threshold is not reached)"},
    {.name = "grow_time",
     .number = 0.1,
     .unit = "s",
     .range = Range::open_closed(0.0, 100.0),
     .meaning = "inserted particles grow from their lattice size to full size, friction off"},
    {.name = "max_speed",
     .number = 50.0,
     .unit = "m/s",
     .range = Range::open_closed(0.0, 1e4),
     .changes_results = false,
     .meaning = "a faster particle (or NaN) stops the run with exit 3"},
    {.name = "sleep",
     .type = boolean,
     .number = default_sleep,
     .meaning = "particles at rest fall asleep (not integrated, their resting contacts frozen) until a moving "
                "particle touches them (docs/physics.md §2 Sleeping); the settling never sleeps, nor does engine = "
                "\"lammps\""},
};

}  // namespace

const KeyTable key_table{"dem", keys};

namespace {
constexpr double max_steps = 1e10;  // DEM steps in one run: years of wall time beyond this
}  // namespace

Settings read_settings(Case& c) {
  SectionReader r(c, key_table);
  Settings s;
  s.contact = ContactLaws::find(r.choice("contact"));
  s.restitution_model = r.choice("restitution_model") == "exact" ? RestitutionModel::exact : RestitutionModel::paper;
  s.normal_stiffness = r.real("normal_stiffness");
  s.shear_stiffness = r.real("shear_stiffness", s.normal_stiffness);
  s.ball_normal_stiffness = r.real("ball_normal_stiffness");
  s.ball_shear_stiffness = r.real("ball_shear_stiffness");
  if (s.ball_normal_stiffness > 0) {  // (P6) for two equal balls: k = k_B / 2
    s.normal_stiffness = 0.5 * s.ball_normal_stiffness;
    s.shear_stiffness = s.ball_shear_stiffness > 0 ? 0.5 * s.ball_shear_stiffness : s.normal_stiffness;
  }
  s.shear_damping_ratio = r.real("shear_damping_ratio");
  s.shear_modulus = r.real("shear_modulus");
  s.poisson_ratio = r.real("poisson_ratio");
  s.youngs_modulus = r.real("youngs_modulus");
  s.hertz_overlap = r.real("hertz_overlap");
  s.rolling = SpinModels::find(r.choice("rolling"));
  s.rolling_exponent = r.real("rolling_exponent");
  s.retarding_time = r.real("retarding_time");
  s.spin_before_kick = r.choice("spin_phase") == "before_kick";
  s.rolling_friction = r.real("rolling_friction");
  s.rolling_resistance = RollingResistances::find(r.choice("rolling_resistance"));
  s.rolling_damping = r.real("rolling_damping");
  s.local_damping = r.real("local_damping");
  s.time_step_fraction = r.real("time_step_fraction");
  s.time_step = r.real("time_step");
  const double bound = 0.2 * contact_time(c.material, s);
  if (s.time_step > bound)
    r.fail("time_step",
           fmt::format("exceeds 0.2 of the smallest contact time t_c = pi sqrt(m*/k_n) = {:.3g} s; "
                       "the largest stable step here is {:.3g} s (0 chooses {:.3g} s)",
                       contact_time(c.material, s), bound, s.time_step_fraction * contact_time(c.material, s)));
  // check refuses what cannot run: fewer than one step, or more than any machine finishes.
  const double steps = c.output.end_time / automatic_time_step(c.material, s);
  if (!(steps >= 1.0 && steps <= max_steps))
    r.fail(s.time_step > 0 ? "time_step" : "time_step_fraction",
           fmt::format("gives {:.3g} DEM steps of {:.3g} s to output.end_time = {} s (t_c = {:.3g} s); a run needs "
                       "1 to {:.0e} steps",
                       steps, automatic_time_step(c.material, s), c.output.end_time, contact_time(c.material, s),
                       max_steps));
  s.threads = r.integer("threads");
  s.engine = r.choice("engine") == "lammps" ? Engine::lammps : Engine::chuteflow;
  s.ranks = r.integer("ranks");
  if (s.engine == Engine::lammps) {  // what the LAMMPS input can express (dem/lammps/input.hpp)
    if (s.rolling != SpinModels::index<FreeRolling>)
      r.fail("rolling", fmt::format("\"{}\" has no LAMMPS counterpart; with engine = \"lammps\" use rolling = "
                                    "\"free\" (--set dem.rolling=free)",
                                    SpinModels::names[s.rolling]));
    if (s.contact != ContactLaws::index<LinearLaw>)
      r.fail("contact", "engine = \"lammps\" maps the linear law only; use contact = \"linear\"");
    if (s.local_damping > 0) r.fail("local_damping", "engine = \"lammps\" has no local damping; use 0");
    if (s.rolling_resistance != RollingResistances::index<NoRollingResistance> && s.rolling_damping > 0)
      r.fail("rolling_damping",
             "engine = \"lammps\" maps the epsd rolling resistance onto `rolling sds` without its dashpot "
             "(one gamma_roll cannot hold each pair's 2 eta_r sqrt(I_r k_r)); use rolling_damping = 0");
  }
  s.neighbour_skin = r.real("neighbour_skin", 0.5 * c.material.diameter_min);
  s.settle_energy = r.real("settle_energy");
  s.settle_max_time = r.real("settle_max_time");
  s.grow_time = r.real("grow_time");
  s.max_speed = r.real("max_speed");
  s.sleep = r.flag("sleep");
  if (exact_restitution(s) && s.restitution_model == RestitutionModel::exact &&
      c.material.restitution < min_exact_restitution)
    r.fail("restitution_model",
           fmt::format("material.restitution = {} cannot be reached by a linear contact that may not pull (the "
                       "smallest is {}); use restitution_model = \"paper\"",
                       c.material.restitution, min_exact_restitution));
  s.normal_damping_ratio = normal_damping_ratio(c.material.restitution, s);
  r.finish();
  return s;
}

double min_reduced_mass(const MaterialParams& m) {
  const double d = m.diameter_min;
  return 0.5 * m.density * std::numbers::pi / 6.0 * d * d * d;
}

ContactParams contact_params(const Settings& s) {
  ContactParams p;
  p.normal_stiffness = s.normal_stiffness;
  p.shear_stiffness = s.shear_stiffness;
  p.normal_damping_ratio = s.normal_damping_ratio;
  p.shear_damping_ratio = s.shear_damping_ratio;
  p.effective_modulus = effective_modulus(s);
  p.effective_shear_modulus = effective_shear_modulus(s);
  p.rolling_friction = s.rolling_friction;
  p.rolling_damping = s.rolling_damping;
  return p;
}

bool exact_restitution(const Settings& s) {
  return ContactLaws::visit(s.contact, [](auto law) { return decltype(law)::exact_restitution; });
}

double effective_modulus(const Settings& s) {
  const double E = 2.0 * s.shear_modulus * (1.0 + s.poisson_ratio);
  return E / (2.0 * (1.0 - s.poisson_ratio * s.poisson_ratio));
}

double effective_shear_modulus(const Settings& s) { return s.shear_modulus / (2.0 * (2.0 - s.poisson_ratio)); }

double normal_damping_ratio(double e, const Settings& s) {
  if (exact_restitution(s) && s.restitution_model == RestitutionModel::exact) return exact_damping_ratio(e);
  return damping_ratio_paper(e);
}

double contact_time(const MaterialParams& m, const Settings& s) {
  const ContactParams p = contact_params(s);
  return ContactLaws::visit(s.contact, [&](auto law) {
    return decltype(law)::contact_time(min_reduced_mass(m), 0.25 * m.diameter_min, 5.0, p);
  });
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
  const double e = c.material.restitution, eta_p = damping_ratio_paper(e);
  add("damping ratio (P1)", fmt::format("{:.4f} for e = {}: with no tension the contact ends early and restitutes "
                                        "{:.4f} (restitution_model \"paper\")",
                                        eta_p, e, no_tension_restitution(eta_p)));
  if (e >= min_exact_restitution)
    add("damping ratio (exact)", fmt::format("{:.4f}: the no-tension contact restitutes {:.4f} = e "
                                             "(restitution_model \"exact\")",
                                             exact_damping_ratio(e), no_tension_restitution(exact_damping_ratio(e))));
  add("restitution model",
      fmt::format("{} (eta_n = {:.4f})", s.restitution_model == RestitutionModel::exact ? "exact" : "paper",
                  s.normal_damping_ratio));
  ContactLaws::visit(s.contact, [&](auto law) {  // the law's own line, if it has one
    using Law = decltype(law);
    if (!Law::title.empty()) add(std::string(Law::title), Law::summary(contact_params(s), contact_time(c.material, s)));
  });
  add("Hertz rod stiffness (P4, P5)",
      fmt::format("{:.0f} N/m for E = {:.3g} Pa, d = {} m, u = {:.3g} m (E = 2G(1+nu) = {:.3g} Pa gives {:.0f} N/m)",
                  rod_stiffness(s.youngs_modulus, 0.005, s.hertz_overlap), s.youngs_modulus, 0.005, s.hertz_overlap,
                  2 * s.shear_modulus * (1 + s.poisson_ratio),
                  rod_stiffness(2 * s.shear_modulus * (1 + s.poisson_ratio), 0.005, s.hertz_overlap)));
  add("friction", fmt::format("mu particle = tan {} = {:.3f}, mu wall = tan {} = {:.3f}",
                              c.material.internal_friction_deg, std::tan(deg_to_rad(c.material.internal_friction_deg)),
                              c.material.basal_friction_deg, std::tan(deg_to_rad(c.material.basal_friction_deg))));
  add("rotation", SpinModels::visit(s.rolling, [&](auto model) {
        return decltype(model)::describe(
            {s.rolling_exponent, s.retarding_time, s.rolling_friction, 0.0, s.spin_before_kick});
      }));
  add("rolling resistance", RollingResistances::visit(s.rolling_resistance, [&](auto model) {
        return decltype(model)::describe(contact_params(s));
      }));
  add("neighbour skin", fmt::format("{:.2g} m", s.neighbour_skin));
  return out;
}

}  // namespace cf::dem
