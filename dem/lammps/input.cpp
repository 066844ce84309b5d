#include "dem/lammps/input.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/netcdf.hpp"
#include "dem/models.hpp"

namespace cf::dem::lammps {

namespace fs = std::filesystem;

Frame plane_frame(const Chute& chute) { return {to_v3(chute.tangent(0.0)), to_v3(chute.normal(0.0))}; }

double tsuji_alpha(double e) {  // LAMMPS pair granular, `damping tsuji`
  return 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * std::pow(e, 3) + 27.467 * std::pow(e, 4) -
         18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
}

double tsuji_restitution(double eta_n) {
  const double target = 2.0 * eta_n;
  if (target > tsuji_alpha(0.0) || target < tsuji_alpha(1.0))
    throw InputError(
        fmt::format("dem.engine = \"lammps\": the normal damping ratio {:.4g} (material.restitution) "
                    "is outside what LAMMPS's `damping tsuji` expresses ({:.4g} .. {:.4g})",
                    eta_n, 0.5 * tsuji_alpha(1.0), 0.5 * tsuji_alpha(0.0)));
  double lo = 0.0, hi = 1.0;  // alpha(lo) >= target >= alpha(hi)
  for (int k = 0; k < 200 && hi - lo > 1e-16; ++k) {
    const double mid = 0.5 * (lo + hi);
    (tsuji_alpha(mid) >= target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

fs::path dump_path(const fs::path& dir, long step) { return dir / fmt::format("dump.{}.txt", step); }
fs::path restart_path(const fs::path& dir, long step) { return dir / fmt::format("restart.{}", step); }

void write_data_file(const fs::path& file, const System& s, const Frame& f) {
  const Particles& p = s.p;
  V3 lo{1e30, 1e30, 1e30}, hi{-1e30, -1e30, -1e30};
  std::string atoms, velocities;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const V3 q = f.to_run(p.position[i]), v = f.to_run(p.velocity[i]), w = f.to_run(p.omega[i]);
    const double d = 2.0 * p.radius[i], density = p.mass[i] / (std::numbers::pi / 6.0 * d * d * d);
    atoms += fmt::format("{} 1 {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", p.id[i] + 1, d, density, q.x, q.y, q.z);
    velocities +=
        fmt::format("{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", p.id[i] + 1, v.x, v.y, v.z, w.x, w.y, w.z);
    lo = {std::min(lo.x, q.x - d), std::min(lo.y, q.y - d), std::min(lo.z, q.z - d)};
    hi = {std::max(hi.x, q.x + d), std::max(hi.y, q.y + d), std::max(hi.z, q.z + d)};
  }
  // The box only starts there: `boundary m m m` grows it with the flow.
  nc::write_text_atomic(
      file, fmt::format("chuteflow released particles (x = s, y, z = n of the inclined plane)\n\n{} atoms\n1 atom "
                        "types\n\n{:.17g} {:.17g} xlo xhi\n{:.17g} {:.17g} ylo yhi\n{:.17g} {:.17g} zlo zhi\n\n"
                        "Atoms # sphere\n\n{}\nVelocities\n\n{}",
                        p.size(), lo.x, hi.x, lo.y, hi.y, lo.z, hi.z, atoms, velocities));
}

namespace {

std::string vec(V3 a) { return fmt::format("{:.17g} {:.17g} {:.17g}", a.x, a.y, a.z); }

// `region NAME plane` through the lab point x with the lab normal n (interior on its side).
std::string plane(const char* name, const Frame& f, const Vec3& x, const Vec3& n) {
  return fmt::format("region          {} plane {} {} units box\n", name, vec(f.to_run(to_v3(x))),
                     vec(f.to_run(to_v3(n))));
}

// The chute surface as one region (see the header); returns its name.
std::string surface_regions(const Chute& ch, const Frame& f, std::string& out) {
  out += plane("incline", f, {0.0, 0.0, 0.0}, ch.normal(0.0));
  const double l1 = ch.upper_length(), l2 = ch.transition_length();
  if (ch.shape() == ChuteShape::plane || ch.inclination() <= 0.0 || ch.runout_length() + l2 <= 0.0) return "incline";
  const double s2 = l1 + l2;
  const auto p2 = ch.surface(s2);
  out += plane("runout", f, {p2[0], 0.0, p2[1]}, ch.normal(s2 + 1.0));
  if (!std::isfinite(ch.radius())) {
    out += "region          surface intersect 2 incline runout\n";
    return "surface";
  }
  const V3 c = f.to_run(to_v3(ch.to_lab({l1, 0.0, ch.radius()})));
  const auto p1 = ch.surface(l1);
  const Vec3 t1 = ch.tangent(l1);
  out += fmt::format("region          transition cylinder y {:.17g} {:.17g} {:.17g} INF INF units box\n", c.x, c.z,
                     ch.radius());
  out += plane("before_arc", f, {p1[0], 0.0, p1[1]}, {-t1[0], -t1[1], -t1[2]});
  out += plane("after_arc", f, {p2[0], 0.0, p2[1]}, ch.tangent(s2));
  out += "region          arc union 3 transition before_arc after_arc\n";
  out += "region          surface intersect 3 incline runout arc\n";
  return "surface";
}

}  // namespace

std::string input_script(const Case& c, const Settings& st, const System& s, const Plan& plan) {
  const Chute& ch = *s.walls.chute;
  const Frame f = plane_frame(ch);
  const Model& m = s.model;
  const ContactParams& pp = m.particle;
  const double e_tsuji = tsuji_restitution(pp.normal_damping_ratio);
  const double x_gamma = pp.shear_damping_ratio * std::sqrt(pp.shear_stiffness) /
                         (pp.normal_damping_ratio * std::sqrt(pp.normal_stiffness));
  // EPSD (docs/physics.md §6) is `rolling sds k_roll gamma_roll mu_roll` with the rolling
  // displacement R* theta x n: M = -k_roll R*^2 theta, so k_roll = k_r / R*^2 = 2.25 k_n mu_r^2
  // (one value for every pair and wall, as k_r ∝ R*^2) and mu_roll = mu_r. The dashpot C_r =
  // 2 eta_r sqrt(I_r k_r) depends on each pair's inertia, which one gamma_roll cannot express:
  // the settings refuse rolling_damping > 0 with this engine.
  const bool epsd = m.rolling_resistance == RollingResistances::index<EpsdRollingResistance>;
  auto law = [&](double mu) {
    std::string l = fmt::format("hooke {:.17g} {:.17g} tangential linear_history {:.17g} {:.17g} {:.17g}",
                                pp.normal_stiffness, e_tsuji, pp.shear_stiffness, x_gamma, mu);
    if (epsd)
      l += fmt::format(" rolling sds {:.17g} 0 {:.17g}",
                       2.25 * pp.normal_stiffness * pp.rolling_friction * pp.rolling_friction, pp.rolling_friction);
    return l + " damping tsuji limit_damping";
  };
  const auto q = [](const fs::path& p) { return fmt::format("\"{}\"", p.string()); };
  std::string o = fmt::format(
      "# chuteflow: the DEM of case {} on LAMMPS (dem.engine = \"lammps\"; docs/scale-out.md).\n"
      "# Frame: x = s, y = y, z = n of the inclined plane; contact law of docs/physics.md §2 mapped one to one:\n"
      "# tsuji restitution {:.17g} gives alpha = 2 eta_n = {:.17g}; tangential damping = {:.17g} x normal.\n"
      "units           si\natom_style      sphere\nboundary        m m m\nprocessors      * 1 1\n",
      c.name, e_tsuji, 2.0 * pp.normal_damping_ratio, x_gamma);
  if (plan.restart_file.empty())
    o += fmt::format("atom_modify     map array\nread_data       {}\n", q(plan.dir / data_name));
  else
    o += fmt::format("read_restart    {}\n", q(plan.restart_file));
  o += fmt::format(
      "comm_modify     vel yes\nneighbor        {:.17g} bin\nneigh_modify    delay 0 every 1 check yes\n"
      "pair_style      granular\npair_coeff      * * {}\n",
      s.nl.skin, law(pp.friction));
  const std::string wall_law = law(m.wall.friction);
  o += "# the chute surface: one region (docs/physics.md §1)\n";
  const std::string surface = surface_regions(ch, f, o);
  o += fmt::format("fix             surface all wall/gran/region granular {} region {} contacts\n", wall_law, surface);
  if (s.walls.dam) {
    const ChuteBox b = ch.dam_box();  // its foot, buried below the surface, never touches a particle
    o += fmt::format(
        "region          dam block {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} side out units box\n"
        "fix             dam all wall/gran/region granular {} region dam contacts\n",
        b.s_min, b.s_max, b.y_min, b.y_max, b.n_min - b.n_max, b.n_max, wall_law);
  }
  if (s.walls.side_walls)
    o += fmt::format("fix             side all wall/gran granular {} yplane {:.17g} {:.17g} contacts\n", wall_law,
                     -0.5 * ch.width(), 0.5 * ch.width());
  // Particles past the chute end (and, without side walls, off its sides) are deleted, as ours
  // removes them (dem/step.cpp, remove_outflow); the converter applies our exact criterion.
  double r_max = 0.0;
  for (const double r : s.p.radius) r_max = std::max(r_max, r);
  const double L = ch.length();
  const auto pe = ch.surface(L);
  const Vec3 te = ch.tangent(L);
  o += plane("past_end", f, {pe[0] + r_max * te[0], 0.0, pe[1] + r_max * te[2]}, te);
  std::string outflow = "past_end";
  if (!s.walls.side_walls) {
    const double y = 0.5 * ch.width() + 0.05;
    o += plane("off_left", f, {0.0, y, 0.0}, {0.0, 1.0, 0.0}) + plane("off_right", f, {0.0, -y, 0.0}, {0.0, -1.0, 0.0});
    o += "region          outflow union 3 past_end off_left off_right\n";
    outflow = "outflow";
  }
  const double g = norm(m.gravity);
  o += fmt::format(
      "fix             outflow all evaporate {} 1000000000 {} 4242\n"
      "fix             gravity all gravity {:.17g} vector {}\nfix             integrate all nve/sphere\n"
      "compute         contacts all contact/atom\ntimestep        {:.17g}\n",
      8, outflow, g, vec(f.to_run((1.0 / g) * m.gravity)), m.dt);
  if (plan.ranks > 1) o += "fix             balance all balance 1000 1.05 shift x 10 1.05\n";
  // Records: a file-style variable lists the record steps after the start (and a sentinel).
  std::string steps;
  for (const long k : plan.record_steps)
    if (k > plan.start_step) steps += fmt::format("{}\n", k);
  steps += fmt::format("{}\n", 10 * plan.end_step + 1000000);
  nc::write_text_atomic(plan.dir / records_name, steps);
  const bool first = plan.restart_file.empty() && !plan.record_steps.empty() && plan.record_steps.front() == 0;
  std::string columns =
      "id x y z vx vy vz omegax omegay omegaz c_contacts f_surface[1] f_surface[2] f_surface[3] "
      "f_surface[4]";
  if (s.walls.dam) columns += " f_dam[1] f_dam[2] f_dam[3] f_dam[4]";
  if (s.walls.side_walls) columns += " f_side[1]";
  o += fmt::format(
      "variable        record_file file {}\nvariable        next_record equal next(record_file)\n"
      "dump            records all custom 1 {} {}\n"
      "dump_modify     records every v_next_record first {} sort id format float %.10g\n"
      "restart         {} {}\nthermo_style    custom step atoms\nthermo          {}\nthermo_modify   flush yes\n"
      "run             {} upto\n",
      q(plan.dir / records_name), q(plan.dir / "dump.*.txt"), columns, first ? "yes" : "no", plan.restart_every,
      q(plan.dir / "restart.*"), plan.thermo_every, plan.end_step);
  (void)st;
  return o;
}

}  // namespace cf::dem::lammps
