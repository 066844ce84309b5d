#include "savage_hutter/output.hpp"

#include <cmath>
#include <limits>

#include "core/geometry_output.hpp"
#include "core/netcdf_sh.hpp"
#include "savage_hutter/phases.hpp"

namespace cf::sh {

namespace {
const char* scheme_name(Scheme s) { return s == Scheme::noc ? "noc" : "central_upwind"; }
}  // namespace

std::unique_ptr<Output> open_output(const Case& c, const Settings& st, const Model& m,
                                    const std::filesystem::path& path) {
  auto out = std::make_unique<Output>(path);
  nc::Writer& w = out->file;
  const Grid& g = m.grid;
  w.dim(sh_nc::dim_time, 0);
  w.dim(sh_nc::dim_y, g.ny());
  w.dim(sh_nc::dim_s, g.ns());
  define_grid_coordinates(w);
  out->time = w.var(nc::VarSpec{sh_nc::time, {}, false});
  out->h = w.var(nc::VarSpec{sh_nc::h, {}, true, false});
  out->u = w.var(nc::VarSpec{sh_nc::u, {}, true, true});
  out->v = w.var(nc::VarSpec{sh_nc::v, {}, true, true});
  out->froude = w.var(nc::VarSpec{sh_nc::froude, {}, true, true});
  const int vb = w.var(nc::VarSpec{sh_nc::b, {}, true});
  const int vsolid = w.var(nc::VarSpec{sh_nc::solid, {}, true});
  out->mass = w.var(nc::VarSpec{sh_nc::mass, {}, false});
  out->outflow = w.var(nc::VarSpec{sh_nc::mass_outflow, {}, false});
  out->retained = w.var(nc::VarSpec{sh_nc::mass_retained, {}, false});
  out->front = w.var(nc::VarSpec{sh_nc::front_s, {}, false});
  out->time_step = w.var(nc::VarSpec{sh_nc::time_step, {}, false});
  out->over_dam = w.var(nc::VarSpec{sh_nc::mass_over_dam, {}, false});
  out->dam_force = w.var(nc::VarSpec{sh_nc::dam_force_s, {}, false});
  w.att(out->time, "axis", "T");
  w.att(vsolid, "flag_values", "0, 1");
  w.att(vsolid, "flag_meanings", "open solid");
  w.att(out->h, "coordinates", "X Z");
  w.standard_attributes(c, nc::title_sh);
  w.att("scheme", scheme_name(st.scheme));
  w.att("area_element", "dA = ds dy on the reference surface (thin-layer approximation, also on the transition)");
  w.att("bulk_density", m.p.bulk_density);
  w.end_define();

  const Chute chute = c.chute_geometry();
  std::vector<double> b;
  std::vector<signed char> solid;
  for (std::size_t iy = 2; iy + 2 < m.ny; ++iy)
    for (std::size_t ix = 2; ix + 2 < m.nx; ++ix) {
      b.push_back(m.b[m.index(ix, iy)]);
      solid.push_back(m.kind[m.index(ix, iy)] == cell_solid ? 1 : 0);
    }
  put_grid_coordinates(w, g, chute);
  w.put(vb, b.data());
  w.put(vsolid, solid.data());
  const std::size_t n = g.ns() * g.ny();
  out->buf_h.resize(n);
  out->buf_u.resize(n);
  out->buf_v.resize(n);
  out->buf_fr.resize(n);
  return out;
}

void write_record(Output& out, const Case& c, const Solver& S) {
  const Model& m = S.model;
  const float fill = std::numeric_limits<float>::quiet_NaN();
  std::size_t i = 0;
  for (std::size_t iy = 2; iy + 2 < m.ny; ++iy)
    for (std::size_t ix = 2; ix + 2 < m.nx; ++ix, ++i) {
      const std::size_t k = m.index(ix, iy);
      const State w{S.w.h()[k], S.w.hu()[k], S.w.hv()[k]};
      out.buf_h[i] = static_cast<float>(w.h);
      if (!wet(w.h, m.p.dry_depth)) {
        out.buf_u[i] = out.buf_v[i] = out.buf_fr[i] = fill;
        continue;
      }
      const Velocity U = velocity(w, m.p.dry_depth);
      out.buf_u[i] = static_cast<float>(U.u);
      out.buf_v[i] = static_cast<float>(U.v);
      out.buf_fr[i] =
          static_cast<float>(std::hypot(U.u, U.v) / std::sqrt(gravity * m.primary.column[ix].cos_zeta * w.h));
    }
  const std::size_t r = out.records++;
  const std::vector<std::size_t> start = {r, 0, 0}, count = {1, m.grid.ny(), m.grid.ns()};
  out.file.put(out.h, start, count, out.buf_h.data());
  out.file.put(out.u, start, count, out.buf_u.data());
  out.file.put(out.v, start, count, out.buf_v.data());
  out.file.put(out.froude, start, count, out.buf_fr.data());
  const double rho = m.p.bulk_density;
  const double scalars[8] = {S.t,
                             rho * volume(m, S.w),
                             rho * S.outflow,
                             rho * retained_volume(m, S.w, c.output.rest_speed),
                             front_position(m, S.w),
                             S.last_dt,
                             rho * S.over_dam,
                             dam_force_s(m, S.w)};
  const int ids[8] = {out.time,  out.mass,      out.outflow,  out.retained,
                      out.front, out.time_step, out.over_dam, out.dam_force};
  for (int j = 0; j < 8; ++j) out.file.put(ids[j], {r}, {1}, &scalars[j]);
}

}  // namespace cf::sh
