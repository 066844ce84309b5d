#pragma once
// The basal friction laws, one type per file, and the registry of them (docs/physics.md §3,
// §6). A law is a type with its name (the word of `sh.friction`), its keys in [sh] (KeySpec,
// core/keys.hpp), `read` (its parameters from the case), `static_limit(h)` (mu_s of a layer at
// rest) and `moving_speed(h, speed, dt, load, g_cos)` (the speed a moving layer keeps over a
// step); `apply_friction` uses the last two in the one implicit step that never reverses the
// flow. From the registry follow the choice words, the key table and the reading
// (settings.cpp) and the variant the model holds. The law is chosen once per phase
// (std::visit outside the cell loops), so the loops inline it.
//
// Adding a law: its file friction_<law>.hpp, and its type in the FrictionLaws list below.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string_view>
#include <variant>

#include "savage_hutter/friction_coulomb.hpp"
#include "savage_hutter/friction_pouliquen.hpp"
#include "savage_hutter/physics.hpp"

namespace cf::sh {

// Key specs of several tables, in order, as one array (constant-evaluated).
template <std::size_t... N>
constexpr std::array<KeySpec, (N + ... + 0)> concat_keys(const std::array<KeySpec, N>&... parts) {
  std::array<KeySpec, (N + ... + 0)> out{};
  std::size_t k = 0;
  (..., [&] {
    for (const KeySpec& spec : parts) out[k++] = spec;
  }());
  return out;
}

template <class... Laws>
struct FrictionList {
  using Variant = std::variant<Laws...>;
  static constexpr std::array<std::string_view, sizeof...(Laws)> names{Laws::name...};
  static constexpr auto keys = concat_keys(Laws::keys...);
  // Every law reads its keys (so the resolved case lists them all, and their checks apply
  // whichever is chosen); the law called `chosen` is returned.
  static Variant read(SectionReader& r, const Case& c, std::string_view chosen) {
    Variant out;
    (..., [&] {
      const Laws law = Laws::read(r, c);
      if (Laws::name == chosen) out = law;
    }());
    return out;
  }
};

using FrictionLaws = FrictionList<Coulomb, Pouliquen>;  // the registry: one entry per law
using FrictionLaw = FrictionLaws::Variant;

// Basal friction over a step dt that never reverses the flow (docs/physics.md §3, §6):
//   |U|^{n+1} = max(|U*| - dt mu max(g cos(zeta) + kappa u^2, 0), 0)   along U*,
// with mu = mu_d of the moving layer (Pouliquen: at the new speed, implicitly); a layer whose
// |U*| is at most dt mu_s(h) times the load comes exactly to rest (|U| = 0). For Coulomb
// (mu_s = mu_d) the two tests agree.
template <class Law>
inline State apply_friction(const State& w, double dt, const Law& law, const Column& c, double dry_depth) {
  if (!wet(w.h, dry_depth)) return {w.h, 0.0, 0.0};
  const double u = w.hu / w.h, v = w.hv / w.h;
  const double speed = std::sqrt(u * u + v * v);
  if (speed == 0.0) return {w.h, 0.0, 0.0};
  const double load = std::max(gravity * c.cos_zeta + c.kappa * u * u, 0.0);
  if (speed <= dt * law.static_limit(w.h) * load) return {w.h, 0.0, 0.0};  // the static branch
  const double reduced = law.moving_speed(w.h, speed, dt, load, gravity * c.cos_zeta);
  if (reduced <= 0.0) return {w.h, 0.0, 0.0};
  const double f = reduced / speed;
  return {w.h, w.hu * f, w.hv * f};
}

}  // namespace cf::sh
