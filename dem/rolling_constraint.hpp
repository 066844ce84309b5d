#pragma once
// The paper's rolling constraint (docs/physics.md §2; (P7, P8)), after the second half kick
// (or before it, dem.spin_phase):
//   omega <- k_lambda^(dt / lambda) omega,  k_lambda = 1 / (1 + c^n),  1 without contacts,
// c the particle's contacts (particles and walls). A viscous drag on the spin: no static
// rolling resistance (a sphere on a slope rolls at a terminal speed).
#include <fmt/format.h>

#include <cmath>
#include <string>
#include <string_view>

#include "dem/rolling.hpp"

namespace cf::dem {

// k_lambda^(dt / lambda) for c contacts.
inline double rolling_factor(int contacts, double exponent, double dt, double retarding_time) {
  if (contacts == 0) return 1.0;                                                     // (P7): free rotation
  const double k = 1.0 / (1.0 + std::pow(static_cast<double>(contacts), exponent));  // (P7)
  return std::pow(k, dt / retarding_time);                                           // (P8)
}

struct ConstraintRolling {
  static constexpr std::string_view name = "constraint";
  static constexpr bool uses_rolling_load = false;  // needs the sum of R* F_n
  struct Prepared {                                 // the factor per contact count
    static constexpr int size = 32;
    double factor[size];
  };
  static Prepared prepare(const SpinParams& m) {
    Prepared t;
    for (int c = 0; c < Prepared::size; ++c) t.factor[c] = rolling_factor(c, m.exponent, m.dt, m.retarding_time);
    return t;
  }
  static std::string describe(const SpinParams& m) {
    return fmt::format("constraint (P7, P8): n = {}, lambda = {} s", m.exponent, m.retarding_time);
  }
  static void spin_phase(V3& omega, int contacts, double, double, const SpinParams& m, const Prepared& t) {
    omega = (contacts < Prepared::size ? t.factor[contacts]
                                       : rolling_factor(contacts, m.exponent, m.dt, m.retarding_time)) *
            omega;
  }
};

}  // namespace cf::dem
