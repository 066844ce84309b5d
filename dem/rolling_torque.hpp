#pragma once
// The rolling-friction torque of the paper's (P9) (docs/physics.md §2), after the second half
// kick, with a dimensionless mu_r (`dem.rolling_friction`, the coefficient of the EPSD model
// too) and each contact's lever arm R*:
//   M = -mu_r (sum over the contacts of R* F_n) omega / |omega|,
// which slows the spin by at most |omega| within a step and never reverses it. Against a wall
// R* = r: a sphere on a plane feels at most mu_r r F_n, as with "epsd" at full mobilisation.
#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <string_view>

#include "dem/rolling.hpp"

namespace cf::dem {

struct TorqueRolling {
  static constexpr std::string_view name = "torque";
  static constexpr bool uses_rolling_load = true;  // needs the sum of R* F_n
  struct Prepared {};
  static Prepared prepare(const SpinParams&) { return {}; }
  static std::string describe(const SpinParams& m) {
    return fmt::format("rolling torque (P9): M = -mu_r sum(R* F_n), mu_r = {}", m.friction);
  }
  static void spin_phase(V3& omega, int, double rolling_load, double inv_inertia, const SpinParams& m,
                         const Prepared&) {
    const double w = norm(omega);
    if (w == 0.0) return;
    const double dw = m.friction * rolling_load * inv_inertia * m.dt;
    omega = std::max(0.0, 1.0 - dw / w) * omega;
  }
};

}  // namespace cf::dem
