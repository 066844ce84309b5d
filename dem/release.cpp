#include "dem/release.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <numbers>
#include <sstream>

#include "core/case_keys.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "dem/neighbours.hpp"
#include "dem/state_io.hpp"
#include "dem/step.hpp"

namespace cf::dem {

namespace {

// splitmix64: the same stream on every platform (std distributions are not portable).
struct Random {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

// Lattice points (local Cartesian q about the cap centre) with a sphere of diameter `a`
// fitting inside the hemisphere of radius R above the flat face.
std::vector<V3> cap_lattice(double a, double R) {
  std::vector<V3> pts;
  const int m = static_cast<int>(std::ceil(R / a)) + 1;
  for (int k = 0; k <= m; ++k)
    for (int j = -m; j <= m; ++j)
      for (int i = -m; i <= m; ++i) {
        const V3 q{i * a, j * a, (k + 0.5) * a};
        if (norm(q) <= R - 0.5 * a) pts.push_back(q);
      }
  return pts;
}

}  // namespace

Model make_model(const Case& c, const Settings& s) {
  Model m;
  m.particle = m.wall = contact_params(s);
  m.law = s.contact;
  m.particle.friction = std::tan(deg_to_rad(c.material.internal_friction_deg));
  m.wall.friction = std::tan(deg_to_rad(c.material.basal_friction_deg));
  m.rolling = s.rolling;
  m.rolling_exponent = s.rolling_exponent;
  m.retarding_time = s.retarding_time;
  m.spin_before_kick = s.spin_before_kick;
  m.rolling_resistance = s.rolling_resistance;
  m.local_damping = s.local_damping;
  m.dt = automatic_time_step(c.material, s);
  m.sleep = make_sleep(c, m.dt, contact_time(c.material, s));
  return m;
}

// Speeds below a hundredth of output.rest_speed (0.2 mm/s by default: a sleeper would have
// crept less than 20 um over its hold), |F| / m below g / 20, held for 0.1 s (160 contact times
// of the default case; Box2D holds 0.5 s at 1 cm/s for bodies of metres). Laxer thresholds
// (rest_speed / 20, g / 10, 0.05 s) moved the retained mass of a 3,000-particle run by 0.8
// points (docs/physics.md §2 "Sleeping"). The sleepers' forces are audited four times per
// contact time t_c, so that load arriving on a sleeping region reaches it within t_c / 4.
Sleep make_sleep(const Case& c, double dt, double contact_time) {
  constexpr double speed_fraction = 0.01, acceleration_fraction = 0.05, hold_time = 0.1, audits_per_contact = 4.0;
  return {false, speed_fraction * c.output.rest_speed, acceleration_fraction * cf::gravity,
          std::lround(std::ceil(hold_time / dt)),
          std::max(1L, std::lround(std::floor(contact_time / (audits_per_contact * dt))))};
}

Walls make_walls(const Chute& chute, const Case& c) {
  Walls w;
  w.chute = &chute;
  w.side_walls = c.chute.side_walls;
  w.dam = c.dam.present;
  w.cap = c.release.kind == ReleaseKind::cap && c.release.lift_speed.has_value();
  w.cap_speed = c.release.lift_speed.value_or(0.0);
  return w;
}

void read_particles_file(const std::filesystem::path& file, double density, Particles& p) {
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("{}: cannot open the particles file", file.string()));
  static const std::vector<std::string> names = {"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "diameter"};
  std::vector<int> column(names.size());
  for (std::size_t k = 0; k < names.size(); ++k) column[k] = static_cast<int>(k);
  std::string line;
  long number = 0;
  bool first = true;
  std::vector<long> line_of;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) {
      cell.erase(0, cell.find_first_not_of(" \t\r"));
      cell.erase(cell.find_last_not_of(" \t\r") + 1);
      cells.push_back(cell);
    }
    if (first && !cells.empty() && std::isalpha(static_cast<unsigned char>(cells[0][0]))) {  // header
      first = false;
      for (std::size_t k = 0; k < names.size(); ++k) {
        const auto it = std::find(cells.begin(), cells.end(), names[k]);
        if (it == cells.end())
          throw InputError(
              fmt::format("{}: line {}: missing column '{}'; the columns are x,y,z,vx,vy,vz,wx,wy,wz,"
                          "diameter (lab frame, SI units)",
                          file.string(), number, names[k]));
        column[k] = static_cast<int>(it - cells.begin());
      }
      continue;
    }
    first = false;
    double v[10];
    for (std::size_t k = 0; k < names.size(); ++k) {
      const std::size_t col = static_cast<std::size_t>(column[k]);
      if (col >= cells.size())
        throw InputError(
            fmt::format("{}: line {}: {} values, column '{}' is missing (need x,y,z,vx,vy,vz,wx,wy,wz,"
                        "diameter)",
                        file.string(), number, cells.size(), names[k]));
      const std::string& t = cells[col];
      const auto r = std::from_chars(t.data(), t.data() + t.size(), v[k]);
      if (r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(v[k]))
        throw InputError(
            fmt::format("{}: line {}: column '{}' = '{}' is not a number", file.string(), number, names[k], t));
    }
    if (v[9] <= 0.0)
      throw InputError(fmt::format("{}: line {}: diameter = {} must be > 0", file.string(), number, v[9]));
    const std::size_t i = p.add({v[0], v[1], v[2]}, 0.5 * v[9], density);
    p.velocity[i] = {v[3], v[4], v[5]};
    p.omega[i] = {v[6], v[7], v[8]};
    line_of.push_back(number);
  }
  if (p.size() == 0) throw InputError(fmt::format("{}: no particles in the file", file.string()));
  // Overlaps: any pair closer than the sum of radii (beyond round-off of the file's digits).
  NeighbourList nl;
  nl.skin = 0.0;
  build_neighbours(p, nl);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const std::size_t j = static_cast<std::size_t>(nl.index[static_cast<std::size_t>(k)]);
      if (j <= i) continue;
      const double gap = norm(p.position[i] - p.position[j]) - p.radius[i] - p.radius[j];
      if (gap < -1e-9 * (p.radius[i] + p.radius[j]))
        throw InputError(
            fmt::format("{}: lines {} and {}: the particles overlap by {:.3g} m; particles must not "
                        "overlap at release",
                        file.string(), line_of[i], line_of[j], -gap));
    }
}

void read_released_particles(const Case& c, const Chute& chute, Particles& p) {
  const std::filesystem::path& file = c.release.particles_file;
  read_particles_file(file, c.material.density, p);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const ChutePoint c = chute.to_chute(to_vec3(p.position[i]));
    if (off_chute(chute, c, p.radius[i]))
      throw InputError(
          fmt::format("{}: the particle of data line {} (header and comments not counted) lies off the "
                      "chute, at s = {:.4g} m, y = {:.4g} m, n = {:.4g} m (the chute: s up to {:.4g} m, "
                      "|y| <= {:.4g} m, n above the bed; the file is in the lab frame)",
                      file.string(), i + 1, c.s, c.y, c.n, chute.length(), 0.5 * chute.width()));
  }
}

double insert_in_cap(const Case& c, const Chute& chute, long count, Particles& p) {
  const MaterialParams& m = c.material;
  const double R = c.cap.radius;
  double a = std::cbrt(2.0 / 3.0 * std::numbers::pi * R * R * R / static_cast<double>(count));
  std::vector<V3> pts = cap_lattice(a, R);
  while (static_cast<long>(pts.size()) < count) {
    a *= 0.99;
    if (a < cap_lattice_min_spacing * m.diameter_max)
      throw InputError(
          fmt::format("release.particles = {} does not fit in the cap of radius {} m with diameters "
                      "{}..{} m (the cap holds about {:.0f} at solid fraction 0.6)",
                      count, R, m.diameter_min, m.diameter_max,
                      0.6 * 2.0 / 3.0 * std::numbers::pi * R * R * R / mean_particle_volume(m)));
    pts = cap_lattice(a, R);
  }
  Random rng{static_cast<std::uint64_t>(c.release.seed) * 0x2545F4914F6CDD1DULL + 7};
  for (std::size_t k = pts.size(); k > 1; --k)  // Fisher-Yates
    std::swap(pts[k - 1], pts[static_cast<std::size_t>(rng.next() % k)]);
  const double factor = std::min(1.0, 0.9 * a / m.diameter_max);
  const double jitter = 0.45 * (a - factor * m.diameter_max) / std::sqrt(3.0);
  const Vec3 t = chute.tangent(0.0), N = chute.normal(0.0);
  const Vec3 c0 = chute.cap_centre(0.0);
  for (long k = 0; k < count; ++k) {
    V3 q = pts[static_cast<std::size_t>(k)];
    q += V3{jitter * (2 * rng.uniform() - 1), jitter * (2 * rng.uniform() - 1), jitter * (2 * rng.uniform() - 1)};
    const V3 x{c0[0] + q.x * t[0] + q.z * N[0], c0[1] + q.y, c0[2] + q.x * t[2] + q.z * N[2]};
    const double d = m.diameter_min + (m.diameter_max - m.diameter_min) * rng.uniform();
    p.add(x, 0.5 * d, m.density);
  }
  return factor;
}

double packing_fraction(const Particles& p, const Chute& chute, double rho) {
  const Vec3 t = chute.tangent(0.0), N = chute.normal(0.0);
  (void)t;
  const double h = rho + 0.012;  // the ball sits clear of the base layer
  const Vec3 c0 = chute.cap_centre(0.0);
  const V3 centre{c0[0] + h * N[0], c0[1], c0[2] + h * N[2]};
  double volume = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.active[i] && norm(p.position[i] - centre) < rho)
      volume += 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3);
  return volume / (4.0 / 3.0 * std::numbers::pi * rho * rho * rho);
}

std::string SettleReport::text() const {
  return fmt::format(
      "{} particles settled in {:.3f} s of simulated time, kinetic energy {:.3g} J (threshold {:.3g} J{}), "
      "packing fraction {:.3f} in the cap's core",
      particles, simulated_time, kinetic_energy, threshold, converged ? "" : ", NOT reached", packing_fraction);
}

std::string settled_key(const Case& c) {
  // The settling ends before the cap lifts: lift_speed and the keys that do not change results
  // (core/keys.hpp) leave the settled cap as it is.
  std::vector<std::string> skip =
      names_without_effect({&case_keys::release, &case_keys::material, &case_keys::chute, &key_table});
  skip.emplace_back("lift_speed");
  skip.emplace_back("engine");  // both engines settle with ours
  skip.emplace_back("sleep");   // the settling never sleeps
  return state_key(c, {"release", "material", "chute", "dem"}, skip);
}

}  // namespace cf::dem

namespace cf::dem {

namespace {

double kinetic_energy(const Particles& p) {
  double e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.active[i]) {
      e += 0.5 * p.mass[i] * dot(p.velocity[i], p.velocity[i]);
      if (p.inv_inertia[i] > 0) e += 0.5 / p.inv_inertia[i] * dot(p.omega[i], p.omega[i]);
    }
  return e;
}

}  // namespace

SettleReport settle_cap(const Case& c, const Settings& st, const Chute& chute, System& s, const Log& log,
                        const std::atomic<bool>* stop) {
  const long count = std::lround(released_particle_estimate(c));
  const double factor = insert_in_cap(c, chute, count, s.p);
  const std::vector<double> final_radius = s.p.radius;
  s.walls = Walls{};
  s.walls.chute = &chute;
  s.walls.cap = true;  // closed
  s.walls.side_walls = c.chute.side_walls;
  s.walls.remove_at_end = false;
  const Model flowing = s.model;
  s.model.particle.friction = s.model.wall.friction = 0.0;  // growth without friction packs densely
  s.time = 0.0;
  s.step = 0;
  const double dt = s.model.dt;
  const long grow_steps = std::max(1L, std::lround(st.grow_time / dt));
  const MaterialParams& m = c.material;
  const double mean_mass = m.density * mean_particle_volume(m);
  const double mean_d = 0.5 * (m.diameter_min + m.diameter_max);
  SettleReport r;
  r.particles = count;
  r.threshold = st.settle_energy * mean_mass * cf::gravity * mean_d * static_cast<double>(count);
  auto set_radius = [&](double f) {
    for (std::size_t i = 0; i < s.p.size(); ++i) {
      s.p.radius[i] = f * final_radius[static_cast<std::size_t>(s.p.id[i])];  // the arrays are sorted now and then
    }
  };
  set_radius(factor);
  build_neighbours(s);
  compute_forces(s);
  Progress progress(log, "settle", 0.0, st.settle_max_time, "particle-steps/s");
  const long max_steps = std::lround(st.settle_max_time / dt);
  const long min_steps = grow_steps + std::lround(0.05 / dt);
  for (long k = 0; k < max_steps; ++k) {
    if (k < grow_steps)
      set_radius(factor + (1.0 - factor) * static_cast<double>(k + 1) / static_cast<double>(grow_steps));
    if (k == grow_steps) s.model = flowing;
    step(s, st.max_speed);
    if (stop && k % 50 == 0 && stop->load(std::memory_order_relaxed)) {
      r.interrupted = true;
      return r;
    }
    if (k % 200 == 0) progress.update(s.time, static_cast<double>(k) * static_cast<double>(count));
    if (k >= min_steps && k % 100 == 0) {
      r.kinetic_energy = kinetic_energy(s.p);
      if (r.kinetic_energy < r.threshold) {
        r.converged = true;
        break;
      }
    }
  }
  progress.finish(s.time, static_cast<double>(s.step) * static_cast<double>(count));
  s.model = flowing;
  r.kinetic_energy = kinetic_energy(s.p);
  r.simulated_time = s.time;
  r.packing_fraction = packing_fraction(s.p, chute, 0.35 * c.cap.radius);
  if (!r.converged)
    log.warn("settling did not reach the kinetic energy threshold in dem.settle_max_time = {} s: {}",
             st.settle_max_time, r.text());
  s.time = 0.0;
  s.step = 0;
  return r;
}

}  // namespace cf::dem
