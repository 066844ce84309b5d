#pragma once
// Pouliquen-Forterre basal friction (docs/physics.md §6; Pouliquen, Phys. Fluids 1999;
// Forterre & Pouliquen, J. Fluid Mech. 2003):
//   moving:  mu_d(h, Fr) = tan(delta1) + (tan(delta2) - tan(delta1)) / (beta h / (L (Fr + Gamma)) + 1)
//   at rest: mu_s(h)     = tan(delta1) + (tan(delta2) - tan(delta1)) / (1 + h / L)
// Fr = |U| / sqrt(g cos(zeta) h). A layer rests on the slope zeta while tan(zeta) <= mu_s(h),
// that is while h <= h_stop(zeta) = L (tan(delta2) - tan(zeta)) / (tan(zeta) - tan(delta1)), and
// flows steadily and uniformly where mu_d = tan(zeta): Fr = beta h / h_stop(zeta) - Gamma.
#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

#include "core/case.hpp"
#include "core/chute.hpp"
#include "core/keys.hpp"
#include "core/section_reader.hpp"

namespace cf::sh {

struct Pouliquen {
  static constexpr std::string_view name = "pouliquen";
  // Its keys in [sh]; the defaults are the glass beads of Forterre & Pouliquen (2003).
  static constexpr std::array<KeySpec, 5> keys{
      KeySpec{.name = "pouliquen_delta1_deg",
              .number = 21.0,
              .unit = "deg",
              .range = Range::open(0.0, 90.0),
              .meaning = "delta1 of the Pouliquen-Forterre law (Forterre & Pouliquen 2003, glass beads)"},
      KeySpec{.name = "pouliquen_delta2_deg",
              .number = 33.0,
              .unit = "deg",
              .range = Range::open(0.0, 90.0),
              .meaning = "delta2 of the Pouliquen-Forterre law",
              .allowed_doc = "larger than pouliquen_delta1_deg"},
      KeySpec{.name = "pouliquen_beta",
              .number = 0.136,
              .range = Range::positive(),
              .meaning = "beta of the Pouliquen-Forterre law"},
      KeySpec{.name = "pouliquen_L",
              .number = 0.0026,
              .unit = "m",
              .range = Range::positive(),
              .meaning = "L of the Pouliquen-Forterre law (0.65 d for d = 4 mm)"},
      KeySpec{.name = "pouliquen_gamma",
              .number = 0.77,
              .range = Range::non_negative(),
              .meaning = "Gamma of the Pouliquen-Forterre law (0: Pouliquen 1999)"},
  };
  static Pouliquen read(SectionReader& r, const Case&) {
    const double d1 = r.real("pouliquen_delta1_deg"), d2 = r.real("pouliquen_delta2_deg");
    const double beta = r.real("pouliquen_beta"), L = r.real("pouliquen_L"), gamma = r.real("pouliquen_gamma");
    if (d2 <= d1) r.fail("pouliquen_delta2_deg", "must be larger than sh.pouliquen_delta1_deg");
    return {std::tan(deg_to_rad(d1)), std::tan(deg_to_rad(d2)), beta, L, gamma};
  }

  double tan1 = 0, tan2 = 0;  // tan(delta1), tan(delta2)
  double beta = 0.136, L = 0, gamma = 0;
  double dynamic(double h, double speed, double g_cos) const {
    const double fr = speed / std::sqrt(g_cos * h);
    return tan1 + (tan2 - tan1) / (beta * h / (L * (fr + gamma)) + 1.0);
  }
  double static_limit(double h) const { return tan1 + (tan2 - tan1) / (1.0 + h / L); }
  // Implicit in the speed, |U| = |U*| - dt mu_d(h, Fr(|U|)) load (so that a steady layer has
  // mu_d = tan(zeta) at the speed it carries), by fixed-point iteration: its contraction
  // factor dt load d(mu_d)/d|U| is of the order of the CFL step's 1e-3, three steps suffice.
  double moving_speed(double h, double speed, double dt, double load, double g_cos) const {
    double u = speed;
    for (int i = 0; i < 3; ++i) u = std::max(speed - dt * dynamic(h, u, g_cos) * load, 0.0);
    return speed - dt * dynamic(h, u, g_cos) * load;
  }
  double h_stop(double tan_zeta) const { return L * (tan2 - tan_zeta) / (tan_zeta - tan1); }
};

}  // namespace cf::sh
