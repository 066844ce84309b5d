#pragma once
// Coulomb basal friction (docs/physics.md §3): mu = tan(delta), moving or at rest, delta the
// case's material.basal_friction_deg; no keys of its own.
#include <array>
#include <cmath>
#include <string_view>

#include "core/case.hpp"
#include "core/chute.hpp"
#include "core/keys.hpp"
#include "core/section_reader.hpp"

namespace cf::sh {

struct Coulomb {
  static constexpr std::string_view name = "coulomb";
  static constexpr std::array<KeySpec, 0> keys{};
  static Coulomb read(SectionReader&, const Case& c) { return {std::tan(deg_to_rad(c.material.basal_friction_deg))}; }

  double tan_delta = 0;
  // The most a layer of depth h at rest can hold, and the speed after a step dt of a layer
  // moving at `speed` under the normal load `load` (g_cos = g cos(zeta)), before the clamp at 0.
  double static_limit(double /*h*/) const { return tan_delta; }
  double moving_speed(double /*h*/, double speed, double dt, double load, double /*g_cos*/) const {
    return speed - dt * tan_delta * load;
  }
};

}  // namespace cf::sh
