// Benchmark of `chuteflow compare` at the default case's size: 18,500 particles, the default
// output times (0 to 8.2 s every 0.02 s plus snapshots: 417 records), the 383 x 220 SH grid.
// Writes synthetic dem.nc and sh.nc once (a spreading avalanche: a heap released from the
// cap, stretched and thinned as it runs down to the run-out), then times the comparison and
// prints figures. No assertion: speed is reported, not tested.
//
//   bench_compare [DIR] [--records N]     (DIR default /tmp/chuteflow_compare_bench)
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>

#include "app/full_case.hpp"
#include "compare/run.hpp"
#include "core/netcdf.hpp"
#include "core/netcdf_dem.hpp"
#include "core/netcdf_sh.hpp"

namespace {

using namespace cf;
namespace fs = std::filesystem;

// Particle i at time t: a cap heap whose centre slides down with a = 3 m/s2 and stops on the
// run-out, stretched along s and y and thinned as it goes.
struct Heap {
  std::vector<double> ds, dy, dn, d;
};

void write_dem(const fs::path& path, const app::FullCase& fc, const std::vector<double>& times, std::size_t np) {
  const Case& c = fc.base;
  const Chute chute = c.chute_geometry();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Heap h;
  while (h.ds.size() < np) {  // uniform in the hemisphere of radius 0.1 m
    const double x = 2 * u01(rng) - 1, y = 2 * u01(rng) - 1, z = u01(rng);
    if (x * x + y * y + z * z > 1) continue;
    h.ds.push_back(0.1 * x);
    h.dy.push_back(0.1 * y);
    h.dn.push_back(0.1 * z);
    h.d.push_back(0.004 + 0.002 * u01(rng));
  }
  nc::Writer w(path);
  w.dim(dem_nc::dim_time, 0);
  w.dim(dem_nc::dim_particle, np);
  const nc::Var* const per[] = {&dem_nc::x,
                                &dem_nc::y,
                                &dem_nc::z,
                                &dem_nc::u,
                                &dem_nc::v,
                                &dem_nc::w,
                                &dem_nc::s,
                                &dem_nc::n,
                                &dem_nc::base_force_s,
                                &dem_nc::base_force_y,
                                &dem_nc::base_force_n,
                                &dem_nc::active};
  for (const nc::Var* v : {&dem_nc::time, &dem_nc::diameter, &dem_nc::mass, &dem_nc::mass_retained, &dem_nc::front_s})
    w.var(nc::VarSpec(*v));
  for (const nc::Var* v : per) w.var(nc::VarSpec(*v));
  w.standard_attributes(c, "synthetic dem.nc for bench_compare");
  w.end_define();
  std::vector<double> mass(np);
  for (std::size_t i = 0; i < np; ++i) mass[i] = c.material.density * std::numbers::pi / 6 * std::pow(h.d[i], 3);
  w.put(w.id("diameter"), h.d.data());
  w.put(w.id("mass"), mass.data());
  std::vector<std::vector<float>> rec(std::size(per), std::vector<float>(np));
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double t = times[k], stretch = 1 + 4 * t, centre = std::min(c.cap.position + 1.5 * t * t, 1.7);
    for (std::size_t i = 0; i < np; ++i) {
      const double s = centre + h.ds[i] * stretch, y = h.dy[i] * (1 + t), n = 0.5 * h.d[i] + h.dn[i] / stretch;
      const double speed = centre < 1.7 ? 3 * t * (1 + 0.3 * h.dn[i] / 0.1) : 0.0;
      const Vec3 x = chute.to_lab({s, y, n}), v = chute.vector_to_lab(s, {speed, 0.2 * h.dy[i], 0.0});
      const double fn = n < h.d[i] ? 5 * mass[i] * 9.81 : 0.0;
      const float vals[] = {float(x[0]),      float(x[1]), float(x[2]), float(v[0]),
                            float(v[1]),      float(v[2]), float(s),    float(n),
                            float(-0.4 * fn), 0.0f,        float(fn),   s < chute.length() ? 1.0f : 0.0f};
      for (std::size_t q = 0; q < std::size(per); ++q) rec[q][i] = vals[q];
    }
    for (std::size_t q = 0; q < std::size(per); ++q) w.put(w.id(per[q]->name), {k, 0}, {1, np}, rec[q].data());
    const double zero = 0.0;
    w.put(w.id("time"), {k}, {1}, &t);
    w.put(w.id("mass_retained"), {k}, {1}, &zero);
    w.put(w.id("front_s"), {k}, {1}, &centre);
  }
  w.commit();
}

void write_sh(const fs::path& path, const app::FullCase& fc, const std::vector<double>& times) {
  const Grid g = app::sh_grid(fc);
  nc::Writer w(path);
  w.dim(sh_nc::dim_time, 0);
  w.dim(sh_nc::dim_y, g.ny());
  w.dim(sh_nc::dim_s, g.ns());
  for (const nc::Var* v : {&sh_nc::time, &grid_nc::s, &grid_nc::y, &sh_nc::mass_retained, &sh_nc::front_s})
    w.var(nc::VarSpec(*v));
  for (const nc::Var* v : {&sh_nc::h, &sh_nc::u, &sh_nc::v}) {
    nc::VarSpec spec(*v);
    spec.type = NC_DOUBLE;  // as the benchmark's figures were taken (docs/performance.md)
    w.var(spec);
  }
  w.standard_attributes(fc.base, "synthetic sh.nc for bench_compare");
  w.end_define();
  w.put(w.id("s"), g.s.data());
  w.put(w.id("y"), g.y.data());
  const std::size_t cells = g.ns() * g.ny();
  std::vector<double> h(cells), u(cells), v(cells, 0.0);
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double t = times[k], centre = std::min(fc.base.cap.position + 1.5 * t * t, 1.7), L = 0.1 * (1 + 4 * t);
    for (std::size_t c = 0; c < cells; ++c) {
      const double x = (g.s[c % g.ns()] - centre) / L, y = g.y[c / g.ns()] / (0.1 * (1 + t));
      h[c] = std::max(0.0, 0.03 / (1 + 4 * t) * (1 - x * x - y * y));
      u[c] = h[c] > 0 ? 3 * t : 0.0;
    }
    const std::vector<std::size_t> start{k, 0, 0}, count{1, g.ny(), g.ns()};
    w.put(w.id("h"), start, count, h.data());
    w.put(w.id("u"), start, count, u.data());
    w.put(w.id("v"), start, count, v.data());
    const double zero = 0.0;
    w.put(w.id("time"), {k}, {1}, &t);
    w.put(w.id("mass_retained"), {k}, {1}, &zero);
    w.put(w.id("front_s"), {k}, {1}, &centre);
  }
  w.commit();
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  fs::path dir = "/tmp/chuteflow_compare_bench";
  std::size_t records = 0;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--records" && a + 1 < argc)
      records = std::stoul(argv[++a]);
    else
      dir = arg;
  }
  const app::FullCase fc = app::load_case("", {});
  std::vector<double> times = fc.base.output_times();
  if (records > 0 && records < times.size()) times.resize(records);
  const std::size_t np = 18500;
  fs::create_directories(dir);
  const fs::path dem = dir / "dem.nc", sh = dir / "sh.nc", out = dir / "compare.nc";
  if (!fs::exists(dem) || !fs::exists(sh) || nc::Reader(dem).dim("time") != times.size()) {
    const auto t0 = std::chrono::steady_clock::now();
    write_dem(dem, fc, times, np);
    write_sh(sh, fc, times);
    fmt::print("synthetic inputs: {} particles x {} records, {} MB + {} MB, written in {:.1f} s\n", np, times.size(),
               fs::file_size(dem) >> 20, fs::file_size(sh) >> 20, seconds_since(t0));
  }
  RunOptions o;
  o.log = Log::detect(Verbosity::normal);
  const auto t0 = std::chrono::steady_clock::now();
  compare::run(dem, sh, out, {}, o);
  const double wall = seconds_since(t0);
  const Grid g = app::sh_grid(fc);
  fmt::print(
      "compare: {} records, {} particles, {} x {} cells: {:.1f} s wall ({:.0f} ms per record, {:.2e} "
      "particle-records/s); compare.nc {} MB\n",
      times.size(), np, g.ns(), g.ny(), wall, 1e3 * wall / static_cast<double>(times.size()),
      static_cast<double>(np * times.size()) / wall, fs::file_size(out) >> 20);
  return 0;
}
