#include "closure/measure.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "compare/fields.hpp"
#include "compare/inputs.hpp"
#include "core/error.hpp"
#include "core/netcdf_compare.hpp"
#include "savage_hutter/physics.hpp"

namespace cf::closure {

namespace fs = std::filesystem;

namespace {

constexpr double deg = std::numbers::pi / 180.0;

// The compare.nc fields read, in this order.
enum Field { h_, u_, v_, fr_, mu_, alpha_, pi_, field_count };
constexpr std::string_view field_names[field_count] = {
    "h_dem", "u_dem", "v_dem", "froude_dem", "mu_eff_dem", "alpha_dem", "pressure_ratio_dem"};

struct Record {
  double t = 0;
  std::vector<float> f[field_count];
};

void read_record(const nc::Reader& r, std::size_t k, std::size_t ny, std::size_t ns, double t, Record& out) {
  out.t = t;
  for (int q = 0; q < field_count; ++q) out.f[q] = r.get_float(field_names[q], {k, 0, 0}, {1, ny, ns});
}

double or_zero(float x) { return std::isfinite(x) ? static_cast<double>(x) : 0.0; }

// Everything the balance along s needs, fixed for the file.
struct Column {
  const compare::Settings& cs;
  const Chute& chute;
  const Grid& g;
  const std::vector<std::uint8_t>& solid;
  double bulk_density;  // rho_s nu_b
  Selection sel;
};

// K samples of record `now` (prev and next for d_t) along every row (docs: measure.hpp).
void earth_pressure_samples(const Column& col, const Record& prev, const Record& now, const Record& next,
                            std::vector<double> (&k)[2], std::vector<double> (&w)[2]) {
  const std::size_t ns = col.g.ns(), ny = col.g.ny();
  const double ds = col.g.ds, dy = col.g.dy, dt = next.t - prev.t;
  const auto& H = now.f[h_];
  auto m_at = [&](const Record& r, std::size_t c) { return col.bulk_density * or_zero(r.f[h_][c]); };
  auto mu_at = [&](const Record& r, std::size_t c) { return m_at(r, c) * or_zero(r.f[u_][c]); };
  auto flux_s = [&](std::size_t c) {
    const double a = std::isfinite(now.f[alpha_][c]) ? now.f[alpha_][c] : 1.0, u = or_zero(now.f[u_][c]);
    return a * m_at(now, c) * u * u;
  };
  auto flux_y = [&](std::size_t c) { return m_at(now, c) * or_zero(now.f[u_][c]) * or_zero(now.f[v_][c]); };
  auto wet = [&](std::size_t c) { return !col.solid[c] && H[c] >= col.cs.wet_depth; };
  for (std::size_t j = 0; j < ny; ++j) {
    double P = 0, source_prev = 0;
    bool open = false;  // integrating a moving run that began at a dry cell
    for (std::size_t i = 0; i < ns; ++i) {
      const std::size_t c = j * ns + i;
      if (!wet(c)) {
        open = true;
        P = 0;
        source_prev = 0;
        continue;
      }
      const double u = or_zero(now.f[u_][c]), v = or_zero(now.f[v_][c]), speed = std::hypot(u, v);
      const bool moving = speed >= col.sel.min_speed && std::isfinite(now.f[mu_][c]) && std::isfinite(now.f[pi_][c]);
      if (!open || !moving) {
        open = false;
        continue;
      }
      const double m = m_at(now, c), sc = col.g.s[i], zeta = col.chute.zeta(sc);
      const double load = gravity * std::cos(zeta) + (col.cs.pressure_curvature ? col.chute.kappa(sc) * u * u : 0.0);
      const double sigma_nn = now.f[pi_][c] * m * load;
      const double tau_s = -now.f[mu_][c] * sigma_nn * u / speed;
      const std::size_t cl = i > 0 ? c - 1 : c, cr = i + 1 < ns ? c + 1 : c;
      const std::size_t cd = j > 0 ? c - ns : c, cu = j + 1 < ny ? c + ns : c;
      const double d_flux_s = (flux_s(cr) - flux_s(cl)) / (static_cast<double>(cr - cl) * ds);
      const double d_flux_y = cu != cd ? (flux_y(cu) - flux_y(cd)) / (static_cast<double>((cu - cd) / ns) * dy) : 0.0;
      const double d_mom_t = (mu_at(next, c) - mu_at(prev, c)) / dt;
      const double source = m * gravity * std::sin(zeta) + tau_s - d_mom_t - d_flux_s - d_flux_y;
      P += 0.5 * ds * (source_prev + source);  // trapezoid; the dry face upstream carries P = 0
      source_prev = source;
      if (!(H[c] >= col.sel.min_depth) || !(sigma_nn > 0)) continue;
      const double du = (wet(cr) ? or_zero(now.f[u_][cr]) : u) - (wet(cl) ? or_zero(now.f[u_][cl]) : u);
      if (du == 0) continue;
      const int branch = du > 0 ? 0 : 1;  // 0 extension, 1 compression
      k[branch].push_back(P / (0.5 * sigma_nn * H[c]));
      w[branch].push_back(m);
    }
  }
}

}  // namespace

Spread spread(std::span<const double> values, std::span<const double> weights) {
  Spread s;
  s.count = static_cast<long>(values.size());
  if (values.empty()) {
    s.median = s.q25 = s.q75 = s.mean = std::nan("");
    return s;
  }
  s.median = weighted_quantile(values, weights, 0.5);
  s.q25 = weighted_quantile(values, weights, 0.25);
  s.q75 = weighted_quantile(values, weights, 0.75);
  double sw = 0, swx = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    sw += weights[i];
    swx += weights[i] * values[i];
  }
  s.mean = swx / sw;
  return s;
}

Measurement measure(const fs::path& path) {
  if (!fs::is_regular_file(path))
    throw InputError(fmt::format("closure: {}: no such file (run `chuteflow compare` first)", path.string()));
  const nc::Reader f(path);
  for (std::string_view name : {compare_nc::time.name, grid_nc::s.name, grid_nc::y.name})
    if (!f.has_var(name)) throw InputError(fmt::format("{}: no variable '{}' (not a compare.nc)", path.string(), name));
  for (std::string_view name : field_names)
    if (!f.has_var(name)) throw InputError(fmt::format("{}: no variable '{}' (not a compare.nc)", path.string(), name));
  Case c = compare::stored_case(f, {});
  const compare::Settings cs = compare::read_settings(c);
  Grid g;
  g.s = f.get_double(grid_nc::s.name);
  g.y = f.get_double(grid_nc::y.name);
  if (g.ns() < 3 || g.ny() < 1)
    throw InputError(fmt::format("{}: the grid has fewer than 3 cells along s", path.string()));
  g.ds = g.s[1] - g.s[0];
  g.dy = g.ny() > 1 ? g.y[1] - g.y[0] : c.chute.width;
  const Chute chute = c.chute_geometry();
  const compare::DamMasks masks = compare::dam_masks(g, chute, cs.near_dam_distance, cs.shadow_length);
  const std::vector<double> times = f.get_double(compare_nc::time.name);

  Measurement out;
  out.mean_diameter = 0.5 * (c.material.diameter_min + c.material.diameter_max);
  out.selection = {2.0 * out.mean_diameter, cs.min_speed, c.output.rest_speed};
  out.phi_deg = c.material.internal_friction_deg;
  out.delta_deg = c.material.basal_friction_deg;
  out.k_active = sh::earth_pressure_s(out.phi_deg * deg, out.delta_deg * deg, true);
  out.k_passive = sh::earth_pressure_s(out.phi_deg * deg, out.delta_deg * deg, false);
  out.records = static_cast<long>(times.size());
  const Column col{cs, chute, g, masks.solid, c.material.density * c.material.bulk_solid_fraction, out.selection};

  std::vector<double> k[2], kw[2], alpha, pi, w_alpha, w_pi;
  const std::size_t ns = g.ns(), ny = g.ny(), nt = times.size();
  Record rec[3];  // records k-1, k, k+1, rotating
  if (nt > 0) read_record(f, 0, ny, ns, times[0], rec[1]);
  for (std::size_t n = 0; n < nt; ++n) {
    if (n + 1 < nt) read_record(f, n + 1, ny, ns, times[n + 1], rec[2]);
    const Record& now = rec[1];
    if (now.t > 0)
      for (std::size_t cell = 0; cell < ns * ny; ++cell) {
        const double h = now.f[h_][cell], mu = now.f[mu_][cell], fr = now.f[fr_][cell];
        if (masks.solid[cell] || !(h >= out.selection.min_depth) || !std::isfinite(mu) || !std::isfinite(fr)) continue;
        const double speed = std::hypot(or_zero(now.f[u_][cell]), or_zero(now.f[v_][cell]));
        const double m = col.bulk_density * h;
        if (speed >= out.selection.min_speed) {
          out.samples.push_back({h, fr, mu, m, true});
          if (std::isfinite(now.f[alpha_][cell])) {
            alpha.push_back(now.f[alpha_][cell]);
            w_alpha.push_back(m);
          }
          if (std::isfinite(now.f[pi_][cell])) {
            pi.push_back(now.f[pi_][cell]);
            w_pi.push_back(m);
          }
        } else if (speed < out.selection.rest_speed) {
          out.samples.push_back({h, fr, mu, m, false});
        }
      }
    if (n > 0 && n + 1 < nt) earth_pressure_samples(col, rec[0], now, rec[2], k, kw);
    std::swap(rec[0], rec[1]);
    std::swap(rec[1], rec[2]);
  }
  out.kase = std::move(c);
  out.k_extension = spread(k[0], kw[0]);
  out.k_compression = spread(k[1], kw[1]);
  out.alpha = spread(alpha, w_alpha);
  out.pressure_ratio = spread(pi, w_pi);
  return out;
}

}  // namespace cf::closure
