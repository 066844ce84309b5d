#include "compare/inputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.hpp"

namespace cf::compare {

void require_variables(const nc::Reader& f, std::span<const nc::Var* const> vars, std::string_view what) {
  for (const nc::Var* v : vars)
    if (!f.has_var(v->name)) {
      std::vector<std::string_view> names;
      for (const nc::Var* n : vars) names.push_back(n->name);
      throw InputError(fmt::format("{}: missing contract variable '{}' (a {} file needs {})", f.path().string(),
                                   v->name, what, fmt::join(names, ", ")));
    }
}

Case stored_case(const nc::Reader& f, const std::vector<std::string>& overrides) {
  for (const auto& o : overrides)
    if (o.rfind("compare.", 0) != 0)
      throw InputError(
          fmt::format("--set {}: compare reads the case stored in its input files; only [compare] keys "
                      "(--set compare.KEY=VALUE) can be changed",
                      o));
  const std::string text = f.att_text(nc::att_case);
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

// What both inputs share: the open file with its contract variables, the stored case, and the
// series time (not empty, increasing), mass_retained and front_s, and whether the run ended at
// rest (stop_reason).
template <class Input>
Input open_input(const std::filesystem::path& path, const std::vector<std::string>& overrides,
                 std::span<const nc::Var* const> required, std::string_view what,
                 std::array<const nc::Var*, 3> time_retained_front) {
  Input in;
  in.file = std::make_unique<nc::Reader>(path);
  const nc::Reader& f = *in.file;
  require_variables(f, required, what);
  in.kase = stored_case(f, overrides);
  const auto [time, retained, front] = time_retained_front;
  in.time = f.get_double(time->name);
  in.mass_retained = f.get_double(retained->name);
  in.front_s = f.get_double(front->name);
  in.at_rest = f.att_text(nc::att_stop_reason) == nc::stop_at_rest;
  in.interrupted = f.status() == nc::status_interrupted;
  if (in.time.empty()) throw InputError(fmt::format("{}: no time records", path.string()));
  if (!std::is_sorted(in.time.begin(), in.time.end()))
    throw InputError(fmt::format("{}: time is not increasing", path.string()));
  return in;
}

DemInput open_dem(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  DemInput d = open_input<DemInput>(path, overrides, dem_required, "DEM output (dem.nc)",
                                    {&dem_nc::time, &dem_nc::mass_retained, &dem_nc::front_s});
  const nc::Reader& f = *d.file;
  d.particles = f.dim(dem_nc::dim_particle);
  d.mass = f.get_double(dem_nc::mass.name);
  d.radius = f.get_double(dem_nc::diameter.name);
  for (double& r : d.radius) r *= 0.5;
  for (const auto* v : {&d.mass_retained, &d.front_s})
    if (v->size() != d.time.size())
      throw InputError(fmt::format("{}: mass_retained and front_s must be on the time dimension", path.string()));
  return d;
}

void read_snapshot(const DemInput& d, const Chute& chute, std::size_t k, Particles& out) {
  const std::vector<std::size_t> start{k, 0}, count{1, d.particles};
  const nc::Reader& f = *d.file;
  const std::vector<float> active = f.get_float(dem_nc::active.name, start, count);
  std::vector<std::size_t> keep;
  keep.reserve(d.particles);
  for (std::size_t i = 0; i < d.particles; ++i)
    if (active[i] > 0.5f) keep.push_back(i);
  const std::size_t na = keep.size();
  auto gather = [&](const nc::Var& var) {
    const std::vector<float> all = f.get_float(var.name, start, count);
    std::vector<double> v(na);
    for (std::size_t q = 0; q < na; ++q) {
      v[q] = all[keep[q]];
      // A NaN or infinite active particle is a broken run, not data to average.
      if (!std::isfinite(v[q]))
        throw InputError(
            fmt::format("{}: variable '{}' is {} for active particle {} at record {} (t = {} s): the "
                        "DEM output is broken",
                        f.path().string(), var.name, v[q], keep[q], k, d.time[k]));
    }
    return v;
  };
  const auto x = gather(dem_nc::x), y = gather(dem_nc::y), z = gather(dem_nc::z), u = gather(dem_nc::u),
             v = gather(dem_nc::v), w = gather(dem_nc::w);
  out.resize(na);
  to_chute_frame(chute, x, y, z, u, v, w, out);
  out.force_s = gather(dem_nc::base_force_s);
  out.force_y = gather(dem_nc::base_force_y);
  out.force_n = gather(dem_nc::base_force_n);
  for (std::size_t q = 0; q < na; ++q) {
    out.mass[q] = d.mass[keep[q]];
    out.radius[q] = d.radius[keep[q]];
  }
}

ShInput open_sh(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  ShInput sh = open_input<ShInput>(path, overrides, sh_required, "Savage-Hutter output (sh.nc)",
                                   {&sh_nc::time, &sh_nc::mass_retained, &sh_nc::front_s});
  const nc::Reader& f = *sh.file;
  sh.grid.s = f.get_double(grid_nc::s.name);
  sh.grid.y = f.get_double(grid_nc::y.name);
  if (sh.grid.s.size() < 2 || sh.grid.y.empty())
    throw InputError(fmt::format("{}: the grid needs at least 2 cells along s and 1 across", path.string()));
  const auto& ch = sh.kase.chute;
  sh.grid.ds = (ch.upper_length + ch.transition_length + ch.runout_length) / static_cast<double>(sh.grid.s.size());
  sh.grid.dy = ch.width / static_cast<double>(sh.grid.y.size());
  const std::size_t cells = sh.grid.ns() * sh.grid.ny();
  sh.solid.assign(cells, 0);
  if (f.has_var(sh_nc::solid.name)) {
    const auto solid = f.get_double(sh_nc::solid.name);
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
  out.h = sh.file->get_double(sh_nc::h.name, start, count);
  out.u = sh.file->get_double(sh_nc::u.name, start, count);
  out.v = sh.file->get_double(sh_nc::v.name, start, count);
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
  return r.has_att(dem_nc::att_time_step) ? std::max(1e-6, 0.5 * r.att_double(dem_nc::att_time_step)) : 1e-6;
}

TimeMatch match_times(std::span<const double> dem, std::span<const double> sh, const std::string& dem_name,
                      const std::string& sh_name, double tol, bool dem_held, bool sh_held) {
  TimeMatch m;
  for (std::size_t k = 0; k < dem.size(); ++k) {
    if (dem[k] < sh.front() - tol || (dem[k] > sh.back() + tol && !sh_held)) continue;
    m.dem_records.push_back(k);
    if (dem[k] > sh.back() + tol) {  // the SH held at its last record
      m.times.push_back(dem[k]);
      continue;
    }
    const auto it = std::lower_bound(sh.begin(), sh.end(), dem[k] - tol);
    const bool matched = it != sh.end() && std::abs(*it - dem[k]) <= tol;
    m.times.push_back(matched ? *it : dem[k]);
    if (!matched) m.exact = false;
  }
  if (dem_held && !m.dem_records.empty())
    for (const double t : sh)
      if (t > dem.back() + tol) {  // the DEM held at its last record
        m.dem_records.push_back(dem.size() - 1);
        m.times.push_back(t);
      }
  if (m.dem_records.empty())
    throw InputError(fmt::format("the time ranges do not overlap: {} has t in [{}, {}] s, {} has t in [{}, {}] s",
                                 dem_name, dem.front(), dem.back(), sh_name, sh.front(), sh.back()));
  return m;
}

}  // namespace cf::compare
