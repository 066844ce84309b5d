// `chuteflow sh`: the time loop of a case with its output schedule.
#include "savage_hutter/run.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "core/progress.hpp"
#include "core/rest.hpp"
#include "savage_hutter/output.hpp"
#include "savage_hutter/phases.hpp"
#include "savage_hutter/solver.hpp"

namespace cf::sh {

namespace {
void check_finite(const Solver& S) {
  const double v = total_volume(S);
  if (!std::isfinite(v) || !std::isfinite(max_speed(S.model, S.w)))
    throw RunError(fmt::format("sh: the solution is no longer finite at t = {:.6g} s (step {})", S.t, S.steps));
}
}  // namespace

bool run(const Case& c, const Settings& s, const RunOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  if (s.threads > 0) omp_set_num_threads(static_cast<int>(s.threads));
  Solver S = make_solver(c, s);
  const double cells = static_cast<double>(S.model.grid.ns() * S.model.grid.ny());
  auto out = open_output(c, s, S.model, o.out_dir / "sh.nc");
  const double v0 = total_volume(S);
  o.log.info("sh: {} x {} cells, {} scheme, released {:.4g} kg", S.model.grid.ns(), S.model.grid.ny(),
             s.scheme == Scheme::noc ? "NOC" : "central-upwind", mass(S));
  const auto times = c.output_times();
  Progress progress(o.log, "sh", 0.0, c.output.end_time, "cell-updates/s");
  write_record(*out, c, S);
  // Stop at rest (core/rest.hpp): no cell faster than output.rest_speed for rest_hold_time.
  RestHold hold;
  bool at_rest = false;
  for (std::size_t i = 1; i < times.size() && !o.should_stop() && !at_rest; ++i) {
    while (S.t < times[i] && !o.should_stop()) {
      step(S, times[i]);
      if (S.steps % 200 < 2) {
        check_finite(S);
        progress.update(S.t, static_cast<double>(S.steps) * cells);
      }
    }
    check_finite(S);
    write_record(*out, c, S);
    if (c.output.stop_at_rest)
      at_rest = held(hold, max_speed(S.model, S.w) < c.output.rest_speed, S.t, c.output.rest_hold_time);
  }
  progress.finish(S.t, static_cast<double>(S.steps) * cells);
  out->file.redefine();
  out->file.att(nc::att_stop_time, S.t);
  out->file.att(nc::att_stop_reason, o.should_stop() ? nc::stop_interrupted
                                     : at_rest       ? nc::stop_at_rest
                                                     : nc::stop_end_time);
  out->file.att(nc::att_wall_time, std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count());
  out->file.commit(o.should_stop() ? nc::status_interrupted : nc::status_complete);
  if (at_rest) o.log.info("sh: at rest at t = {:.4g} s (since t = {:.4g} s; output.stop_at_rest)", S.t, hold.since);
  const double rho = S.model.p.bulk_density;
  o.log.info(
      "sh: t = {:.4g} s after {} steps; on the chute {:.4g} kg, out {:.4g} kg, traces removed {:.2g} kg, mass balance "
      "error {:.2g}",
      S.t, S.steps, rho * volume(S.model, S.w), rho * S.outflow, rho * S.traces, std::abs(total_volume(S) - v0) / v0);
  if (!o.should_stop()) return true;
  o.log.warn("sh: stopped at t = {:.4g} s; {} holds the records so far", S.t, (o.out_dir / "sh.nc").string());
  return false;
}

}  // namespace cf::sh
