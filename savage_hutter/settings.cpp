#include "savage_hutter/settings.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "core/constants.hpp"
#include "core/section_reader.hpp"

namespace cf::sh {

namespace {

using enum KeyType;

constexpr std::string_view schemes[] = {"central_upwind", "noc"};
constexpr std::string_view limiters[] = {"minmod", "superbee", "woodward", "vanleer"};
constexpr std::string_view earth_pressures[] = {"savage_hutter", "isotropic"};
constexpr std::string_view obstacles[] = {"wall", "topography"};

// docs/physics.md §3 and §6.
constexpr KeySpec head[] = {
    {.name = "cells_s",
     .type = integer,
     .unit = "count",
     .range = Range::closed(3.0, 100000.0),
     .meaning = "cells along s",
     .default_doc = "about 5 mm cells"},
    {.name = "cells_y",
     .type = integer,
     .unit = "count",
     .range = Range::closed(1.0, 100000.0),
     .meaning = "cells across; 1 is a one-dimensional run with walls at the sides (docs/savage-hutter.md)",
     .default_doc = "about 5 mm cells",
     .allowed_doc = "1 or >= 3"},
    {.name = "scheme",
     .type = choice,
     .choices = schemes,
     .meaning = "Kurganov-Petrova central-upwind with ARKODE (it holds the dead zone at a dam), or TVD-NOC "
                "(Nessyahu-Tadmor; faster, its dead zone creeps: docs/savage-hutter.md)"},
    {.name = "limiter", .type = choice, .choices = limiters, .meaning = "slope limiter"},
    {.name = "cfl",
     .number = 0.45,
     .range = Range::open_closed(0.0, 0.5),
     .meaning = "CFL number; the schemes are stable up to 0.5"},
    {.name = "dry_depth",
     .number = 1e-4,
     .unit = "m",
     .range = Range::open_closed(0.0, 1.0),
     .meaning = "wet/dry threshold"},
    {.name = "earth_pressure", .type = choice, .choices = earth_pressures, .meaning = "K active/passive, or K = 1"},
    {.name = "obstacle",
     .type = choice,
     .choices = obstacles,
     .meaning = "the dam as a bed step of its true height on its footprint (geometry.nc's dam_mask), well-balanced, "
                "in both schemes; \"topography\" names the same treatment (docs/savage-hutter.md)"},
    {.name = "friction",
     .type = choice,
     .choices = FrictionLaws::names,
     .meaning = "basal friction: tan(delta), or Pouliquen-Forterre mu(h, Fr) with its static branch through h_stop"},
};

// After the friction key: the keys of every law (friction.hpp), then these.
constexpr KeySpec tail[] = {
    {.name = "initial_file",
     .type = string,
     .meaning = "h(y, s) (and u, v) on exactly the grid's s, y (else exit 2) instead of the cap; relative to the "
                "case file",
     .allowed_doc = "netCDF file"},
    threads_key,
};

constexpr auto keys = concat_keys(std::to_array(head), FrictionLaws::keys, std::to_array(tail));

}  // namespace

const KeyTable key_table{"sh", keys};

Settings read_settings(Case& c) {
  SectionReader r(c, key_table);
  Settings s;
  const double length = c.chute.upper_length + c.chute.transition_length + c.chute.runout_length;
  s.cells_s = r.integer("cells_s", std::lround(length / 0.005));
  s.cells_y = r.integer("cells_y", std::lround(c.chute.width / 0.005));
  s.scheme = r.choice("scheme") == "noc" ? Scheme::noc : Scheme::central_upwind;
  const std::string lim = r.choice("limiter");
  s.limiter = lim == "minmod"     ? Limiter::minmod
              : lim == "superbee" ? Limiter::superbee
              : lim == "woodward" ? Limiter::woodward
                                  : Limiter::vanleer;
  s.cfl = r.real("cfl");
  s.dry_depth = r.real("dry_depth");
  s.earth_pressure =
      r.choice("earth_pressure") == "isotropic" ? EarthPressure::isotropic : EarthPressure::savage_hutter;
  // The dam is a bed step of its height (dam.hpp) whichever is chosen: "topography" names the same
  // treatment, kept so that older cases read.
  r.choice("obstacle");
  s.friction = FrictionLaws::read(r, c, r.choice("friction"));
  const std::string file = r.text("initial_file");
  if (!file.empty()) {
    std::filesystem::path f(file);
    if (f.is_relative() && c.source.front() != '<') f = std::filesystem::path(c.source).parent_path() / f;
    s.initial_file = f;
  }
  s.threads = r.integer("threads");
  if (s.cells_y != 1 && s.cells_y < 3) r.fail("cells_y", "must be 1 (a one-dimensional run) or at least 3");
  r.finish();
  return s;
}

double cell_length_s(const Case& c, const Settings& s) {
  const double length = c.chute.upper_length + c.chute.transition_length + c.chute.runout_length;
  return length / static_cast<double>(s.cells_s);
}

double cell_length_y(const Case& c, const Settings& s) { return c.chute.width / static_cast<double>(s.cells_y); }

double estimated_cfl_step(const Case& c, const Settings& s) {
  const Chute chute = c.chute_geometry();
  const double drop = chute.Z(c.cap.position) - chute.Z(chute.upper_length() + chute.transition_length());
  const double u = std::sqrt(2.0 * gravity * std::max(drop, 0.0));
  const double h0 = std::cbrt(released_bulk_volume(c) * 3.0 / (2.0 * std::numbers::pi));
  const double speed = u + std::sqrt(gravity * h0);
  double dx = cell_length_s(c, s);
  if (s.cells_y > 1) dx = std::min(dx, cell_length_y(c, s));
  return s.cfl * dx / speed;
}

std::vector<DerivedLine> describe(const Case& c, const Settings& s) {
  std::vector<DerivedLine> out;
  auto add = [&](std::string name, std::string value) { out.push_back({"sh", std::move(name), std::move(value)}); };
  add("grid", fmt::format("{} x {} cells (s x y), {:.2f} mm x {:.2f} mm", s.cells_s, s.cells_y,
                          1e3 * cell_length_s(c, s), 1e3 * cell_length_y(c, s)));
  const double v = released_bulk_volume(c);
  add("released bulk volume",
      fmt::format("{:.4g} m3 (hemisphere of radius {:.1f} mm at solid fraction {})", v,
                  1e3 * std::cbrt(v * 3.0 / (2.0 * std::numbers::pi)), c.material.bulk_solid_fraction));
  add("CFL step", fmt::format("{:.3g} s at CFL {} (estimated from the free-fall speed at the foot of the incline)",
                              estimated_cfl_step(c, s), s.cfl));
  return out;
}

}  // namespace cf::sh
