// `chuteflow compare`: the driver. Per comparison time, named phases: read the DEM snapshot,
// coarse-grain it (weights, column sums, layer sums), derive the DEM fields, read (and
// interpolate) the SH fields, compare, write the record. Final-state metrics at the end.
#include "compare/run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "compare/coarse_grain.hpp"
#include "compare/fields.hpp"
#include "compare/inputs.hpp"
#include "compare/output.hpp"
#include "compare/settings.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"

namespace cf::compare {

namespace {

// SH fields at time t, linear in time between the two bracketing records (cached).
class ShAtTime {
 public:
  explicit ShAtTime(const ShInput& sh) : sh_(sh) {}
  const ShFields& at(double t) {
    const Bracket b = bracket(sh_.time, t);
    if (sh_.time.size() == 1 || b.w < 1e-9) return record(b.k, 0);
    if (b.w > 1.0 - 1e-9) return record(b.k + 1, 0);
    const ShFields& a = record(b.k, 0);
    const ShFields& c = record(b.k + 1, 1);
    mixed_.resize(a.h.size());
    for (std::size_t i = 0; i < a.h.size(); ++i) {
      mixed_.h[i] = (1.0 - b.w) * a.h[i] + b.w * c.h[i];
      // Velocities as momentum / depth, so a cell wetting between the records is consistent.
      const double h = mixed_.h[i];
      mixed_.u[i] = h > 0 ? ((1.0 - b.w) * a.h[i] * a.u[i] + b.w * c.h[i] * c.u[i]) / h : 0.0;
      mixed_.v[i] = h > 0 ? ((1.0 - b.w) * a.h[i] * a.v[i] + b.w * c.h[i] * c.v[i]) / h : 0.0;
    }
    return mixed_;
  }

 private:
  const ShFields& record(std::size_t k, int slot) {
    for (int q = 0; q < 2; ++q)
      if (index_[q] == static_cast<long>(k)) return cache_[q];
    read_sh(sh_, k, cache_[slot]);
    index_[slot] = static_cast<long>(k);
    return cache_[slot];
  }
  const ShInput& sh_;
  ShFields cache_[2], mixed_;
  long index_[2] = {-1, -1};
};

// Everything one time needs, reused from record to record (no allocation in steady state
// beyond the netCDF reads).
struct Work {
  Particles particles;
  Weights weights;
  ColumnSums columns;
  LayerSums layers;
  DemFields dem;
  ShFields sh;
  Discrepancy disc;
  Profiles profiles;
  // The DEM record the fields above hold: a record held past the DEM's rest (match_times) is
  // coarse-grained once.
  std::size_t dem_record = static_cast<std::size_t>(-1);
};

// Wall time spent in each phase, s.
struct PhaseTimes {
  double read_dem = 0, coarse_grain = 0, read_sh = 0, compare = 0, write = 0;
};

class Stopwatch {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return dt;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

void coarse_grain_snapshot(const Grid& g, const Chute& chute, const Settings& s, const MaterialParams& material,
                           Work& w) {
  sort_by_cell(g, w.particles);
  kernel_weights(g, {s.kernel, s.width}, w.particles, w.weights);
  column_sums(g, w.particles, w.weights, w.columns);
  w.layers.resize(g.ns() * g.ny(), static_cast<std::size_t>(s.layers));
  layer_thickness(w.columns, s.column_extent, w.layers);
  layer_sums(g, w.particles, w.weights, w.layers);
  dem_fields(g, chute, w.columns, w.layers, material.density, material.bulk_solid_fraction, s, w.dem);
}

double total(const std::vector<double>& per_area, const Grid& g) {
  double m = 0;
  for (double x : per_area) m += x;
  return m * g.ds * g.dy;
}

// What every record needs, set up once.
struct Context {
  const DemInput& dem;
  const ShInput& sh;
  const Settings& s;
  const Chute& chute;
  const DamMasks& masks;
  const std::vector<std::size_t>& station_cell;
};

// The named phases of one comparison time t: DEM record k -> output record r.
void compare_record(const Context& x, std::size_t r, std::size_t k, double t, ShAtTime& sh_at, Work& w,
                    PhaseTimes& phases, nc::Writer& out) {
  const Grid& g = x.sh.grid;
  Stopwatch clock;
  if (k != w.dem_record) {
    read_snapshot(x.dem, x.chute, k, w.particles);
    phases.read_dem += clock.lap();
    coarse_grain_snapshot(g, x.chute, x.s, x.dem.kase.material, w);
    phases.coarse_grain += clock.lap();
    w.dem_record = k;
  }
  w.sh = sh_at.at(t);
  phases.read_sh += clock.lap();
  sh_froude(g, x.chute, x.s.wet_depth, w.sh);
  compare_fields(w.dem, w.sh, x.masks.solid, x.masks.near_dam, x.s, w.disc);
  station_profiles(w.layers, x.station_cell, w.profiles);
  const Bracket b = bracket(x.sh.time, t);
  const Record rec{t,
                   &w.dem,
                   &w.sh,
                   &w.disc,
                   x.dem.mass_retained[k],
                   interpolate(x.sh.mass_retained, b),
                   x.dem.front_s[k],
                   interpolate(x.sh.front_s, b),
                   total(w.dem.mass, g),
                   &w.profiles};
  phases.compare += clock.lap();
  write_record(out, r, g, rec);
  phases.write += clock.lap();
}

}  // namespace

void run(const std::filesystem::path& dem_nc, const std::filesystem::path& sh_nc, const std::filesystem::path& out_nc,
         const std::vector<std::string>& overrides, const RunOptions& o) {
  Stopwatch wall;
  const DemInput dem = open_dem(dem_nc, overrides);
  const ShInput sh = open_sh(sh_nc, overrides);
  const std::string dn = dem_nc.string(), sn = sh_nc.string();
  check_same_geometry(dem.kase, sh.kase, dn, sn);
  check_grid(sh, dem.kase);
  Case kase = dem.kase;
  const Settings s = read_settings(kase);  // records [compare] in the resolved case
  set_threads(s.threads);
  const TimeMatch tm = match_times(dem.time, sh.time, dn, sn, record_time_tolerance(dem_nc), dem.at_rest, sh.at_rest);
  if (dem.interrupted || sh.interrupted)
    o.log.warn(
        "compare: {} was interrupted at t = {:.3f} s of output.end_time = {} s: the comparison covers that "
        "part only (continue the run: `chuteflow paired` again, or `chuteflow dem --resume`)",
        dem.interrupted ? dn : sn, dem.interrupted ? dem.time.back() : sh.time.back(), kase.output.end_time);
  if (dem.at_rest && tm.times.back() > dem.time.back())
    o.log.info("compare: the DEM came to rest at t = {:.3f} s; held at its last record to t = {:.3f} s",
               dem.time.back(), tm.times.back());
  if (sh.at_rest && tm.times.back() > sh.time.back())
    o.log.info("compare: the SH came to rest at t = {:.3f} s; held at its last record to t = {:.3f} s", sh.time.back(),
               tm.times.back());
  if (!tm.exact)
    o.log.warn(
        "the output times of {} and {} differ: the SH fields are interpolated linearly in time to the {} "
        "DEM times in the common range",
        sn, dn, tm.dem_records.size());
  const Chute chute = kase.chute_geometry();
  const Grid& g = sh.grid;
  DamMasks masks = dam_masks(g, chute, s.near_dam_distance, s.shadow_length);
  for (std::size_t c = 0; c < masks.solid.size(); ++c) masks.solid[c] |= sh.solid[c];
  const std::vector<double> stations = station_positions(kase, s);
  const std::vector<std::size_t> station_cell = station_cells(g, stations);
  const Context x{dem, sh, s, chute, masks, station_cell};

  nc::Writer out(out_nc);
  define_output(out, kase, g, chute, stations, static_cast<std::size_t>(s.layers));
  ShAtTime sh_at(sh);
  Work w;
  PhaseTimes phases;
  const double t0 = tm.times.front(), t1 = tm.times.back();
  Progress progress(o.log, "compare", t0, t1, "records/s");
  for (std::size_t r = 0; r < tm.dem_records.size(); ++r) {
    if (o.should_stop()) throw RunError(fmt::format("{}: interrupted; nothing written", out_nc.string()));
    compare_record(x, r, tm.dem_records[r], tm.times[r], sh_at, w, phases, out);
    progress.update(tm.times[r], static_cast<double>(r + 1));
  }
  DepositMetrics m = deposit_metrics(g, w.dem.h, w.sh.h, masks.solid, masks.shadow, s.wet_depth);
  double released = 0.0;
  for (double mi : dem.mass) released += mi;
  // At rest as everywhere else (the stop at rest, mass_retained): slower than output.rest_speed.
  dem_runout(w.particles, released, kase.output.rest_speed, m);  // w.particles: the last record's
  write_metrics(out, m, t1);
  out.commit();
  progress.finish(t1, static_cast<double>(tm.dem_records.size()));
  o.log.info("compare: {} records, {} particles, {} x {} cells in {:.1f} s -> {}", tm.dem_records.size(), dem.particles,
             g.ns(), g.ny(), wall.lap(), out_nc.string());
  o.log.info(
      "  phases: read dem.nc {:.1f} s, coarse-grain {:.1f} s, read sh.nc {:.1f} s, compare {:.1f} s, write "
      "{:.1f} s",
      phases.read_dem, phases.coarse_grain, phases.read_sh, phases.compare, phases.write);
  const std::string p99 = std::isfinite(m.runout_dem_p99) ? fmt::format("{:.3f} m", m.runout_dem_p99)
                                                          : std::string("none, no particle at rest");
  o.log.info(
      "  run-out dem {:.3f} m (99th percentile at rest: {}, {:.3g} kg left the chute), sh {:.3f} m; "
      "deposit overlap (Jaccard) {:.3f}",
      m.runout_dem, p99, m.mass_left_chute_dem, m.runout_sh, m.jaccard);
}

}  // namespace cf::compare
