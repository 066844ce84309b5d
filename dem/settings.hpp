#pragma once
// The [dem] section of a case (docs/case-files.md) and the quantities derived from it.
#include <string>
#include <vector>

#include "core/case.hpp"
#include "core/keys.hpp"
#include "core/run_options.hpp"
#include "dem/models.hpp"

namespace cf::dem {

// The automatic step, as a fraction of the smallest contact time (docs/physics.md §2 "Time step").
inline constexpr double default_time_step_fraction = 0.1;
// Particles at rest fall asleep in the flow (docs/physics.md §2 "Sleeping").
inline constexpr bool default_sleep = true;

enum class RestitutionModel { exact, paper };
enum class Engine { chuteflow, lammps };  // dem.engine: ours, or LAMMPS with MPI (docs/scale-out.md)

struct Settings {
  std::size_t contact = ContactLaws::index<LinearLaw>;  // the law, in ContactLaws (dem/models.hpp)
  RestitutionModel restitution_model = RestitutionModel::exact;
  double normal_stiffness = 1200.0;  // contact stiffness k_n, N/m (paper §4)
  double shear_stiffness = 1200.0;   // k_s = k_n in the paper
  double ball_normal_stiffness = 0;  // > 0: contact stiffness from ball stiffness, (P6)
  double ball_shear_stiffness = 0;
  double shear_damping_ratio = 0.0912;  // eta_s
  double shear_modulus = 2.9e10;        // G, Pa (quartz, paper §4)
  double poisson_ratio = 0.3;
  double youngs_modulus = 7.6e10;                              // E as quoted in the paper §4, for (P4)
  double hertz_overlap = 1e-8;                                 // mean overlap u of (P5), m
  std::size_t rolling = SpinModels::index<ConstraintRolling>;  // in SpinModels (dem/models.hpp)
  double rolling_exponent = 0.75;                              // n of (P7)
  double retarding_time = 0.01;                                // lambda of (P8), s
  bool spin_before_kick = false;                               // dem.spin_phase = "before_kick"
  double rolling_friction = 0.0;                               // mu_r, dimensionless: torque model (P9) and EPSD
  std::size_t rolling_resistance = RollingResistances::index<NoRollingResistance>;  // in RollingResistances
  double rolling_damping = 0.0;                                                     // eta_r of the EPSD rolling dashpot
  double local_damping = 0.0;                              // PFC local damping, 0 for gravity-driven flow (paper §3)
  double time_step = 0.0;                                  // s; 0 = automatic
  double time_step_fraction = default_time_step_fraction;  // of the smallest contact time
  long threads = 0;                                        // 0 = all cores
  Engine engine = Engine::chuteflow;
  long ranks = 1;  // MPI ranks of a LAMMPS run
  // Neighbour list and release (docs/case-files.md).
  double neighbour_skin = 0.002;  // m
  double settle_energy = 1e-4;    // settled when mean kinetic energy < this x m g d (means)
  double settle_max_time = 3.0;   // s of simulated settling at most
  double grow_time = 0.1;         // s: inserted particles grow to full size (friction off)
  double max_speed = 50.0;        // m/s: a faster particle stops the run (exit 3)
  bool sleep = default_sleep;     // dem.sleep: particles at rest fall asleep in the flow
  // Derived: normal damping ratio (linear: eta_n; Hertz-Mindlin: beta).
  double normal_damping_ratio = 0.0;
};

// The keys of [dem], declared once (core/keys.hpp).
extern const KeyTable key_table;

Settings read_settings(Case& c);

// Smallest particle-particle reduced mass m* = m_min / 2 and the undamped contact time
// contact time of the law (docs/physics.md §2): linear t_c = pi sqrt(m* / k_n); Hertz-Mindlin
// 2.87 (m*^2 / (R* E*^2 v))^(1/5) at the impact speed v = 5 m/s (the flow's largest), R* = d_min / 4.
double min_reduced_mass(const MaterialParams& m);
// The contact parameters of the settings (stiffnesses, damping ratios, moduli; friction 0.5).
ContactParams contact_params(const Settings& s);
// Whether the settings' law has the exact no-tension damping ratio (restitution_model "exact").
bool exact_restitution(const Settings& s);
double contact_time(const MaterialParams& m, const Settings& s);
double automatic_time_step(const MaterialParams& m, const Settings& s);
// Hertz-Mindlin effective moduli of two equal spheres: E* = E / (2 (1 - nu^2)), G* = G / (2 (2 - nu)),
// E = 2 G (1 + nu).
double effective_modulus(const Settings& s);
double effective_shear_modulus(const Settings& s);
// Normal damping ratio for the restitution: the exact no-tension root or (P1).
double normal_damping_ratio(double restitution, const Settings& s);
// Damping ratio of (P1): eta = -ln e / sqrt(ln^2 e + pi^2).
double damping_ratio_paper(double restitution);
// Linear stiffness of a rod through a Hertzian contact area (P4, P5).
double rod_stiffness(double youngs_modulus, double diameter, double overlap);

std::vector<DerivedLine> describe(const Case& c, const Settings& s);

}  // namespace cf::dem
