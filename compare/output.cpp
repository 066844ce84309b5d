#include "compare/output.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "core/geometry_output.hpp"
#include "core/netcdf_compare.hpp"

namespace cf::compare {

namespace {

std::array<const std::vector<double>*, std::size(compare_nc::fields)> field_values(const Record& r) {
  const DemFields& d = *r.dem;
  const ShFields& s = *r.sh;
  const Discrepancy& x = *r.disc;
  return {&d.h,         &d.h_surface,
          &d.u,         &d.v,
          &d.u_surface, &d.w,
          &d.froude,    &d.froude_surface,
          &d.alpha,     &d.pressure_ratio,
          &d.mu_eff,    &d.temperature,
          &s.h,         &s.u,
          &s.v,         &s.froude,
          &x.dh,        &x.du,
          &x.dfroude};
}

std::array<double, std::size(compare_nc::series_vars)> series_values(const Record& r) {
  const Discrepancy& x = *r.disc;
  return {r.mass_retained_dem, r.mass_retained_sh,  r.front_s_dem, r.front_s_sh, r.mass_dem, x.h_scale, x.l1_h, x.l1_u,
          x.fraction,          x.fraction_near_dam, x.fraction_far};
}

// The flag attributes of `breakdown` from the indicator table (compare/fields.hpp).
std::string flag_meanings() {
  std::vector<std::string_view> names;
  for (const Indicator& i : indicators) names.push_back(i.name);
  return fmt::format("{}", fmt::join(names, " "));
}

std::string flag_comment() {
  std::vector<std::string> rows;
  for (const Indicator& i : indicators) rows.push_back(fmt::format("{}: {}", static_cast<int>(i.bit), i.meaning));
  return fmt::format("{} (docs/compare.md)", fmt::join(rows, "; "));
}

}  // namespace

std::vector<std::size_t> station_cells(const Grid& g, std::span<const double> stations) {
  std::vector<std::size_t> cells;
  std::size_t j = 0;
  for (std::size_t k = 1; k < g.ny(); ++k)
    if (std::abs(g.y[k]) < std::abs(g.y[j])) j = k;
  for (double s : stations) {
    const long i = std::clamp<long>(static_cast<long>(std::floor(s / g.ds)), 0, static_cast<long>(g.ns()) - 1);
    cells.push_back(j * g.ns() + static_cast<std::size_t>(i));
  }
  return cells;
}

void station_profiles(const LayerSums& ls, std::span<const std::size_t> cells, Profiles& out) {
  const std::size_t nl = ls.layers;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.stations = cells.size();
  out.layers = nl;
  out.u.assign(cells.size() * nl, nan);
  out.density.assign(cells.size() * nl, 0.0);
  out.n.assign(cells.size() * nl, nan);
  for (std::size_t st = 0; st < cells.size(); ++st) {
    const std::size_t c = cells[st];
    const double dn = ls.thickness[c];
    for (std::size_t k = 0; k < nl; ++k) {
      const std::size_t o = st * nl + k, ck = c * nl + k;
      if (!(dn > 0.0)) continue;
      out.n[o] = (static_cast<double>(k) + 0.5) * dn;
      out.density[o] = ls.mass[ck] / dn;
      if (ls.mass[ck] > 0.0) out.u[o] = ls.mom_s[ck] / ls.mass[ck];
    }
  }
}

void define_output(nc::Writer& w, const Case& c, const Grid& g, const Chute& chute, std::span<const double> stations,
                   std::size_t layers) {
  using namespace compare_nc;
  w.dim(dim_time, 0);
  w.dim(dim_y, g.ny());
  w.dim(dim_s, g.ns());
  w.dim(dim_station, stations.size());
  w.dim(dim_layer, layers);
  w.dim(dim_indicator, indicator_count);
  w.var(nc::VarSpec{compare_nc::time});
  define_grid_coordinates(w);
  w.var(nc::VarSpec{station_s});
  for (const nc::Var& f : fields) {
    nc::VarSpec spec{f, {}, true, true};
    spec.significant_bits = field_significant_bits;
    spec.deflate_level = field_deflate_level;
    const int id = w.var(spec);
    w.att(id, "resolution", field_resolution(f.units));  // in the variable's units (docs/compare.md)
  }
  const int b = w.var(nc::VarSpec{breakdown});
  std::vector<int> masks;
  for (const Indicator& i : indicators) masks.push_back(i.bit);
  w.att(b, "flag_masks", NC_BYTE, masks);
  w.att(b, "flag_meanings", flag_meanings());
  w.att(b, "comment", flag_comment());
  for (const nc::Var& v : series_vars) w.var(nc::VarSpec{v, {}, true, true});
  const int bi = w.var(nc::VarSpec{breakdown_indicator_fraction, {}, true, true});
  w.att(bi, "comment", fmt::format("indicator order: {}", flag_meanings()));
  for (const nc::Var* v : {&profile_u, &profile_density, &profile_n}) w.var(nc::VarSpec{*v, {}, true, true});
  w.standard_attributes(c, nc::title_compare);
  w.end_define();
  put_grid_coordinates(w, g, chute);
  if (!stations.empty()) w.put(w.id(compare_nc::station_s.name), stations.data());
}

void write_record(nc::Writer& w, std::size_t k, const Grid& g, const Record& r) {
  const std::size_t cells = g.ns() * g.ny();
  const std::vector<std::size_t> start{k, 0, 0}, count{1, g.ny(), g.ns()};
  w.put(w.id(compare_nc::time.name), {k}, {1}, &r.time);
  std::vector<float> buf(cells);
  const auto values = field_values(r);
  for (std::size_t f = 0; f < values.size(); ++f) {
    const double q = compare_nc::field_resolution(compare_nc::fields[f].units), inv = 1.0 / q;  // powers of two
    for (std::size_t c = 0; c < cells; ++c) buf[c] = static_cast<float>(std::nearbyint((*values[f])[c] * inv) * q);
    w.put(w.id(compare_nc::fields[f].name), start, count, buf.data());
  }
  std::vector<signed char> bits(r.disc->breakdown.begin(), r.disc->breakdown.end());
  w.put(w.id(compare_nc::breakdown.name), start, count, bits.data());
  const auto sv = series_values(r);
  for (std::size_t s = 0; s < sv.size(); ++s) w.put(w.id(compare_nc::series_vars[s].name), {k}, {1}, &sv[s]);
  w.put(w.id(compare_nc::breakdown_indicator_fraction.name), {k, 0}, {1, indicator_count}, r.disc->indicator_fraction);
  const Profiles& p = *r.profiles;
  if (p.stations > 0 && p.layers > 0) {
    const std::vector<std::size_t> ps{k, 0, 0}, pc{1, p.stations, p.layers};
    w.put(w.id(compare_nc::profile_u.name), ps, pc, p.u.data());
    w.put(w.id(compare_nc::profile_density.name), ps, pc, p.density.data());
    w.put(w.id(compare_nc::profile_n.name), ps, pc, p.n.data());
  }
}

}  // namespace cf::compare

namespace cf::compare {

void write_metrics(nc::Writer& w, const DepositMetrics& m, double final_time) {
  w.att("final_time", final_time);
  w.att("runout_dem", m.runout_dem);
  w.att("runout_sh", m.runout_sh);
  w.att("deposit_jaccard", m.jaccard);
  w.att("protected_area_dem", m.protected_dem);
  w.att("protected_area_sh", m.protected_sh);
  w.att("dam_shadow_area", m.shadow_area);
  w.att("runout_dem_p99", m.runout_dem_p99);
  w.att("dem_particles_at_rest", m.dem_particles_at_rest);
  w.att("mass_left_chute_dem", m.mass_left_chute_dem);
  w.att("metrics_comment",
        "at final_time: runout_dem, runout_sh (m): largest s of a wetted cell; deposit_jaccard (1): wetted cells "
        "in both over wetted cells in either; protected_area_dem, protected_area_sh (m2): dry cells in the dam's "
        "shadow (downstream of the dam by at most compare.shadow_length, |y| <= dam width / 2) of area "
        "dam_shadow_area (m2); runout_dem_p99 (m): 99th percentile of s over the dem_particles_at_rest (1) DEM "
        "particles with speed below output.rest_speed; mass_left_chute_dem (kg): released minus on the chute; NaN: "
        "undefined (no wetted cell, no particle at rest, or no dam)");
}

}  // namespace cf::compare
