#pragma once
// Rolling models of the DEM (docs/physics.md §2, §6; docs/dem.md "Sub-models"), two kinds that
// combine (dem/models.hpp lists both):
//  - a spin model (`dem.rolling`) acts on each particle's angular velocity once per step, after
//    the second half kick (or before it, dem.spin_phase): `prepare(params)` once per pass, then `spin_phase(omega,
//    contacts, rolling_load, inv_inertia, params, prepared)` (rolling_load is summed only if the model says
//    `uses_rolling_load`); `describe(params)` is its line in `check`;
//  - a rolling resistance (`dem.rolling_resistance`) is a torque of each contact, evaluated with
//    the contact force in the pair and wall passes: `torque(geometry, params, force, history, dt)`
//    returns the torque on i (its partner takes the opposite; `has_torque`); `has_history` says
//    whether it keeps a vector per contact (kept like the tangential spring: across rebuilds,
//    sorts and resumes); a model with a torque says with `uses_inertia(params)` whether it reads
//    the pair's I_r (ContactGeometry::rolling_inertia); `describe(params)` is its line in `check`.
// "free" and "none" do nothing. rolling_load is the sum of R* F_n over the particle's contacts, N m.
#include <string>
#include <string_view>

#include "dem/contact.hpp"

namespace cf::dem {

// What a spin model may use.
struct SpinParams {
  double exponent = 0.75;        // n of (P7)
  double retarding_time = 0.01;  // lambda of (P8), s
  double friction = 0.0;         // mu_r, dimensionless
  double dt = 0.0;               // s
  bool before_kick = false;      // the spin phase before the second half kick (dem.spin_phase)
};

struct FreeRolling {
  static constexpr std::string_view name = "free";
  static constexpr bool uses_rolling_load = false;  // needs the sum of R* F_n
  struct Prepared {};
  static Prepared prepare(const SpinParams&) { return {}; }
  static void spin_phase(V3&, int, double, double, const SpinParams&, const Prepared&) {}
  static std::string describe(const SpinParams&) { return "free"; }
};

struct NoRollingResistance {
  static constexpr std::string_view name = "none";
  static constexpr bool has_history = false;
  static constexpr bool has_torque = false;
  static V3 torque(const ContactGeometry&, const ContactParams&, const ContactForce&, V3&, double) { return {}; }
  static std::string describe(const ContactParams&) { return "none"; }
};

}  // namespace cf::dem
