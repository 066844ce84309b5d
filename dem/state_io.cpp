#include "dem/state_io.hpp"

#include <fmt/format.h>

#include <sstream>

#include "core/error.hpp"
#include "core/netcdf.hpp"
#include "dem/neighbours.hpp"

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
  w.dim("wall_slot", static_cast<std::size_t>(max_wall_contacts));
  const ContactHistory h = s.nl.has_pending ? s.nl.pending : contact_history(p, s.nl);
  w.dim("contact", std::max<std::size_t>(1, h.size()));  // a dimension of length 0 would be unlimited
  w.dim("pair", 2);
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
  vec("dam_force", "N", "force from the dam, lab frame");
  scal("radius", NC_DOUBLE, "m", "radius");
  scal("mass", NC_DOUBLE, "kg", "mass");
  scal("inv_inertia", NC_DOUBLE, "kg-1 m-2", "inverse moment of inertia");
  scal("rolling_load", NC_DOUBLE, "N m", "sum of R* F_n over the contacts");
  scal("particle_id", NC_INT, "1", "particle id");
  scal("active", NC_INT, "1", "1 while on the chute");
  scal("contacts", NC_INT, "1", "coordination number");
  scal("wall_slots_used", NC_INT, "1", "wall contact history slots in use");
  scal("asleep", NC_INT, "1", "1 while asleep (dem.sleep), 2 fell asleep at the last step");
  scal("calm_steps", NC_INT, "1", "steps the sleep test has held in a row");
  scal("sleep_loaded", NC_INT, "1", "bit 0: an awake partner touched the sleeper since the last audit");
  w.var(nc::VarSpec{"wall_partner", NC_INT, {"particle", "wall_slot"}, "1", "wall id of the contact"});
  w.var(nc::VarSpec{"wall_spring", NC_DOUBLE, {"particle", "wall_slot", "xyz"}, "m", "tangential spring"});
  w.var(nc::VarSpec{"wall_rolling",
                    NC_DOUBLE,
                    {"particle", "wall_slot", "xyz"},
                    "rad",
                    "rolling resistance history (rolling angle)"});
  w.var(nc::VarSpec{"contact_ids", NC_INT, {"contact", "pair"}, "1", "particle ids lo < hi of a contact"});
  w.var(nc::VarSpec{"contact_spring", NC_DOUBLE, {"contact", "xyz"}, "m", "tangential spring as seen from lo"});
  w.var(nc::VarSpec{
      "contact_rolling", NC_DOUBLE, {"contact", "xyz"}, "rad", "rolling resistance history as seen from lo"});
  w.standard_attributes(c, title);
  w.att("time", s.time);
  w.att("step", static_cast<long long>(s.step));
  w.att("time_step", s.model.dt);
  w.att("removed_mass", s.removed_mass);
  w.att("removed", static_cast<long long>(s.removed));
  w.att("cap_lift", s.walls.cap_lift);
  w.att("record", static_cast<long long>(info.record));
  w.att(nc::att_wall_time, info.wall_time);
  w.att("state_key", info.key);
  w.att("note", info.note);
  w.att("rest_peak_kinetic_energy", info.rest_peak);
  w.att("rest_since", info.rest_since);
  w.att("contacts", static_cast<long long>(h.size()));
  w.end_define();
  put_vectors(w, "position", p.position, "m");
  put_vectors(w, "velocity", p.velocity, "m s-1");
  put_vectors(w, "omega", p.omega, "");
  put_vectors(w, "force", p.force, "");
  put_vectors(w, "torque", p.torque, "");
  put_vectors(w, "base_force", p.base_force, "");
  put_vectors(w, "dam_force", p.dam_force, "");
  w.put(w.id("radius"), p.radius.data());
  w.put(w.id("mass"), p.mass.data());
  w.put(w.id("inv_inertia"), p.inv_inertia.data());
  w.put(w.id("rolling_load"), p.rolling_load.data());
  w.put(w.id("particle_id"), p.id.data());
  const std::vector<int> active(p.active.begin(), p.active.end());
  w.put(w.id("active"), active.data());
  w.put(w.id("contacts"), p.contacts.data());
  w.put(w.id("wall_slots_used"), p.wall_used.data());
  const std::vector<int> asleep(p.asleep.begin(), p.asleep.end());
  w.put(w.id("asleep"), asleep.data());
  w.put(w.id("calm_steps"), p.calm.data());
  const std::vector<int> loaded(p.loaded.begin(), p.loaded.end());
  w.put(w.id("sleep_loaded"), loaded.data());
  w.put(w.id("wall_partner"), p.wall_partner.data());
  w.put(w.id("wall_spring"), flat(p.wall_spring));
  w.put(w.id("wall_rolling"), flat(p.wall_rolling));
  std::vector<int> ids(2 * std::max<std::size_t>(1, h.size()), -1);
  std::vector<V3> springs(std::max<std::size_t>(1, h.size())), rolling(springs.size());
  for (std::size_t lo = 0; lo + 1 < h.start.size(); ++lo)
    for (int q = h.start[lo]; q < h.start[lo + 1]; ++q) {
      ids[2 * static_cast<std::size_t>(q)] = static_cast<int>(lo);
      ids[2 * static_cast<std::size_t>(q) + 1] = h.partner[static_cast<std::size_t>(q)];
      springs[static_cast<std::size_t>(q)] = h.spring[static_cast<std::size_t>(q)];
      if (h.rolling.size() == h.size()) rolling[static_cast<std::size_t>(q)] = h.rolling[static_cast<std::size_t>(q)];
    }
  w.put(w.id("contact_ids"), ids.data());
  w.put(w.id("contact_spring"), flat(springs));
  w.put(w.id("contact_rolling"), flat(rolling));
  w.commit();
}

StateInfo read_state(const std::filesystem::path& path, System& s) {
  const nc::Reader r(path);
  for (const char* v : {"position", "velocity", "omega", "force", "torque", "radius", "mass", "wall_partner",
                        "wall_spring", "contact_ids", "contact_spring"})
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
  if (r.has_var("dam_force")) p.dam_force = get_vectors(r, "dam_force", n);  // else 0 until the next step
  p.radius = r.get_double("radius");
  p.mass = r.get_double("mass");
  p.inv_inertia = r.get_double("inv_inertia");
  if (r.has_var("rolling_load")) p.rolling_load = r.get_double("rolling_load");  // else 0: recomputed before use
  for (std::size_t i = 0; i < n; ++i) p.inv_mass[i] = 1.0 / p.mass[i];
  p.id = get_as<int>(r, "particle_id", n);
  p.active = get_as<signed char>(r, "active", n);
  p.contacts = get_as<int>(r, "contacts", n);
  p.wall_used = get_as<int>(r, "wall_slots_used", n);
  // Sleeping state: a state written before dem.sleep has every particle awake. A sleeper's
  // StarMotion is not stored: the next drift freezes it (state_falling_asleep).
  if (r.has_var("asleep")) {
    p.asleep = get_as<signed char>(r, "asleep", n);
    for (signed char& a : p.asleep)
      if (a != state_awake) a = state_falling_asleep;
    p.calm = get_as<int>(r, "calm_steps", n);
    if (r.has_var("sleep_loaded")) p.loaded = get_as<signed char>(r, "sleep_loaded", n);
  }
  p.wall_partner = get_as<int>(r, "wall_partner", n * max_wall_contacts);
  p.wall_spring = get_vectors(r, "wall_spring", n * max_wall_contacts);
  if (r.has_var("wall_rolling")) p.wall_rolling = get_vectors(r, "wall_rolling", n * max_wall_contacts);
  const auto contacts = static_cast<std::size_t>(r.att_double("contacts"));
  const std::vector<int> ids = get_as<int>(r, "contact_ids", 2 * std::max<std::size_t>(1, contacts));
  const std::vector<V3> springs = get_vectors(r, "contact_spring", std::max<std::size_t>(1, contacts));
  const std::vector<V3> rolling = r.has_var("contact_rolling")
                                      ? get_vectors(r, "contact_rolling", std::max<std::size_t>(1, contacts))
                                      : std::vector<V3>(springs.size());
  s.time = r.att_double("time");
  s.step = static_cast<long>(r.att_double("step"));
  s.removed_mass = r.att_double("removed_mass");
  s.removed = static_cast<long>(r.att_double("removed"));
  s.walls.cap_lift = r.att_double("cap_lift");
  const double skin = s.nl.skin;
  s.nl = NeighbourList{};
  s.nl.skin = skin;
  ContactHistory& h = s.nl.pending;  // stored CSR order: by lo
  int max_id = -1;
  for (const int id : p.id) max_id = std::max(max_id, id);
  h.start.assign(static_cast<std::size_t>(max_id) + 2, 0);
  for (std::size_t q = 0; q < contacts; ++q) {
    const int lo = ids[2 * q];
    if (lo < 0 || lo > max_id || ids[2 * q + 1] <= lo || (q > 0 && lo < ids[2 * q - 2]))
      throw InputError(
          fmt::format("{}: contact_ids[{}] = ({}, {}) is not a pair of particle ids lo < hi in increasing lo",
                      path.string(), q, lo, ids[2 * q + 1]));
    ++h.start[static_cast<std::size_t>(lo) + 1];
  }
  for (std::size_t k = 0; k + 1 < h.start.size(); ++k) h.start[k + 1] += h.start[k];
  h.partner.assign(ids.begin(), ids.begin());
  for (std::size_t q = 0; q < contacts; ++q) {
    h.partner.push_back(ids[2 * q + 1]);
    h.spring.push_back(springs[q]);
    h.rolling.push_back(rolling[q]);
  }
  s.nl.has_pending = true;
  StateInfo info;
  info.key = r.att_text("state_key");
  info.record = static_cast<long>(r.att_double("record"));
  info.wall_time = r.att_double(nc::att_wall_time);
  info.note = r.att_text("note");
  if (r.has_att("rest_peak_kinetic_energy")) info.rest_peak = r.att_double("rest_peak_kinetic_energy");
  if (r.has_att("rest_since")) info.rest_since = r.att_double("rest_since");
  return info;
}

}  // namespace cf::dem
