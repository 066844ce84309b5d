// The chuteflow side of bench/compare_lammps.sh: the default case's released cap on a 40 degree
// incline plane with the dam block, the same state and parameters as the LAMMPS run.
//
//   bench_dem_plane prepare DIR [particles = 0: the case's]
//                                        settle the default case's cap (cached in DIR/settled.data,
//                                        a LAMMPS data file in the chute frame (s, y, n)) and
//                                        write DIR/params.lmp, the LAMMPS parameters mapped from ours
//   bench_dem_plane run DIR [steps = 2000] [threads = 0: all] [skin = dem.neighbour_skin, m]
//                       [tile = 0: by the particle count; particles per tile of the row pass]
//                       [prefetch_from = -1: the default; NeighbourList::prefetch_from]
//                       [rolling_resistance = none; "epsd": mu_r = 0.3, eta_r = 0.3, the cost of its torques]
//                                        run `steps` steps from DIR/settled.data; print the
//                                        particle-steps per second, the centre-of-mass
//                                        displacement in the chute frame and the peak memory
//
// Parameter map (docs/performance.md, DEM benchmarks): ours damps a contact with c_n = 2 eta sqrt(m* k)
// per pair (paper (P1)); LAMMPS's gran/hooke/history with F = m* gamma_n v_n has one gamma_n per
// unit effective mass, so gamma_n = 2 eta sqrt(k / m*) at the mean m* (m_mean / 2 between
// particles, m_mean at a wall, where m* = m_i). LAMMPS has no rolling constraint: our run uses
// dem.rolling = "free". Prints figures; asserts nothing.
#include <fmt/format.h>
#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "app/full_case.hpp"
#include "bench/plane_system.hpp"
#include "core/error.hpp"
#include "dem/release.hpp"
#include "dem/step.hpp"

using namespace cf;
using namespace cf::dem;
namespace fs = std::filesystem;

namespace {

// One sphere in the chute frame, as in the LAMMPS data file.
struct Sphere {
  double s, y, n, diameter, vs, vy, vn;  // spins are not carried: both codes start without them
};

struct Settled {
  std::string key;  // hash of the settled state's key (release, material, chute, dem)
  double density = 0;
  std::vector<Sphere> spheres;
};

// FNV-1a: a short, stable stamp of the settled key for the data file's title line.
std::string stamp(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const unsigned char ch : text) h = (h ^ ch) * 1099511628211ULL;
  return fmt::format("{:016x}", h);
}

// LAMMPS data file, atom_style sphere: "id type diameter density x y z" and velocities
// "id vx vy vz wx wy wz", x = s, y = y, z = n (the floor is z = 0).
void write_data(const fs::path& file, const Settled& st) {
  double lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
  for (const Sphere& q : st.spheres) {
    const double x[3] = {q.s, q.y, q.n};
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], x[k] - q.diameter);
      hi[k] = std::max(hi[k], x[k] + q.diameter);
    }
  }
  lo[2] = std::min(lo[2], -0.001);  // the floor inside the box
  const fs::path tmp = fs::path(file.string() + ".tmp");
  std::ofstream out(tmp);
  out << fmt::format("chuteflow settled cap, chute frame (s, y, n); key {}\n\n{} atoms\n1 atom types\n\n", st.key,
                     st.spheres.size());
  out << fmt::format("{:.17g} {:.17g} xlo xhi\n{:.17g} {:.17g} ylo yhi\n{:.17g} {:.17g} zlo zhi\n\n", lo[0], hi[0],
                     lo[1], hi[1], lo[2], hi[2]);
  out << "Atoms # sphere\n\n";
  for (std::size_t i = 0; i < st.spheres.size(); ++i) {
    const Sphere& q = st.spheres[i];
    out << fmt::format("{} 1 {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1, q.diameter, st.density, q.s, q.y, q.n);
  }
  out << "\nVelocities\n\n";
  for (std::size_t i = 0; i < st.spheres.size(); ++i) {
    const Sphere& q = st.spheres[i];
    out << fmt::format("{} {:.17g} {:.17g} {:.17g} 0 0 0\n", i + 1, q.vs, q.vy, q.vn);
  }
  out.close();
  if (!out) throw RunError(fmt::format("{}: cannot write", tmp.string()));
  fs::rename(tmp, file);
}

// Reads what write_data wrote (ids in order 1..N).
Settled read_data(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("{}: cannot open (run `bench_dem_plane prepare DIR` first)", file.string()));
  Settled st;
  std::string line;
  std::getline(in, line);
  const auto k = line.find("key ");
  if (k != std::string::npos) st.key = line.substr(k + 4);
  enum { header, atoms, velocities } part = header;
  std::size_t v = 0;
  while (std::getline(in, line)) {
    if (line.rfind("Atoms", 0) == 0) part = atoms;
    if (line.rfind("Velocities", 0) == 0) part = velocities;
    std::istringstream ss(line);
    long id = 0, type = 0;
    if (part == atoms) {
      Sphere q{};
      if (ss >> id >> type >> q.diameter >> st.density >> q.s >> q.y >> q.n) st.spheres.push_back(q);
    } else if (part == velocities && v < st.spheres.size()) {
      Sphere& q = st.spheres[v];
      if (ss >> id >> q.vs >> q.vy >> q.vn) ++v;
    }
  }
  if (st.spheres.empty() || v != st.spheres.size())
    throw InputError(
        fmt::format("{}: {} atoms and {} velocities; delete it to settle anew", file.string(), st.spheres.size(), v));
  return st;
}

// The default case's cap, settled by settle_cap (rolling as the case says), in the chute frame.
Settled settle(const app::FullCase& fc, const std::string& key) {
  const Chute chute = fc.base.chute_geometry();
  System s;
  s.model = make_model(fc.base, fc.dem);
  s.nl.skin = fc.dem.neighbour_skin;
  const auto t0 = std::chrono::steady_clock::now();
  const SettleReport r = settle_cap(fc.base, fc.dem, chute, s, Log::detect(Verbosity::normal));
  fmt::print("settled: {}; {:.1f} s wall\n", r.text(),
             std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  Settled st;
  st.key = key;
  st.density = fc.base.material.density;
  for (std::size_t i = 0; i < s.p.size(); ++i) {
    if (!s.p.active[i]) continue;
    const ChutePoint c = chute.to_chute(to_vec3(s.p.position[i]));
    const Vec3 v = chute.vector_to_chute(c.s, to_vec3(s.p.velocity[i]));
    // Spins are not carried (only the public state: positions, velocities, radii); the settled
    // cap's are negligible and both codes start without them.
    st.spheres.push_back({c.s, c.y, c.n, 2.0 * s.p.radius[i], v[0], v[1], v[2]});
  }
  return st;
}

double mean_mass(const Settled& st) {
  double m = 0;
  for (const Sphere& q : st.spheres) m += st.density * std::numbers::pi / 6.0 * std::pow(q.diameter, 3);
  return m / static_cast<double>(st.spheres.size());
}

// DIR/params.lmp: LAMMPS variables of the same model (see the header comment).
void write_params(const fs::path& file, const app::FullCase& fc, const Settled& st) {
  const Model m = make_model(fc.base, fc.dem);
  const double mbar = mean_mass(st);
  const double k = m.particle.normal_stiffness, ks = m.particle.shear_stiffness;
  const double eta = m.particle.normal_damping_ratio, eta_s = m.particle.shear_damping_ratio;
  // LAMMPS 20220106's fix wall/gran has no limit_damping: its wall dashpot may pull, so the wall
  // takes the damping ratio that gives e with tension allowed (P1) to keep the restitution.
  const double eta_wall = damping_ratio_paper(fc.base.material.restitution);
  const double gn = 2.0 * eta * std::sqrt(k / (0.5 * mbar)), gt = 2.0 * eta_s * std::sqrt(ks / (0.5 * mbar));
  const double gn_w = 2.0 * eta_wall * std::sqrt(k / mbar), gt_w = 2.0 * eta_s * std::sqrt(ks / mbar);
  const ChuteBox dam = fc.base.chute_geometry().dam_box();
  std::ofstream out(file);
  out << fmt::format(
      "# chuteflow's default-case model in LAMMPS terms (bench_dem_plane prepare)\n"
      "# mean mass {:.6g} kg; pair m* = m/2, wall m* = m; eta_n = {:.6g} (no-tension exact, e = {}),\n"
      "# wall eta_n = {:.6g} ((P1): LAMMPS walls may pull), eta_s = {:.6g}\n"
      "variable kn equal {:.17g}\nvariable kt equal {:.17g}\n"
      "variable gamman equal {:.17g}\nvariable gammat equal {:.17g}\n"
      "variable gamman_wall equal {:.17g}\nvariable gammat_wall equal {:.17g}\n"
      "variable xmu equal {:.17g}\nvariable xmu_wall equal {:.17g}\n"
      "variable dt equal {:.17g}\nvariable zeta_deg equal {:.17g}\nvariable g equal 9.81\n"
      "variable dam_s0 equal {:.17g}\nvariable dam_s1 equal {:.17g}\nvariable dam_y0 equal {:.17g}\n"
      "variable dam_y1 equal {:.17g}\nvariable dam_n0 equal {:.17g}\nvariable dam_n1 equal {:.17g}\n",
      mbar, eta, fc.base.material.restitution, eta_wall, eta_s, k, ks, gn, gt, gn_w, gt_w, m.particle.friction,
      m.wall.friction, m.dt, fc.base.chute.inclination_deg, dam.s_min, dam.s_max, dam.y_min, dam.y_max, dam.n_min,
      dam.n_max);
  fmt::print(
      "parameters: {} spheres, d {}..{} m, density {}, k_n = k_s = {} N/m, dt = {:.4g} s, mu = {:.4f} (particles), "
      "{:.4f} (walls)\n  damping: eta_n = {:.4f} -> LAMMPS gamma_n = {:.4g} 1/s (pairs, m* = {:.4g} kg), {:.4g} 1/s "
      "(walls, eta_n = {:.4f}); eta_s = {:.4f} -> gamma_t = {:.4g}, {:.4g} 1/s\n",
      st.spheres.size(), fc.base.material.diameter_min, fc.base.material.diameter_max, st.density, k, m.dt,
      m.particle.friction, m.wall.friction, eta, gn, 0.5 * mbar, gn_w, eta_wall, eta_s, gt, gt_w);
}

int prepare(const fs::path& dir, long particles) {
  std::vector<std::string> sets;
  if (particles > 0) sets.push_back(fmt::format("release.particles={}", particles));
  const app::FullCase fc = app::load_case("", sets);
  const std::string key = stamp(settled_key(fc.base));
  fs::create_directories(dir);
  const fs::path data = dir / "settled.data";
  Settled st;
  if (fs::exists(data)) st = read_data(data);
  if (st.key != key) {
    st = settle(fc, key);
  } else {
    fmt::print("settled: reusing {} ({} spheres)\n", data.string(), st.spheres.size());
  }
  write_data(data, st);  // always in this program's format (spins 0)
  write_params(dir / "params.lmp", fc, st);
  return 0;
}

V3 centre_of_mass(const Particles& p) {
  V3 c{};
  double m = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.active[i]) {
      c += p.mass[i] * p.position[i];
      m += p.mass[i];
    }
  return (1.0 / m) * c;
}

int run(const fs::path& dir, long steps, int threads, double skin, long tile, long prefetch_from,
        const std::string& resistance) {
  if (threads > 0) omp_set_num_threads(threads);
  const app::FullCase fc = app::load_case("", {});
  const Settled st = read_data(dir / "settled.data");
  ChuteParams plane = fc.base.chute;  // the incline as one plane, long enough, no side walls
  plane.upper_length = 3.0;
  plane.side_walls = false;
  const Chute chute = bench::plane_chute(fc, plane, true);  // the cap lifted
  System s;
  bench::setup(s, fc, chute, skin > 0 ? skin : fc.dem.neighbour_skin, tile, prefetch_from);
  s.model.rolling = SpinModels::index<FreeRolling>;  // LAMMPS has no rolling constraint
  s.model.rolling_resistance = RollingResistances::find(resistance);
  if (s.model.rolling_resistance == RollingResistances::size)
    throw InputError(fmt::format("rolling_resistance '{}': one of none, epsd", resistance));
  for (auto* c : {&s.model.particle, &s.model.wall}) {
    c->rolling_friction = 0.3;
    c->rolling_damping = 0.3;
  }
  for (const Sphere& q : st.spheres) {
    s.p.add(to_v3(chute.to_lab({q.s, q.y, q.n})), 0.5 * q.diameter, st.density);
    s.p.velocity[s.p.size() - 1] = to_v3(chute.vector_to_lab(q.s, {q.vs, q.vy, q.vn}));  // spins stay 0
  }
  const long n = static_cast<long>(s.p.size());
  const V3 c0 = centre_of_mass(s.p);
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) step(s);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Vec3 d = chute.vector_to_chute(0.0, to_vec3(centre_of_mass(s.p) - c0));
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  const double rate = static_cast<double>(n) * static_cast<double>(steps) / wall;
  fmt::print(
      "chuteflow: {} particles, {} steps of {:.4g} s, {} threads, skin {} m, rolling free, rolling resistance {}: "
      "{:.2f} s, {:.4g} particle-steps/s, peak memory {:.1f} MB\n",
      n, steps, s.model.dt, omp_get_max_threads(), s.nl.skin, resistance, wall, rate,
      static_cast<double>(u.ru_maxrss) / 1024.0);
  fmt::print("chuteflow: centre of mass moved ds = {:.6e} m, dy = {:.6e} m, dn = {:.6e} m\n", d[0], d[1], d[2]);
  fmt::print(
      "chuteflow: {} neighbour builds, {:.2f} listed pairs per particle, {:.1f} % of them beyond the row's tile of "
      "{}\n",
      s.nl.builds, static_cast<double>(s.nl.index.size()) / static_cast<double>(n),
      100.0 * static_cast<double>(s.nl.reverse_partner.size()) /
          static_cast<double>(std::max<std::size_t>(s.nl.index.size(), 1)),
      tile_size(s.nl, s.p.size()));
  // One line for the script.
  fmt::print("RESULT rate {:.6e} wall {:.6f} ds {:.9e} dy {:.9e} dn {:.9e} maxrss_kb {} particles {}\n", rate, wall,
             d[0], d[1], d[2], u.ru_maxrss, n);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // lines as they come when piped
  try {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "prepare" && (argc == 3 || argc == 4)) return prepare(argv[2], argc == 4 ? std::atol(argv[3]) : 0);
    if (mode == "run" && argc >= 3)
      return run(argv[2], argc > 3 ? std::atol(argv[3]) : 2000, argc > 4 ? std::atoi(argv[4]) : 0,
                 argc > 5 ? std::atof(argv[5]) : 0.0, argc > 6 ? std::atol(argv[6]) : 0,
                 argc > 7 ? std::atol(argv[7]) : -1, argc > 8 ? argv[8] : "none");
    fmt::print(
        stderr,
        "usage: bench_dem_plane prepare DIR [particles] | run DIR [steps] [threads] [skin_m] [tile] [prefetch_from] "
        "[rolling_resistance]\n");
    return 2;
  } catch (const InputError& e) {
    fmt::print(stderr, "bench_dem_plane: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "bench_dem_plane: {}\n", e.what());
    return 3;
  }
}
