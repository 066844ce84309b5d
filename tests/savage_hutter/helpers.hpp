#pragma once
// Building test cases for the Savage-Hutter solver from TOML text.
#include <string>
#include <vector>

#include "core/case.hpp"
#include "savage_hutter/settings.hpp"
#include "savage_hutter/solver.hpp"

namespace cf::sh::test {

struct TestCase {
  Case c;
  Settings s;
};

inline TestCase make_case(const std::string& toml, const std::vector<std::string>& overrides = {}) {
  TestCase t{read_case_text(toml, "<test>", overrides), {}};
  t.s = read_settings(t.c);
  return t;
}

// A plane chute of the given length and inclination, 1D by default.
inline std::string plane_case(double length, double inclination_deg, double phi_deg, double delta_deg,
                              double width = 0.1) {
  return "name = \"test\"\n[chute]\nshape = \"plane\"\ninclination_deg = " + std::to_string(inclination_deg) +
         "\nlength = " + std::to_string(length) + "\nwidth = " + std::to_string(width) +
         "\nside_walls = true\n[release]\ncap_position = " + std::to_string(0.5 * width) +
         "\ncap_radius = " + std::to_string(0.45 * width) +
         "\n[material]\ninternal_friction_deg = " + std::to_string(phi_deg) +
         "\nbasal_friction_deg = " + std::to_string(delta_deg) + "\n";
}

}  // namespace cf::sh::test
