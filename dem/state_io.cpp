#include "dem/state_io.hpp"

#include <fmt/format.h>

#include <sstream>

#include "core/error.hpp"
#include "core/netcdf.hpp"

namespace cf::dem {

namespace {

const double* flat(const std::vector<V3>& v) { return &v.data()->x; }

void put_vectors(nc::Writer& w, const char* name, const std::vector<V3>& v, const char* units) {
  w.put(w.id(name), flat(v));
  (void)units;
}

std::vector<V3> get_vectors(const nc::Reader& r, const char* name, std::size_t n) {
  const std::vector<double> d = r.get_double(name);
  if (d.size() != 3 * n) throw InputError(fmt::format("{}: {} has the wrong size", r.path().string(), name));
  std::vector<V3> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = {d[3 * i], d[3 * i + 1], d[3 * i + 2]};
  return v;
}

template <class T>
std::vector<T> get_as(const nc::Reader& r, const char* name, std::size_t n) {
  const std::vector<double> d = r.get_double(name);
  if (d.size() != n) throw InputError(fmt::format("{}: {} has the wrong size", r.path().string(), name));
  return std::vector<T>(d.begin(), d.end());
}

}  // namespace

std::string state_key(const Case& c, const std::vector<std::string>& sections, const std::vector<std::string>& skip) {
  std::ostringstream os;
  const auto& table = c.resolved.as_table();
  for (const auto& name : sections) {
    const auto it = table.find(name);
    if (it == table.end()) {
      os << "[" << name << "] absent\n";
      continue;
    }
    TomlValue sec = it->second;
    if (sec.is_table())
      for (const auto& k : skip) sec.as_table().erase(k);
    os << "[" << name << "]\n" << toml::format(sec, std::numeric_limits<std::size_t>::max(), 17) << "\n";
  }
  return os.str();
}

void write_state(const std::filesystem::path& path, const Case& c, const System& s, const StateInfo& info,
                 std::string_view title) {
  const Particles& p = s.p;
  const std::size_t n = p.size();
  nc::Writer w(path);
  w.dim("particle", n);
  w.dim("xyz", 3);
  w.dim("slot", static_cast<std::size_t>(max_contacts));
  auto vec = [&](const char* name, const char* units, const char* ln) {
    w.var(nc::VarSpec{name, NC_DOUBLE, {"particle", "xyz"}, units, ln});
  };
  auto scal = [&](const char* name, nc_type t, const char* units, const char* ln) {
    w.var(nc::VarSpec{name, t, {"particle"}, units, ln});
  };
  vec("position", "m", "position, lab frame");
  vec("velocity", "m s-1", "velocity, lab frame");
  vec("omega", "rad s-1", "angular velocity, lab frame");
  vec("force", "N", "force at the last evaluation");
  vec("torque", "N m", "torque at the last evaluation");
  vec("base_force", "N", "force from the chute surface, lab frame");
  scal("radius", NC_DOUBLE, "m", "radius");
  scal("mass", NC_DOUBLE, "kg", "mass");
  scal("inv_inertia", NC_DOUBLE, "kg-1 m-2", "inverse moment of inertia");
  scal("normal_load", NC_DOUBLE, "N", "sum of normal contact forces");
  scal("particle_id", NC_INT, "1", "particle id");
  scal("active", NC_INT, "1", "1 while on the chute");
  scal("contacts", NC_INT, "1", "coordination number");
  scal("slots_used", NC_INT, "1", "contact history slots in use");
  w.var(nc::VarSpec{"partner", NC_INT, {"particle", "slot"}, "1", "contact partner id (walls negative)"});
  w.var(nc::VarSpec{"spring", NC_DOUBLE, {"particle", "slot", "xyz"}, "m", "tangential spring"});
  w.standard_attributes(c, title);
  w.att("time", s.time);
  w.att("step", static_cast<long long>(s.step));
  w.att("time_step", s.model.dt);
  w.att("removed_mass", s.removed_mass);
  w.att("removed", static_cast<long long>(s.removed));
  w.att("cap_lift", s.walls.cap_lift);
  w.att("record", static_cast<long long>(info.record));
  w.att("wall_time", info.wall_time);
  w.att("state_key", info.key);
  w.att("note", info.note);
  w.end_define();
  put_vectors(w, "position", p.position, "m");
  put_vectors(w, "velocity", p.velocity, "m s-1");
  put_vectors(w, "omega", p.omega, "");
  put_vectors(w, "force", p.force, "");
  put_vectors(w, "torque", p.torque, "");
  put_vectors(w, "base_force", p.base_force, "");
  w.put(w.id("radius"), p.radius.data());
  w.put(w.id("mass"), p.mass.data());
  w.put(w.id("inv_inertia"), p.inv_inertia.data());
  w.put(w.id("normal_load"), p.normal_load.data());
  w.put(w.id("particle_id"), p.id.data());
  const std::vector<int> active(p.active.begin(), p.active.end());
  w.put(w.id("active"), active.data());
  w.put(w.id("contacts"), p.contacts.data());
  w.put(w.id("slots_used"), p.used.data());
  w.put(w.id("partner"), p.partner.data());
  w.put(w.id("spring"), flat(p.spring));
  w.commit();
}

StateInfo read_state(const std::filesystem::path& path, System& s) {
  const nc::Reader r(path);
  for (const char* v : {"position", "velocity", "omega", "force", "torque", "radius", "mass", "partner", "spring"})
    if (!r.has_var(v))
      throw InputError(fmt::format("{}: not a chuteflow DEM state (no variable {})", path.string(), v));
  const std::size_t n = r.dim("particle");
  Particles& p = s.p;
  p = Particles{};
  p.resize(n);
  p.position = get_vectors(r, "position", n);
  p.velocity = get_vectors(r, "velocity", n);
  p.omega = get_vectors(r, "omega", n);
  p.force = get_vectors(r, "force", n);
  p.torque = get_vectors(r, "torque", n);
  p.base_force = get_vectors(r, "base_force", n);
  p.radius = r.get_double("radius");
  p.mass = r.get_double("mass");
  p.inv_inertia = r.get_double("inv_inertia");
  p.normal_load = r.get_double("normal_load");
  for (std::size_t i = 0; i < n; ++i) p.inv_mass[i] = 1.0 / p.mass[i];
  p.id = get_as<int>(r, "particle_id", n);
  p.active = get_as<signed char>(r, "active", n);
  p.contacts = get_as<int>(r, "contacts", n);
  p.used = get_as<int>(r, "slots_used", n);
  p.partner = get_as<int>(r, "partner", n * max_contacts);
  p.spring = get_vectors(r, "spring", n * max_contacts);
  s.time = r.att_double("time");
  s.step = static_cast<long>(r.att_double("step"));
  s.removed_mass = r.att_double("removed_mass");
  s.removed = static_cast<long>(r.att_double("removed"));
  s.walls.cap_lift = r.att_double("cap_lift");
  const double skin = s.nl.skin;
  s.nl = NeighbourList{};
  s.nl.skin = skin;
  StateInfo info;
  info.key = r.att_text("state_key");
  info.record = static_cast<long>(r.att_double("record"));
  info.wall_time = r.att_double("wall_time");
  info.note = r.att_text("note");
  return info;
}

}  // namespace cf::dem
