#include "synthetic.hpp"

#include <unistd.h>

#include <cmath>
#include <numbers>
#include <span>

#include "compare/fields.hpp"
#include "core/netcdf.hpp"
#include "core/netcdf_dem.hpp"
#include "core/netcdf_sh.hpp"

namespace cf::test {

namespace fs = std::filesystem;

double block_solid_fraction(const Block& b) {
  return std::numbers::pi / 6.0 * b.diameter * b.diameter * b.diameter / (b.a * b.a * b.an);
}

compare::Particles make_block(const Chute& chute, const Block& b) {
  compare::Particles p;
  const int ns = static_cast<int>(std::lround((b.s1 - b.s0) / b.a));
  const int ny = static_cast<int>(std::lround((b.y1 - b.y0) / b.a));
  const double m = b.density * std::numbers::pi / 6.0 * std::pow(b.diameter, 3);
  for (int i = 0; i < ns; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < b.layers; ++k) {
        const double s = b.s0 + (i + 0.5) * b.a, n = (k + 0.5) * b.an, zeta = chute.zeta(s);
        p.s.push_back(s);
        p.y.push_back(b.y0 + (j + 0.5) * b.a);
        p.n.push_back(n);
        p.u.push_back(b.profile(n));
        p.v.push_back(0.0);
        p.w.push_back(0.0);
        p.mass.push_back(m);
        p.radius.push_back(0.5 * b.diameter);
        const bool base = b.hydrostatic && k == 0;
        const double weight = base ? b.layers * m * compare::gravity : 0.0;
        p.force_s.push_back(-weight * std::sin(zeta));
        p.force_y.push_back(0.0);
        p.force_n.push_back(weight * std::cos(zeta));
      }
  return p;
}

LabParticles to_lab(const Chute& chute, const compare::Particles& p) {
  LabParticles l;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 x = chute.to_lab({p.s[i], p.y[i], p.n[i]});
    const Vec3 v = chute.vector_to_lab(p.s[i], {p.u[i], p.v[i], p.w[i]});
    l.x.push_back(x[0]);
    l.y.push_back(x[1]);
    l.z.push_back(x[2]);
    l.u.push_back(v[0]);
    l.v.push_back(v[1]);
    l.w.push_back(v[2]);
    l.mass.push_back(p.mass[i]);
    l.diameter.push_back(2.0 * p.radius[i]);
    l.fs.push_back(p.force_s[i]);
    l.fy.push_back(p.force_y[i]);
    l.fn.push_back(p.force_n[i]);
  }
  return l;
}

CoarseFields coarse_grain(const Grid& g, const Chute& chute, const compare::Particles& p, const compare::Settings& s,
                          double density, double nu_b) {
  CoarseFields r;
  compare::Particles q = p;
  compare::sort_by_cell(g, q);  // the order compare/run.cpp sums in: the same fields to the bit
  compare::Weights w;
  compare::kernel_weights(g, {s.kernel, s.width}, q, w);
  compare::column_sums(g, q, w, r.cs);
  r.ls.resize(g.ns() * g.ny(), static_cast<std::size_t>(s.layers));
  compare::layer_thickness(r.cs, s.column_extent, r.ls);
  compare::layer_sums(g, q, w, r.ls);
  compare::dem_fields(g, chute, r.cs, r.ls, density, nu_b, s, r.f);
  return r;
}

void write_dem_nc(const fs::path& path, const Case& c, const std::vector<double>& times,
                  const std::vector<LabParticles>& snaps, const std::set<std::string>& omit) {
  namespace d = dem_nc;
  nc::Writer w(path);
  const std::size_t np = snaps.front().x.size();
  w.dim(d::dim_time, 0);
  w.dim(d::dim_particle, np);
  auto kept = [&](const nc::Var* v) { return omit.count(std::string(v->name)) == 0; };
  // The contract's variables but the dam force (the synthetic flows meet no dam).
  const nc::Var* const series[] = {&d::time, &d::kinetic_energy, &d::mass_on_chute, &d::mass_retained, &d::front_s};
  for (const nc::Var* v : {&d::particle_id, &d::diameter, &d::mass, &d::contacts, &d::active})
    if (kept(v)) w.var(nc::VarSpec(*v));
  for (const auto& list :
       {std::span<const nc::Var* const>(d::particle_fields), std::span<const nc::Var* const>(series)})
    for (const nc::Var* v : list)
      if (kept(v)) w.var(nc::VarSpec(*v));
  w.standard_attributes(c, "synthetic dem.nc");
  w.att(d::att_time_step, 3e-5);
  w.att("particle_count", static_cast<long long>(np));
  w.end_define();
  if (kept(&d::diameter)) w.put(w.id(d::diameter.name), snaps.front().diameter.data());
  if (kept(&d::mass)) w.put(w.id(d::mass.name), snaps.front().mass.data());
  const Chute chute = c.chute_geometry();
  for (std::size_t k = 0; k < times.size(); ++k) {
    const LabParticles& p = snaps[k];
    std::vector<double> s(np), n(np), ones(np, 1.0);
    for (std::size_t i = 0; i < np; ++i) {
      const ChutePoint q = chute.to_chute({p.x[i], p.y[i], p.z[i]});
      s[i] = q.s;
      n[i] = q.n;
    }
    const std::pair<const nc::Var*, const std::vector<double>*> fields[] = {{&d::x, &p.x},
                                                                            {&d::y, &p.y},
                                                                            {&d::z, &p.z},
                                                                            {&d::u, &p.u},
                                                                            {&d::v, &p.v},
                                                                            {&d::w, &p.w},
                                                                            {&d::s, &s},
                                                                            {&d::n, &n},
                                                                            {&d::base_force_s, &p.fs},
                                                                            {&d::base_force_y, &p.fy},
                                                                            {&d::base_force_n, &p.fn},
                                                                            {&d::active, &ones}};
    for (const auto& [var, values] : fields)
      if (kept(var)) {
        const std::vector<float> f(values->begin(), values->end());
        w.put(w.id(var->name), {k, 0}, {1, np}, f.data());
      }
    for (const nc::Var* var : series)
      if (kept(var)) {
        const double value = var == &d::time ? times[k] : 0.1 * static_cast<double>(k + 1);
        w.put(w.id(var->name), {k}, {1}, &value);
      }
  }
  w.commit();
}

void write_sh_nc(const fs::path& path, const Case& c, const Grid& g, const std::vector<double>& times,
                 const std::vector<ShRecord>& records) {
  namespace d = sh_nc;
  nc::Writer w(path);
  w.dim(d::dim_time, 0);
  w.dim(d::dim_y, g.ny());
  w.dim(d::dim_s, g.ns());
  const nc::Var* const series[] = {&d::time, &d::mass, &d::mass_outflow, &d::mass_retained, &d::front_s, &d::time_step};
  for (const nc::Var* v : {&grid_nc::s, &grid_nc::y, &d::solid}) w.var(nc::VarSpec(*v));
  for (const nc::Var* v : series) w.var(nc::VarSpec(*v));
  // The fields in double (the contract's float32 would round them): an SH record equal to the
  // coarse-grained DEM then gives discrepancies of exactly zero.
  const std::pair<const nc::Var*, const std::vector<double> ShRecord::*> fields[] = {
      {&d::h, &ShRecord::h}, {&d::u, &ShRecord::u}, {&d::v, &ShRecord::v}, {&d::froude, &ShRecord::u}};
  for (const auto& [v, member] : fields) {
    nc::VarSpec spec(*v);
    spec.type = NC_DOUBLE;
    w.var(spec);
  }
  w.standard_attributes(c, "synthetic sh.nc");
  w.end_define();
  w.put(w.id(grid_nc::s.name), g.s.data());
  w.put(w.id(grid_nc::y.name), g.y.data());
  const std::vector<signed char> solid(g.ns() * g.ny(), 0);
  w.put(w.id(d::solid.name), solid.data());
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::vector<std::size_t> start{k, 0, 0}, count{1, g.ny(), g.ns()};
    for (const auto& [v, member] : fields) w.put(w.id(v->name), start, count, (records[k].*member).data());
    for (const nc::Var* v : series) {
      const double value = v == &d::time ? times[k] : 0.2 * static_cast<double>(k + 1);
      w.put(w.id(v->name), {k}, {1}, &value);
    }
  }
  w.commit();
}

}  // namespace cf::test
