#include "closure/run.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <variant>

#include "core/error.hpp"
#include "core/netcdf.hpp"
#include "core/netcdf_closure.hpp"
#include "savage_hutter/settings.hpp"

namespace cf::closure {

namespace fs = std::filesystem;

Result analyse(const fs::path& compare_nc) {
  Result r;
  r.measured = measure(compare_nc);
  const Measurement& m = r.measured;
  const Law start = starting_law(m.samples, m.mean_diameter);
  const double min_L = min_L_diameters * m.mean_diameter;
  FitOptions joint;
  joint.stop_below_L = min_L;  // beta is then held (below): no need to go on
  r.fit = fit_law(m.samples, start, joint);
  r.L_joint = r.fit.law.L;
  if (r.fit.law.L < min_L) {
    FitOptions o;
    // The case's sh.pouliquen_beta (its default when absent), whatever sh.friction it chose.
    Case as_pouliquen = read_case_text(m.kase.resolved_text(), m.kase.source, {"sh.friction=\"pouliquen\""});
    o.fixed_beta = std::get<sh::Pouliquen>(sh::read_settings(as_pouliquen).friction).beta;
    std::vector<Sample> moving;
    for (const Sample& s : m.samples)
      if (s.moving) moving.push_back(s);
    const long resting = r.fit.resting;
    Law from = start;
    from.beta = o.fixed_beta;
    r.fit = fit_law(moving, from, o);
    r.fit.resting = resting;
    r.beta_fixed = true;
  }
  const double tz = std::tan(m.kase.chute.inclination_deg * std::numbers::pi / 180.0);
  const sh::Pouliquen p = to_pouliquen(r.fit.law);
  r.h_stop_incline = tz > p.tan1 && tz < p.tan2 ? p.h_stop(tz) : std::nan("");
  return r;
}

std::string fragment_text(const Result& r, const fs::path& compare_nc) {
  const Measurement& m = r.measured;
  const FitResult& f = r.fit;
  const Law& l = f.law;
  auto k_line = [](const char* what, const Spread& s) {
    if (s.count == 0) return fmt::format("#   {}: none (no moving run starts at a dry cell)\n", what);
    return fmt::format("#   {}: {:.3f} (quartiles {:.3f} .. {:.3f}, {} cell records)\n", what, s.median, s.q25, s.q75,
                       s.count);
  };
  std::string t;
  t += fmt::format("# chuteflow closure: the Pouliquen-Forterre law fitted to the DEM's basal friction of\n# {}\n",
                   compare_nc.string());
  t += "# (docs/closure.md). A case fragment: merge it over the case with `--with closure.toml`.\n";
  t += fmt::format("# samples: {} moving (speed >= {:.3g} m/s) and {} at rest (speed < {:.3g} m/s), h >= {:.4g} m\n",
                   f.moving, m.selection.min_speed, f.resting, m.selection.rest_speed, m.selection.min_depth);
  t += fmt::format("#   (two mean diameters), {} records, weights by mass; Cauchy loss, scale {:.4g}\n", m.records,
                   f.scale);
  t += fmt::format("# RMS residual against mu_eff (moving, mass-weighted): law {:.4f}, best constant mu = {:.4f}:\n",
                   f.rms_law, f.mu_constant);
  t += fmt::format("#   {:.4f} ({:.1f} % lower with the law)\n", f.rms_constant,
                   100.0 * (1.0 - f.rms_law / f.rms_constant));
  t += fmt::format("# beta / L = {:.5g} 1/m (all mu_d sees); h_stop at the chute's {:g} deg: {}\n", l.beta / l.L,
                   m.kase.chute.inclination_deg,
                   std::isfinite(r.h_stop_incline) ? fmt::format("{:.4g} m", r.h_stop_incline)
                                                   : "none (tan zeta is not between tan delta1 and tan delta2)");
  if (r.beta_fixed)
    t += fmt::format(
        "# beta held at the case's {:g}: the samples at rest do not reach a static limit (the joint fit\n"
        "#   put L at {:.3g} m, below {:g} mean diameters); L follows from beta / L\n",
        l.beta, r.L_joint, min_L_diameters);
  t += "# earth-pressure ratio K = int sigma_ss dn / int sigma_nn dn, from the momentum balance:\n";
  t += k_line("extension (d_s u > 0)", m.k_extension);
  t += k_line("compression (d_s u < 0)", m.k_compression);
  t += fmt::format("#   Savage-Hutter K_act = {:.3f}, K_pass = {:.3f} (phi = {:g} deg, delta = {:g} deg)\n", m.k_active,
                   m.k_passive, m.phi_deg, m.delta_deg);
  t += fmt::format("# shape factor alpha (moving, mass-weighted): mean {:.3f}, median {:.3f}; Savage-Hutter: 1\n",
                   m.alpha.mean, m.alpha.median);
  t += fmt::format("# non-hydrostatic ratio Pi (moving): mean {:.3f}, median {:.3f}; Savage-Hutter: 1\n",
                   m.pressure_ratio.mean, m.pressure_ratio.median);
  t += "[sh]\nfriction = \"pouliquen\"\n";
  t += fmt::format("pouliquen_delta1_deg = {:.6g}\npouliquen_delta2_deg = {:.6g}\n", l.delta1_deg, l.delta2_deg);
  t += fmt::format("pouliquen_beta = {:.6g}\npouliquen_L = {:.6g}\npouliquen_gamma = {:.6g}\n", l.beta, l.L, l.gamma);
  return t;
}

void write_closure_nc(const fs::path& path, const Result& r) {
  const std::vector<Sample>& samples = r.measured.samples;
  const sh::Pouliquen p = to_pouliquen(r.fit.law);
  nc::Writer w(path);
  w.dim(closure_nc::dim_sample, samples.size());
  w.standard_attributes(r.measured.kase, "chuteflow closure: Pouliquen-Forterre fit to the DEM's basal friction");
  std::vector<int> ids;
  for (const nc::Var& v : closure_nc::sample_vars) ids.push_back(w.var(nc::VarSpec(v)));
  for (const nc::Var& v : closure_nc::scalar_vars) ids.push_back(w.var(nc::VarSpec(v, {}, false)));
  w.end_define();
  std::vector<float> col(samples.size());
  auto put = [&](int id, auto get) {
    for (std::size_t i = 0; i < samples.size(); ++i) col[i] = static_cast<float>(get(samples[i]));
    w.put(id, col.data());
  };
  put(ids[0], [](const Sample& s) { return s.h; });
  put(ids[1], [](const Sample& s) { return s.froude; });
  put(ids[2], [](const Sample& s) { return s.mu; });
  put(ids[3], [](const Sample& s) { return s.weight; });
  put(ids[4], [](const Sample& s) { return s.moving ? 1.0 : 0.0; });
  put(ids[5], [&](const Sample& s) { return law_mu(p, s); });
  const Law& l = r.fit.law;
  const Measurement& m = r.measured;
  const double scalars[] = {l.delta1_deg,
                            l.delta2_deg,
                            l.beta,
                            l.L,
                            l.gamma,
                            r.fit.rms_law,
                            r.fit.mu_constant,
                            r.fit.rms_constant,
                            r.fit.scale,
                            m.k_extension.median,
                            m.k_compression.median,
                            m.k_active,
                            m.k_passive,
                            m.alpha.mean,
                            m.pressure_ratio.mean,
                            m.selection.min_depth,
                            r.h_stop_incline,
                            r.beta_fixed ? 1.0 : 0.0};
  static_assert(std::size(scalars) == std::size(closure_nc::scalar_vars));
  for (std::size_t k = 0; k < std::size(scalars); ++k) w.put(ids[std::size(closure_nc::sample_vars) + k], &scalars[k]);
  w.commit();
}

Result run(const fs::path& dir, const RunOptions& o) {
  if (!fs::is_directory(dir)) throw InputError(fmt::format("closure {}: not a directory", dir.string()));
  const fs::path compare_nc = dir / "compare.nc";
  Result r = analyse(compare_nc);
  const fs::path toml = dir / "closure.toml", tmp = dir / fmt::format(".closure.toml.tmp");
  {
    std::ofstream out(tmp);
    out << fragment_text(r, compare_nc);
    if (!out) throw RunError(fmt::format("closure: cannot write {}", tmp.string()));
  }
  fs::rename(tmp, toml);
  write_closure_nc(dir / "closure.nc", r);
  const Law& l = r.fit.law;
  o.log.info("closure: delta1 = {:.2f} deg, delta2 = {:.2f} deg, beta = {:.4g}, L = {:.4g} m, Gamma = {:.4g}",
             l.delta1_deg, l.delta2_deg, l.beta, l.L, l.gamma);
  o.log.info(
      "closure: RMS residual {:.4f} (best constant mu {:.4f}: {:.4f}); K extension {:.3f}, compression {:.3f} "
      "(K_act {:.3f}, K_pass {:.3f}); alpha {:.3f}",
      r.fit.rms_law, r.fit.mu_constant, r.fit.rms_constant, r.measured.k_extension.median,
      r.measured.k_compression.median, r.measured.k_active, r.measured.k_passive, r.measured.alpha.mean);
  o.log.info("closure: wrote {} and {}", toml.string(), (dir / "closure.nc").string());
  return r;
}

}  // namespace cf::closure
