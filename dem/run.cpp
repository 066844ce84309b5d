// The driver of `chuteflow dem`: release (settled cap or particles file), then the flowing
// phase as a loop of steps with records, checkpoints and failure handling around it.
#include "dem/run.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "core/case_keys.hpp"
#include "core/error.hpp"
#include "core/rest.hpp"
#include "dem/neighbours.hpp"
#include "dem/output.hpp"
#include "dem/release.hpp"
#include "dem/state_io.hpp"
#include "dem/step.hpp"

namespace cf::dem {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

// What a checkpoint depends on: everything but the end time and the keys that do not change
// results (core/keys.hpp).
std::string run_key(const Case& c) {
  std::vector<std::string> skip = names_without_effect(
      {&case_keys::chute, &case_keys::dam, &case_keys::release, &case_keys::material, &key_table, &case_keys::output});
  skip.emplace_back("end_time");
  return state_key(c, {"chute", "dam", "release", "material", "dem", "output"}, skip);
}

// The released state at t = 0: from the particles file, the cache, or a fresh settling; none
// if a signal stopped the settling (nothing is written then).
std::optional<std::string> release(const Case& c, const Settings& st, const Chute& chute, System& s,
                                   const RunOptions& o) {
  if (c.release.kind == ReleaseKind::particles) {
    read_released_particles(c, chute, s.p);
    return fmt::format("{} particles from {}", s.p.size(), c.release.particles_file.string());
  }
  const auto cache = o.out_dir / "settled.nc";
  const std::string key = settled_key(c);
  if (std::filesystem::exists(cache)) {
    System cached;
    cached.model = s.model;
    cached.nl.skin = s.nl.skin;
    try {
      const StateInfo info = read_state(cache, cached);
      if (info.key == key) {
        o.log.info("dem: reusing the settled cap {} ({})", cache.string(), info.note);
        s.p = std::move(cached.p);
        s.nl = std::move(cached.nl);  // the contact history, carried into the first build
        return info.note;
      }
      o.log.info("dem: {} is of another release, material or contact model; settling anew", cache.string());
    } catch (const InputError& e) {
      o.log.info("dem: {} cannot be reused ({}); settling anew", cache.string(), e.what());
    }
  }
  const auto t0 = Clock::now();
  const SettleReport r = settle_cap(c, st, chute, s, o.log, o.stop_requested);
  if (r.interrupted) return std::nullopt;
  const std::string note = fmt::format("{}; {:.1f} s wall time", r.text(), seconds_since(t0));
  o.log.info("dem: {}", note);
  write_state(cache, c, s, {key, 0, 0.0, note}, "chuteflow DEM settled cap");
  return note;
}

std::vector<long> record_steps(const Case& c, double dt) {
  std::vector<long> steps;
  for (const double t : c.output_times()) {
    const long k = std::lround(t / dt);
    if (steps.empty() || k > steps.back()) steps.push_back(k);
  }
  return steps;
}

namespace {

// The state of the checkpoint, checked against the case.
StateInfo resume(const Case& c, const Chute& chute, System& s, const RunOptions& o) {
  const auto dem_path = o.out_dir / "dem.nc", ckpt_path = o.out_dir / "checkpoint.nc";
  if (!std::filesystem::exists(ckpt_path))
    throw InputError(fmt::format("--resume: {} not found (run without --resume first)", ckpt_path.string()));
  if (!std::filesystem::exists(dem_path))
    throw InputError(fmt::format("--resume: {} not found next to the checkpoint", dem_path.string()));
  s.walls = make_walls(chute, c);
  const StateInfo info = read_state(ckpt_path, s);
  if (info.key != run_key(c))
    throw InputError(
        fmt::format("--resume: {} was written for another case (only output.end_time, "
                    "checkpoint_interval, vtk and dem.threads may change on resume)",
                    ckpt_path.string()));
  if (c.output.end_time < s.time)
    throw InputError(
        fmt::format("--resume: output.end_time = {} s is before the checkpoint's t = {:.4f} s ({}); a "
                    "resumed run goes on from there: give a later end time",
                    c.output.end_time, s.time, ckpt_path.string()));
  o.log.info("dem: resuming from {} at t = {:.4f} s", ckpt_path.string(), s.time);
  return info;
}

// The released state at t = 0 with the walls of the flow and its forces; none if stopped.
std::optional<StateInfo> fresh_start(const Case& c, const Settings& st, const Chute& chute, System& s,
                                     const RunOptions& o) {
  const std::optional<std::string> note = release(c, st, chute, s, o);
  if (!note) return std::nullopt;
  StateInfo info{run_key(c), 0, 0.0, *note};
  s.walls = make_walls(chute, c);
  s.time = 0.0;
  s.step = 0;
  build_neighbours(s);
  compute_forces(s);
  return info;
}

}  // namespace

bool run(const Case& c, const Settings& st, const RunOptions& o) {
  if (st.threads > 0) omp_set_num_threads(static_cast<int>(st.threads));
  const Chute chute = c.chute_geometry();
  System s;
  s.model = make_model(c, st);
  s.nl.skin = st.neighbour_skin;
  const auto dem_path = o.out_dir / "dem.nc", ckpt_path = o.out_dir / "checkpoint.nc";
  const std::optional<StateInfo> start = o.resume ? resume(c, chute, s, o) : fresh_start(c, st, chute, s, o);
  if (!start) {
    o.log.info("dem: stopped during the settling; nothing written");
    return false;
  }
  StateInfo info = *start;
  s.model.sleep.on = st.sleep;  // the flow only: the settling never sleeps
  if (!s.walls.cap || s.walls.cap_lift > 1.0) s.walls.cap = false;
  const std::vector<long> steps = record_steps(c, s.model.dt);
  const long end_step = std::lround(c.output.end_time / s.model.dt);
  const auto wall0 = Clock::now();
  const double wall_before = info.wall_time;
  double output_wall = 0.0;  // records and checkpoints: must not stall the loop
  long checkpoints = 0;
  double copied_mb = 0.0;  // into the file the writer goes on with (nc::Writer::last_checkpoint)
  // Stop at rest (core/rest.hpp), checked at each record.
  RestHold hold{info.rest_since};
  bool at_rest = false;
  auto check_rest = [&](const Scalars& sc) {
    info.rest_peak = std::max(info.rest_peak, sc.kinetic_energy);
    if (!c.output.stop_at_rest) return;
    const bool still =
        sc.kinetic_energy <= c.output.rest_energy_fraction * info.rest_peak && max_speed(s.p) < c.output.rest_speed;
    at_rest = held(hold, still, s.time, c.output.rest_hold_time);
    info.rest_since = hold.since;
  };
  // dem.nc is committed at each checkpoint: "running" until the run has stopped (its status),
  // then with the time and reason of the stop. The writer goes on in the previous dem.nc,
  // brought up to date (nc::Writer::checkpoint), so a checkpoint copies one interval's records.
  auto checkpoint = [&](DemOutput& out, bool go_on, std::string_view status = nc::status_running) {
    const auto t0 = Clock::now();
    if (status != nc::status_running) {
      out.writer->redefine();
      out.writer->att(nc::att_stop_time, s.time);
      out.writer->att(nc::att_stop_reason, status == nc::status_interrupted ? nc::stop_interrupted
                                           : at_rest                        ? nc::stop_at_rest
                                                                            : nc::stop_end_time);
    }
    if (go_on) {
      out.writer->checkpoint(status);
      copied_mb += static_cast<double>(out.writer->last_checkpoint().bytes) / 1e6;
    } else {
      out.writer->commit(status);
    }
    ++checkpoints;
    info.wall_time = wall_before + seconds_since(wall0);
    write_state(ckpt_path, c, s, info, "chuteflow DEM checkpoint");
    output_wall += seconds_since(t0);
  };

  DemOutput out = open_output(dem_path, c, s, o.resume, info.note);
  if (!o.resume && !steps.empty() && steps[0] == 0) {
    check_rest(write_record(out, 0, s, c));
    info.record = 1;
    if (c.output.vtk) write_vtk(o.out_dir, 0, s);
  }
  if (!o.resume) checkpoint(out, true);
  const long start_step = s.step;
  const double n = static_cast<double>(s.p.size());
  Progress progress(o.log, "dem", s.time, c.output.end_time, "particle-steps/s");
  auto last_checkpoint = Clock::now();
  try {
    while (s.step < end_step && !at_rest) {
      step(s, st.max_speed);
      if (s.walls.cap && s.walls.cap_lift > 1.0) s.walls.cap = false;  // lifted clear away
      const auto rec = static_cast<std::size_t>(info.record);
      if (rec < steps.size() && s.step == steps[rec]) {
        const auto t0 = Clock::now();
        check_rest(write_record(out, rec, s, c));
        if (c.output.vtk) write_vtk(o.out_dir, rec, s);
        ++info.record;
        output_wall += seconds_since(t0);
      }
      if (s.step % 100 == 0) progress.update(s.time, static_cast<double>(s.step - start_step) * n);
      if (o.should_stop()) {
        checkpoint(out, false, nc::status_interrupted);
        o.log.info("dem: stopped at t = {:.4f} s; {} and {} written; continue with --resume", s.time, dem_path.string(),
                   ckpt_path.string());
        return false;
      }
      if (seconds_since(last_checkpoint) > c.output.checkpoint_interval) {
        checkpoint(out, true);
        last_checkpoint = Clock::now();
      }
    }
  } catch (const RunError& e) {
    out.writer->commit(nc::status_interrupted);
    write_state(o.out_dir / "failed_state.nc", c, s, info, "chuteflow DEM state at the failure");
    throw RunError(fmt::format("{}; {} keeps the records so far, {} the last checkpoint, {} the state at the failure",
                               e.what(), dem_path.string(), ckpt_path.string(),
                               (o.out_dir / "failed_state.nc").string()));
  }
  checkpoint(out, false, nc::status_complete);
  const double wall = seconds_since(wall0);
  progress.finish(s.time, static_cast<double>(s.step - start_step) * n);
  if (c.output.vtk) {
    std::vector<double> times;
    for (std::size_t k = 0; k < static_cast<std::size_t>(info.record); ++k)
      times.push_back(static_cast<double>(steps[k]) * s.model.dt);
    write_pvd(o.out_dir, times);
  }
  const double simulated = s.time - static_cast<double>(start_step) * s.model.dt;
  if (at_rest) o.log.info("dem: at rest at t = {:.3f} s (since t = {:.3f} s; output.stop_at_rest)", s.time, hold.since);
  if (s.model.sleep.on)
    o.log.info("dem: {} of {} particles asleep at the end (dem.sleep)",
               std::count_if(s.p.asleep.begin(), s.p.asleep.end(), [](signed char a) { return a != state_awake; }),
               s.p.size());
  o.log.info(
      "dem: {} particles, {} steps of {:.3g} s in {:.1f} s wall time ({:.1f} s per simulated second, "
      "{:.3g} particle-steps/s), {} neighbour builds, {} spatial sorts, output {:.1f} s ({:.1f} % of the wall "
      "time; {} checkpoints, {:.1f} MB of dem.nc copied), {} removed at the chute end ({:.3f} kg)",
      s.p.size(), s.step - start_step, s.model.dt, wall, simulated > 0 ? wall / simulated : 0.0,
      wall > 0 ? static_cast<double>(s.step - start_step) * n / wall : 0.0, s.nl.builds, s.nl.sorts, output_wall,
      wall > 0 ? 100.0 * output_wall / wall : 0.0, checkpoints, copied_mb, s.removed, s.removed_mass);
  return true;
}

}  // namespace cf::dem
