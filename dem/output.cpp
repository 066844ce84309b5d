#include "dem/output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "core/error.hpp"
#include "core/netcdf_dem.hpp"

namespace cf::dem {

Scalars scalars(const System& s, const Case& c) {
  const Particles& p = s.p;
  const Chute& ch = *s.walls.chute;
  Scalars r;
  r.front_s = -1e30;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.active[i]) continue;
    const double v2 = dot(p.velocity[i], p.velocity[i]);
    r.kinetic_energy += 0.5 * p.mass[i] * v2;
    if (p.inv_inertia[i] > 0) r.kinetic_energy += 0.5 / p.inv_inertia[i] * dot(p.omega[i], p.omega[i]);
    r.mass_on_chute += p.mass[i];
    const ChutePoint q = ch.to_chute(to_vec3(p.position[i]));
    if (q.s <= ch.length()) r.front_s = std::max(r.front_s, q.s);
    if (c.dam.present && in_retained_region(c, q.s, q.y) && v2 < c.output.rest_speed * c.output.rest_speed)
      r.mass_retained += p.mass[i];
  }
  if (r.front_s < -1e29) r.front_s = 0.0;
  if (c.dam.present) r.dam_force = force_on_dam(s);
  return r;
}

Vec3 force_on_dam(const System& s) {
  const Particles& p = s.p;
  V3 total{};
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.active[i]) total -= p.dam_force[i];
  const Chute& ch = *s.walls.chute;
  return ch.vector_to_chute(ch.dam_box().s_min, to_vec3(total));
}

DemOutput open_output(const std::filesystem::path& path, const Case& c, const System& s, bool append,
                      const std::string& note) {
  DemOutput out;
  const std::size_t n = s.p.size();
  out.buffer.resize(n);
  out.ibuffer.resize(n);
  out.bbuffer.resize(n);
  if (append) {
    out.writer = std::make_unique<nc::Writer>(path, nc::Append{});
    return out;
  }
  out.writer = std::make_unique<nc::Writer>(path);
  nc::Writer& w = *out.writer;
  w.dim(dem_nc::dim_time, 0);
  w.dim(dem_nc::dim_particle, n);
  const std::vector<std::size_t> chunk{1, n};
  w.var(nc::VarSpec{dem_nc::time});
  const int pid = w.var(nc::VarSpec{dem_nc::particle_id});
  w.att(pid, "cf_role", "trajectory_id");
  w.var(nc::VarSpec{dem_nc::diameter});
  w.var(nc::VarSpec{dem_nc::mass});
  for (const nc::Var* f : dem_nc::particle_fields) w.var(nc::VarSpec{*f, chunk});
  w.var(nc::VarSpec{dem_nc::contacts, chunk});
  const int act = w.var(nc::VarSpec{dem_nc::active, chunk});
  w.att(act, "flag_values", "0 1");
  for (const nc::Var* v : {&dem_nc::kinetic_energy, &dem_nc::mass_on_chute, &dem_nc::mass_retained, &dem_nc::front_s,
                           &dem_nc::dam_force_s, &dem_nc::dam_force_y, &dem_nc::dam_force_n})
    w.var(nc::VarSpec{*v});
  w.standard_attributes(c, nc::title_dem);
  w.att("featureType", "trajectory");
  w.att(dem_nc::att_time_step, s.model.dt);
  w.att("particle_count", static_cast<long long>(n));
  w.att("frames",
        "x, y, z, u, v, w, omega_*: lab frame (X downslope horizontal, Y across, Z up); "
        "s, n and base_force_*: chute frame (s along the profile, y = Y, n along the surface normal)");
  w.att("release", note);
  w.end_define();
  std::vector<double> d(n), mass(n);
  const std::vector<std::size_t> order = id_order(s.p);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    out.ibuffer[k] = s.p.id[i];
    d[k] = 2.0 * s.p.radius[i];
    mass[k] = s.p.mass[i];
  }
  w.put(w.id(dem_nc::particle_id.name), out.ibuffer.data());
  w.put(w.id(dem_nc::diameter.name), d.data());
  w.put(w.id(dem_nc::mass.name), mass.data());
  return out;
}

double max_speed(const Particles& p) {
  double v2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.active[i]) v2 = std::max(v2, dot(p.velocity[i], p.velocity[i]));
  return std::sqrt(v2);
}

Scalars write_record(DemOutput& out, std::size_t rec, const System& s, const Case& c) {
  nc::Writer& w = *out.writer;
  const Particles& p = s.p;
  const Chute& ch = *s.walls.chute;
  const std::size_t n = p.size();
  const std::vector<std::size_t> start{rec, 0}, count{1, n};
  const std::vector<std::size_t> t0{rec}, t1{1};
  // Particles in the order of their ids (the arrays are spatially sorted now and then).
  const std::vector<std::size_t> order = id_order(p);
  auto put_field = [&](const nc::Var& var, auto&& value) {
    for (std::size_t k = 0; k < n; ++k) out.buffer[k] = static_cast<float>(value(order[k]));
    w.put(w.id(var.name), start, count, out.buffer.data());
  };
  put_field(dem_nc::x, [&](std::size_t i) { return p.position[i].x; });
  put_field(dem_nc::y, [&](std::size_t i) { return p.position[i].y; });
  put_field(dem_nc::z, [&](std::size_t i) { return p.position[i].z; });
  put_field(dem_nc::u, [&](std::size_t i) { return p.velocity[i].x; });
  put_field(dem_nc::v, [&](std::size_t i) { return p.velocity[i].y; });
  put_field(dem_nc::w, [&](std::size_t i) { return p.velocity[i].z; });
  put_field(dem_nc::omega_x, [&](std::size_t i) { return p.omega[i].x; });
  put_field(dem_nc::omega_y, [&](std::size_t i) { return p.omega[i].y; });
  put_field(dem_nc::omega_z, [&](std::size_t i) { return p.omega[i].z; });
  std::vector<ChutePoint> q(n);
#pragma omp parallel for schedule(static) if (n > 4096)
  for (std::size_t i = 0; i < n; ++i) q[i] = ch.to_chute(to_vec3(p.position[i]));
  put_field(dem_nc::s, [&](std::size_t i) { return q[i].s; });
  put_field(dem_nc::n, [&](std::size_t i) { return q[i].n; });
  std::vector<Vec3> fb(n);
#pragma omp parallel for schedule(static) if (n > 4096)
  for (std::size_t i = 0; i < n; ++i) fb[i] = ch.vector_to_chute(q[i].s, to_vec3(p.base_force[i]));
  put_field(dem_nc::base_force_s, [&](std::size_t i) { return fb[i][0]; });
  put_field(dem_nc::base_force_y, [&](std::size_t i) { return fb[i][1]; });
  put_field(dem_nc::base_force_n, [&](std::size_t i) { return fb[i][2]; });
  for (std::size_t k = 0; k < n; ++k) out.ibuffer[k] = p.contacts[order[k]];
  w.put(w.id(dem_nc::contacts.name), start, count, out.ibuffer.data());
  for (std::size_t k = 0; k < n; ++k) out.bbuffer[k] = p.active[order[k]];
  w.put(w.id(dem_nc::active.name), start, count, out.bbuffer.data());
  const Scalars sc = scalars(s, c);
  const double t = s.time;
  w.put(w.id(dem_nc::time.name), t0, t1, &t);
  w.put(w.id(dem_nc::kinetic_energy.name), t0, t1, &sc.kinetic_energy);
  w.put(w.id(dem_nc::mass_on_chute.name), t0, t1, &sc.mass_on_chute);
  w.put(w.id(dem_nc::mass_retained.name), t0, t1, &sc.mass_retained);
  w.put(w.id(dem_nc::front_s.name), t0, t1, &sc.front_s);
  w.put(w.id(dem_nc::dam_force_s.name), t0, t1, &sc.dam_force[0]);
  w.put(w.id(dem_nc::dam_force_y.name), t0, t1, &sc.dam_force[1]);
  w.put(w.id(dem_nc::dam_force_n.name), t0, t1, &sc.dam_force[2]);
  if (!std::isfinite(sc.kinetic_energy))  // written first, so that dem.nc shows it; then exit 3
    throw RunError(fmt::format("t = {:.6f} s: the kinetic energy is {} (NaN or overflow in the particle state)", t,
                               sc.kinetic_energy));
  return sc;
}

void write_vtk(const std::filesystem::path& dir, std::size_t rec, const System& s) {
  const Particles& p = s.p;
  std::filesystem::create_directories(dir / "vtk");
  std::string text;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) n += p.active[i] ? 1 : 0;
  text += fmt::format(
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n"
      "<UnstructuredGrid><Piece NumberOfPoints=\"{}\" NumberOfCells=\"0\">\n<Points>\n"
      "<DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">\n",
      n);
  auto each = [&](auto&& f) {
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.active[i]) f(i);
  };
  each([&](std::size_t i) { text += fmt::format("{} {} {}\n", p.position[i].x, p.position[i].y, p.position[i].z); });
  text +=
      "</DataArray>\n</Points>\n<PointData Scalars=\"diameter\" Vectors=\"velocity\">\n"
      "<DataArray type=\"Float32\" Name=\"diameter\" format=\"ascii\">\n";
  each([&](std::size_t i) { text += fmt::format("{}\n", 2.0 * p.radius[i]); });
  text += "</DataArray>\n<DataArray type=\"Float32\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  each([&](std::size_t i) { text += fmt::format("{} {} {}\n", p.velocity[i].x, p.velocity[i].y, p.velocity[i].z); });
  text += "</DataArray>\n<DataArray type=\"Int32\" Name=\"contacts\" format=\"ascii\">\n";
  each([&](std::size_t i) { text += fmt::format("{}\n", p.contacts[i]); });
  text +=
      "</DataArray>\n</PointData>\n<Cells>\n"
      "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\"></DataArray>\n"
      "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\"></DataArray>\n"
      "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\"></DataArray>\n"
      "</Cells>\n</Piece></UnstructuredGrid>\n</VTKFile>\n";
  nc::write_text_atomic(dir / "vtk" / fmt::format("dem_{:04d}.vtu", rec), text);
}

void write_pvd(const std::filesystem::path& dir, const std::vector<double>& times) {
  std::string text = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (std::size_t k = 0; k < times.size(); ++k)
    text += fmt::format("<DataSet timestep=\"{}\" file=\"vtk/dem_{:04d}.vtu\"/>\n", times[k], k);
  text += "</Collection>\n</VTKFile>\n";
  nc::write_text_atomic(dir / "dem.pvd", text);
}

}  // namespace cf::dem
