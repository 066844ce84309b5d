#include "compare/inputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace cf::compare {

const std::vector<std::string> dem_contract = {
    "time",         "mass",   "diameter",      "x",      "y", "z", "u", "v", "w", "base_force_s", "base_force_y",
    "base_force_n", "active", "mass_retained", "front_s"};
const std::vector<std::string> sh_contract = {"time", "s", "y", "h", "u", "v", "mass_retained", "front_s"};

void require_variables(const nc::Reader& f, const std::vector<std::string>& names, std::string_view what) {
  for (const auto& n : names)
    if (!f.has_var(n))
      throw InputError(fmt::format("{}: missing contract variable '{}' (a {} file needs {})", f.path().string(), n,
                                   what, fmt::join(names, ", ")));
}

Case stored_case(const nc::Reader& f, const std::vector<std::string>& overrides) {
  for (const auto& o : overrides)
    if (o.rfind("compare.", 0) != 0)
      throw InputError(
          fmt::format("--set {}: compare reads the case stored in its input files; only [compare] keys "
                      "(--set compare.KEY=VALUE) can be changed",
                      o));
  const std::string text = f.att_text("case");
  if (text.empty())
    throw InputError(
        fmt::format("{}: missing global attribute 'case' (the resolved case of the run)", f.path().string()));
  return read_case_text(text, fmt::format("{} (attribute case)", f.path().string()), overrides);
}

void check_same_geometry(const Case& a, const Case& b, const std::string& an, const std::string& bn) {
  std::vector<std::string> diff;
  auto cmp = [&](const char* key, double x, double y) {
    if (std::abs(x - y) > 1e-9 * std::max({1.0, std::abs(x), std::abs(y)}))
      diff.push_back(fmt::format("{} = {} in {}, {} in {}", key, x, an, y, bn));
  };
  cmp("chute.shape", a.chute.shape == ChuteShape::plane, b.chute.shape == ChuteShape::plane);
  cmp("chute.inclination_deg", a.chute.inclination_deg, b.chute.inclination_deg);
  cmp("chute.upper_length", a.chute.upper_length, b.chute.upper_length);
  cmp("chute.transition_length", a.chute.transition_length, b.chute.transition_length);
  cmp("chute.runout_length", a.chute.runout_length, b.chute.runout_length);
  cmp("chute.width", a.chute.width, b.chute.width);
  if (a.dam.present != b.dam.present) {
    diff.push_back(fmt::format("[dam] {} in {}, {} in {}", a.dam.present ? "present" : "absent", an,
                               b.dam.present ? "present" : "absent", bn));
  } else if (a.dam.present) {
    cmp("dam.position", a.dam.position, b.dam.position);
    cmp("dam.height", a.dam.height, b.dam.height);
    cmp("dam.width", a.dam.width, b.dam.width);
    cmp("dam.thickness", a.dam.thickness, b.dam.thickness);
  }
  if (!diff.empty())
    throw InputError(
        fmt::format("{} and {} are from different cases (geometry differs): {}", an, bn, fmt::join(diff, "; ")));
}

DemInput open_dem(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  DemInput d;
  d.file = std::make_unique<nc::Reader>(path);
  const nc::Reader& f = *d.file;
  require_variables(f, dem_contract, "DEM output (dem.nc)");
  d.kase = stored_case(f, overrides);
  d.particles = f.dim("particle");
  d.time = f.get_double("time");
  d.mass = f.get_double("mass");
  d.radius = f.get_double("diameter");
  for (double& r : d.radius) r *= 0.5;
  d.mass_retained = f.get_double("mass_retained");
  d.front_s = f.get_double("front_s");
  if (d.time.empty()) throw InputError(fmt::format("{}: no time records", path.string()));
  if (!std::is_sorted(d.time.begin(), d.time.end()))
    throw InputError(fmt::format("{}: time is not increasing", path.string()));
  for (const auto* v : {&d.mass_retained, &d.front_s})
    if (v->size() != d.time.size())
      throw InputError(fmt::format("{}: mass_retained and front_s must be on the time dimension", path.string()));
  return d;
}

void read_snapshot(const DemInput& d, const Chute& chute, std::size_t k, Particles& out) {
  const std::vector<std::size_t> start{k, 0}, count{1, d.particles};
  const nc::Reader& f = *d.file;
  const std::vector<float> active = f.get_float("active", start, count);
  std::vector<std::size_t> keep;
  keep.reserve(d.particles);
  for (std::size_t i = 0; i < d.particles; ++i)
    if (active[i] > 0.5f) keep.push_back(i);
  const std::size_t na = keep.size();
  auto gather = [&](const char* name) {
    const std::vector<float> all = f.get_float(name, start, count);
    std::vector<double> v(na);
    for (std::size_t q = 0; q < na; ++q) v[q] = all[keep[q]];
    return v;
  };
  const auto x = gather("x"), y = gather("y"), z = gather("z"), u = gather("u"), v = gather("v"), w = gather("w");
  out.resize(na);
  to_chute_frame(chute, x, y, z, u, v, w, out);
  out.force_s = gather("base_force_s");
  out.force_y = gather("base_force_y");
  out.force_n = gather("base_force_n");
  for (std::size_t q = 0; q < na; ++q) {
    out.mass[q] = d.mass[keep[q]];
    out.radius[q] = d.radius[keep[q]];
  }
}

ShInput open_sh(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  ShInput sh;
  sh.file = std::make_unique<nc::Reader>(path);
  const nc::Reader& f = *sh.file;
  require_variables(f, sh_contract, "Savage-Hutter output (sh.nc)");
  sh.kase = stored_case(f, overrides);
  sh.time = f.get_double("time");
  sh.grid.s = f.get_double("s");
  sh.grid.y = f.get_double("y");
  sh.mass_retained = f.get_double("mass_retained");
  sh.front_s = f.get_double("front_s");
  if (sh.time.empty()) throw InputError(fmt::format("{}: no time records", path.string()));
  if (!std::is_sorted(sh.time.begin(), sh.time.end()))
    throw InputError(fmt::format("{}: time is not increasing", path.string()));
  if (sh.grid.s.size() < 2 || sh.grid.y.empty())
    throw InputError(fmt::format("{}: the grid needs at least 2 cells along s and 1 across", path.string()));
  const auto& ch = sh.kase.chute;
  sh.grid.ds = (ch.upper_length + ch.transition_length + ch.runout_length) / static_cast<double>(sh.grid.s.size());
  sh.grid.dy = ch.width / static_cast<double>(sh.grid.y.size());
  const std::size_t cells = sh.grid.ns() * sh.grid.ny();
  sh.solid.assign(cells, 0);
  if (f.has_var("solid")) {
    const auto solid = f.get_double("solid");
    if (solid.size() == cells)
      for (std::size_t c = 0; c < cells; ++c) sh.solid[c] = solid[c] > 0.5;
  }
  return sh;
}

void check_grid(const ShInput& sh, const Case& expected) {
  const auto& ch = expected.chute;
  const Grid g =
      make_grid(ch.upper_length + ch.transition_length + ch.runout_length, ch.width, sh.grid.ns(), sh.grid.ny());
  auto same = [](const std::vector<double>& a, const std::vector<double>& b, double tol) {
    for (std::size_t i = 0; i < a.size(); ++i)
      if (std::abs(a[i] - b[i]) > tol) return false;
    return true;
  };
  if (!same(sh.grid.s, g.s, 1e-6 * g.ds + 1e-9) || !same(sh.grid.y, g.y, 1e-6 * g.dy + 1e-9))
    throw InputError(
        fmt::format("{}: its s, y coordinates are not the cell centres of a {} x {} grid over the "
                    "chute of the DEM case (length {} m, width {} m): different cases",
                    sh.file->path().string(), g.ns(), g.ny(), g.ds * static_cast<double>(g.ns()), ch.width));
}

void read_sh(const ShInput& sh, std::size_t k, ShFields& out) {
  const std::size_t ns = sh.grid.ns(), ny = sh.grid.ny();
  const std::vector<std::size_t> start{k, 0, 0}, count{1, ny, ns};
  out.resize(ns * ny);
  out.h = sh.file->get_double("h", start, count);
  out.u = sh.file->get_double("u", start, count);
  out.v = sh.file->get_double("v", start, count);
  for (std::size_t c = 0; c < out.h.size(); ++c) {
    if (std::isnan(out.h[c]) || out.h[c] < 0.0) out.h[c] = 0.0;
    if (std::isnan(out.u[c])) out.u[c] = 0.0;
    if (std::isnan(out.v[c])) out.v[c] = 0.0;
  }
}

Bracket bracket(std::span<const double> times, double t) {
  if (times.size() < 2 || t <= times.front()) return {0, 0.0};
  if (t >= times.back()) return {times.size() - 2, 1.0};
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  const std::size_t k = static_cast<std::size_t>(it - times.begin()) - 1;
  const double dt = times[k + 1] - times[k];
  return {k, dt > 0 ? (t - times[k]) / dt : 0.0};
}

double interpolate(std::span<const double> a, const Bracket& b) {
  if (a.size() == 1) return a[0];
  return (1.0 - b.w) * a[b.k] + b.w * a[b.k + 1];
}

double record_time_tolerance(const std::filesystem::path& dem_nc) {
  const nc::Reader r(dem_nc);
  return r.has_att("time_step") ? std::max(1e-6, 0.5 * r.att_double("time_step")) : 1e-6;
}

TimeMatch match_times(std::span<const double> dem, std::span<const double> sh, const std::string& dem_name,
                      const std::string& sh_name, double tol) {
  TimeMatch m;
  for (std::size_t k = 0; k < dem.size(); ++k) {
    if (dem[k] < sh.front() - tol || dem[k] > sh.back() + tol) continue;
    m.dem_records.push_back(k);
    const auto it = std::lower_bound(sh.begin(), sh.end(), dem[k] - tol);
    const bool matched = it != sh.end() && std::abs(*it - dem[k]) <= tol;
    m.times.push_back(matched ? *it : dem[k]);
    if (!matched) m.exact = false;
  }
  if (m.dem_records.empty())
    throw InputError(fmt::format("the time ranges do not overlap: {} has t in [{}, {}] s, {} has t in [{}, {}] s",
                                 dem_name, dem.front(), dem.back(), sh_name, sh.front(), sh.back()));
  return m;
}

}  // namespace cf::compare
