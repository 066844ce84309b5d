#include "synthetic.hpp"

#include <unistd.h>

#include <cmath>
#include <numbers>

#include "compare/fields.hpp"
#include "core/netcdf.hpp"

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

namespace {

nc::VarSpec spec(const std::string& name, nc_type type, std::vector<std::string> dims, const std::string& units) {
  nc::VarSpec v;
  v.name = name;
  v.type = type;
  v.dims = std::move(dims);
  v.units = units;
  v.long_name = name;
  return v;
}

}  // namespace

void write_dem_nc(const fs::path& path, const Case& c, const std::vector<double>& times,
                  const std::vector<LabParticles>& snaps, const std::set<std::string>& omit) {
  nc::Writer w(path);
  const std::size_t np = snaps.front().x.size();
  w.dim("time", 0);
  w.dim("particle", np);
  auto def = [&](const std::string& name, nc_type type, std::vector<std::string> dims, const std::string& units) {
    if (!omit.count(name)) w.var(spec(name, type, std::move(dims), units));
  };
  def("time", NC_DOUBLE, {"time"}, "s");
  def("particle_id", NC_INT, {"particle"}, "1");
  def("diameter", NC_DOUBLE, {"particle"}, "m");
  def("mass", NC_DOUBLE, {"particle"}, "kg");
  const std::vector<std::string> per = {"x",
                                        "y",
                                        "z",
                                        "u",
                                        "v",
                                        "w",
                                        "omega_x",
                                        "omega_y",
                                        "omega_z",
                                        "s",
                                        "n",
                                        "contacts",
                                        "base_force_s",
                                        "base_force_y",
                                        "base_force_n",
                                        "active"};
  for (const auto& n : per) def(n, NC_FLOAT, {"time", "particle"}, "1");
  for (const char* n : {"kinetic_energy", "mass_on_chute", "mass_retained", "front_s"})
    def(n, NC_DOUBLE, {"time"}, "1");
  w.standard_attributes(c, "synthetic dem.nc");
  w.att("time_step", 3e-5);
  w.att("particle_count", static_cast<long long>(np));
  w.end_define();
  auto put = [&](const std::string& name, const std::vector<double>& v) {
    if (!omit.count(name)) w.put(w.id(name), v.data());
  };
  put("diameter", snaps.front().diameter);
  put("mass", snaps.front().mass);
  const Chute chute = c.chute_geometry();
  for (std::size_t k = 0; k < times.size(); ++k) {
    const LabParticles& p = snaps[k];
    auto rec = [&](const std::string& name, const std::vector<double>& v) {
      if (omit.count(name)) return;
      std::vector<float> f(v.begin(), v.end());
      w.put(w.id(name), {k, 0}, {1, np}, f.data());
    };
    std::vector<double> s(np), n(np), ones(np, 1.0);
    for (std::size_t i = 0; i < np; ++i) {
      const ChutePoint q = chute.to_chute({p.x[i], p.y[i], p.z[i]});
      s[i] = q.s;
      n[i] = q.n;
    }
    for (const auto& [name, v] :
         std::vector<std::pair<std::string, const std::vector<double>*>>{{"x", &p.x},
                                                                         {"y", &p.y},
                                                                         {"z", &p.z},
                                                                         {"u", &p.u},
                                                                         {"v", &p.v},
                                                                         {"w", &p.w},
                                                                         {"s", &s},
                                                                         {"n", &n},
                                                                         {"base_force_s", &p.fs},
                                                                         {"base_force_y", &p.fy},
                                                                         {"base_force_n", &p.fn},
                                                                         {"active", &ones}})
      rec(name, *v);
    for (const char* name : {"time", "kinetic_energy", "mass_on_chute", "mass_retained", "front_s"}) {
      if (omit.count(name)) continue;
      const double value = std::string(name) == "time" ? times[k] : 0.1 * static_cast<double>(k + 1);
      w.put(w.id(name), {k}, {1}, &value);
    }
  }
  w.commit();
}

void write_sh_nc(const fs::path& path, const Case& c, const Grid& g, const std::vector<double>& times,
                 const std::vector<ShRecord>& records) {
  nc::Writer w(path);
  w.dim("time", 0);
  w.dim("y", g.ny());
  w.dim("s", g.ns());
  w.var(spec("time", NC_DOUBLE, {"time"}, "s"));
  w.var(spec("s", NC_DOUBLE, {"s"}, "m"));
  w.var(spec("y", NC_DOUBLE, {"y"}, "m"));
  for (const char* n : {"h", "u", "v", "froude"}) w.var(spec(n, NC_DOUBLE, {"time", "y", "s"}, "1"));
  w.var(spec("solid", NC_BYTE, {"y", "s"}, "1"));
  for (const char* n : {"mass", "mass_outflow", "mass_retained", "front_s", "time_step"})
    w.var(spec(n, NC_DOUBLE, {"time"}, "1"));
  w.standard_attributes(c, "synthetic sh.nc");
  w.end_define();
  w.put(w.id("s"), g.s.data());
  w.put(w.id("y"), g.y.data());
  const std::vector<signed char> solid(g.ns() * g.ny(), 0);
  w.put(w.id("solid"), solid.data());
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::vector<std::size_t> start{k, 0, 0}, count{1, g.ny(), g.ns()};
    w.put(w.id("h"), start, count, records[k].h.data());
    w.put(w.id("u"), start, count, records[k].u.data());
    w.put(w.id("v"), start, count, records[k].v.data());
    w.put(w.id("froude"), start, count, records[k].u.data());
    for (const char* name : {"time", "mass", "mass_outflow", "mass_retained", "front_s", "time_step"}) {
      const double value = std::string(name) == "time" ? times[k] : 0.2 * static_cast<double>(k + 1);
      w.put(w.id(name), {k}, {1}, &value);
    }
  }
  w.commit();
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("chuteflow_compare_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace cf::test
