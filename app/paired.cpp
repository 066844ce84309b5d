#include "app/paired.hpp"

#include <fmt/format.h>

#include <chrono>
#include <ctime>
#include <sstream>
#include <thread>

#include "app/child.hpp"
#include "app/full_case.hpp"
#include "app/report_tool.hpp"
#include "app/run_lock.hpp"
#include "chuteflow_version.hpp"
#include "core/error.hpp"
#include "core/netcdf.hpp"
#include "core/netcdf_dem.hpp"
#include "core/netcdf_sh.hpp"
#include "dem/run.hpp"

namespace cf::app {

namespace fs = std::filesystem;

PairedPlan plan_paired(const PairedState& s, bool force) {
  PairedPlan p;
  p.run_dem = force || !s.dem.reusable();
  p.resume_dem = p.run_dem && !force && s.checkpoint_matches;
  p.run_sh = force || !s.sh.reusable();
  p.run_compare = p.run_dem || p.run_sh || !s.compare.reusable() || !s.compare_newer;
  p.run_report = p.run_compare || !s.report_newer || force;
  return p;
}

namespace {

bool newer_or_same(const fs::path& a, const fs::path& b) {
  std::error_code e1, e2;
  const auto ta = fs::last_write_time(a, e1), tb = fs::last_write_time(b, e2);
  return !e1 && !e2 && ta >= tb;
}

bool checkpoint_matches(const fs::path& f, const TomlValue& cur, const TomlValue& raw) {
  std::error_code ec;
  if (!fs::is_regular_file(f, ec)) return false;
  try {
    nc::Reader r(f);
    const std::string text = r.att_text(nc::att_case);
    // `dem --resume` may run further
    return text.empty() || stamp_matches(parse_stamp(text), cur, raw, prefix_stamp_rule(Output::dem));
  } catch (const std::exception&) {
    return false;
  }
}

// Reuse takes only a file whose `status` is "complete" (absent: written before the status
// existed, judged by its last time alone).
void require_complete_status(OutputState& st, const fs::path& file) {
  if (!st.reusable()) return;
  try {
    const std::string status = nc::Reader(file).status();
    if (status.empty() || status == nc::status_complete) return;
    st.complete = false;
    st.why = fmt::format("its status is \"{}\"", status);
  } catch (const std::exception&) {
    st.complete = false;
    st.why = "unreadable";
  }
}

PairedState inspect(const fs::path& dir, const Case& c) {
  const TomlValue cur = parse_stamp(c.resolved_text());
  const double T = c.output.end_time;
  PairedState s;
  s.dem = inspect_output(dir / "dem.nc", Output::dem, cur, c.raw, T);
  s.sh = inspect_output(dir / "sh.nc", Output::sh, cur, c.raw, T);
  s.compare = inspect_output(dir / "compare.nc", Output::compare, cur, c.raw, T);
  require_complete_status(s.dem, dir / "dem.nc");
  require_complete_status(s.sh, dir / "sh.nc");
  require_complete_status(s.compare, dir / "compare.nc");
  s.checkpoint_matches = checkpoint_matches(dir / "checkpoint.nc", cur, c.raw);
  s.compare_newer =
      newer_or_same(dir / "compare.nc", dir / "dem.nc") && newer_or_same(dir / "compare.nc", dir / "sh.nc");
  s.report_newer =
      newer_or_same(dir / "report.html", dir / "compare.nc") && written_by_this_version(dir / "report.html");
  return s;
}

// The case's [compare] keys as --set overrides: `compare` reads the case stored in dem.nc,
// which was reused if it differs only in [compare]. The resolved section when this binary
// reads it (every key, defaults included), else the keys given.
std::vector<std::string> compare_overrides(const Case& c) {
  std::vector<std::string> out;
  const auto& r = c.resolved.as_table();
  const auto& t = r.count("compare") ? r : c.raw.as_table();
  const auto it = t.find("compare");
  if (it == t.end() || !it->second.is_table()) return out;
  for (const auto& [k, v] : it->second.as_table()) out.push_back(fmt::format("compare.{}={}", k, toml_text(v)));
  return out;
}

bool has_raw_key(const Case& c, const char* section, const char* key) {
  const auto& t = c.raw.as_table();
  const auto it = t.find(section);
  return it != t.end() && it->second.is_table() && it->second.as_table().count(key);
}

std::vector<std::string> solver_argv(const std::string& sub, const PairedRequest& req, const RunOptions& o) {
  std::vector<std::string> a = {self_exe().string(), sub};
  if (!req.case_path.empty()) a.push_back(req.case_path);
  a.insert(a.end(), {"--out", req.dir.string()});
  for (const auto& s : req.overrides) a.insert(a.end(), {"--set", s});
  if (o.log.verbosity == Verbosity::quiet) a.push_back("-q");
  if (o.log.verbosity == Verbosity::verbose) a.push_back("-v");
  return a;
}

// Throw for a failed child: exit 2 -> InputError, anything else -> RunError.
void check_child(const Child& c) {
  if (c.exit_code == 0) return;
  const std::string tail = c.log.empty() ? "" : "\n" + log_tail(c.log) + fmt::format("  (log: {})", c.log.string());
  const std::string msg = fmt::format("chuteflow {} exited with code {}{}", c.label, c.exit_code, tail);
  if (c.exit_code == exit_bad_input) throw InputError(msg);
  throw RunError(msg);
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  char stamp[64];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return stamp;
}

// DIR/run_times.toml: wall time of each part when it last ran (read by the report); a part
// taken from another run directory (--sh-from) records that directory as `taken_from`.
void record_times(const fs::path& dir, const std::vector<Child>& ran, const fs::path& taken_from = {}) {
  const fs::path f = dir / "run_times.toml";
  TomlValue t = TomlTable{};
  std::error_code ec;
  if (fs::is_regular_file(f, ec)) {
    try {
      t = toml::parse<toml::discard_comments, std::map, std::vector>(f.string());
    } catch (const std::exception&) {
      t = TomlTable{};
    }
  }
  for (const auto& c : ran) {
    TomlTable e;
    e["wall_seconds"] = c.wall_seconds;
    e["finished"] = utc_now();
    e["exit_code"] = static_cast<toml::integer>(c.exit_code);
    if (!taken_from.empty()) e["taken_from"] = fs::relative(taken_from, dir).string();
    t.as_table()[c.label] = TomlValue(e);
  }
  t.as_table()["chuteflow"] = fmt::format("{} (git {})", CHUTEFLOW_VERSION, CHUTEFLOW_GIT_REVISION);
  std::ostringstream os;
  os << "# Wall time of each part of the paired run when it last ran (chuteflow paired).\n" << toml::format(t, 0, 15);
  nc::write_text_atomic(f, os.str());
}

// Run the children, wait, record the times; returns exit_interrupted on a stop, else 0.
int run_stage(std::vector<Child> children, const fs::path& dir, const RunOptions& o) {
  if (children.empty()) return 0;
  const bool stopped = wait_all(children, o.stop_requested);
  record_times(dir, children);
  if (stopped) return exit_interrupted;
  for (const auto& c : children) check_child(c);
  return 0;
}

void require_finished(const OutputState& s, const char* file) {
  if (!s.reusable()) throw RunError(fmt::format("{} is not complete after its run: {}", file, s.why));
}

int interrupted(const fs::path& dir, const Log& log) {
  log.warn("interrupted: finished files in {} are kept{}; run the same command again to continue", dir.string(),
           fs::exists(dir / "checkpoint.nc") ? ", the DEM resumes from checkpoint.nc" : "");
  return exit_interrupted;
}

// dem and sh at the same time: the DEM keeps the terminal, the SH writes to DIR/sh.log.
std::vector<Child> start_solvers(const PairedPlan& plan, const PairedRequest& req, const RunOptions& o, const Case& c) {
  const Log& log = o.log;
  std::vector<Child> solvers;
  if (plan.run_dem) {
    auto argv = solver_argv("dem", req, o);
    if (plan.resume_dem) argv.push_back("--resume");
    log.info("dem: {} (case {})", plan.resume_dem ? "resuming from checkpoint.nc" : "running", c.name);
    solvers.push_back(spawn("dem", argv, req.dem_log ? req.dir / "dem.log" : fs::path{}));
  }
  if (plan.run_sh) {
    auto argv = solver_argv("sh", req, o);
    // SH alongside the DEM: one thread, unless the case says otherwise.
    if (plan.run_dem && !has_raw_key(c, "sh", "threads")) argv.insert(argv.end(), {"--set", "sh.threads=1"});
    const fs::path sh_log = req.sh_log ? req.dir / "sh.log" : fs::path{};
    log.info("sh: running{}", sh_log.empty() ? "" : fmt::format(" alongside, output in {}", sh_log.string()));
    solvers.push_back(spawn("sh", argv, sh_log));
  }
  return solvers;
}

// `compare` of DIR/dem.nc against `sh` into `out` (compare.nc), unless it is newer than both.
int compare_stage(const PairedRequest& req, const RunOptions& o, const Case& c, const fs::path& sh, const fs::path& out,
                  const char* label) {
  if (!o.force && newer_or_same(out, req.dir / "dem.nc") && newer_or_same(out, sh)) {
    o.log.info("{}: reusing {}", label, out.string());
    return 0;
  }
  std::vector<std::string> argv = {self_exe().string(), "compare", "--dem",     (req.dir / "dem.nc").string(), "--sh",
                                   sh.string(),         "--out",   out.string()};
  for (const auto& s : compare_overrides(c)) argv.insert(argv.end(), {"--set", s});
  if (o.log.verbosity == Verbosity::quiet) argv.push_back("-q");
  o.log.info("{}: running", label);
  return run_stage({spawn(label, argv)}, req.dir, o);
}

// --closure: DIR/closure.toml from DIR/compare.nc, SH with it in DIR/closure/, its comparison.
int closure_stage(const PairedRequest& req, const RunOptions& o, const Case& c) {
  const fs::path toml = req.dir / "closure.toml", sub = req.dir / "closure";
  if (o.force || !newer_or_same(toml, req.dir / "compare.nc")) {
    std::vector<std::string> argv = {self_exe().string(), "closure", req.dir.string()};
    if (o.log.verbosity == Verbosity::quiet) argv.push_back("-q");
    o.log.info("closure: fitting the Pouliquen-Forterre law to the DEM");
    if (run_stage({spawn("closure", argv)}, req.dir, o) == exit_interrupted) return exit_interrupted;
  } else {
    o.log.info("closure: reusing {}", toml.string());
  }
  PairedRequest second = req;
  second.dir = sub;
  for (auto& s : fragment_overrides(toml.string())) second.overrides.push_back(std::move(s));
  const FullCase fc = load_case(req.case_path, second.overrides);
  ensure_run_dir(sub);
  if (o.force || !sh_finished_in(sub, fc.base) || !newer_or_same(sub / "sh.nc", toml)) {
    o.log.info("sh_closure: running with {}, output in {}", toml.string(), (sub / "sh.log").string());
    if (run_stage({spawn("sh_closure", solver_argv("sh", second, o), sub / "sh.log")}, req.dir, o) == exit_interrupted)
      return exit_interrupted;
  } else {
    o.log.info("sh_closure: reusing {}", (sub / "sh.nc").string());
  }
  return compare_stage(req, o, c, sub / "sh.nc", sub / "compare.nc", "compare_closure");
}

// What another run's dem.nc or sh.nc holds of this run's: `why` not ("" when it does), how many
// of its records are this run's, and its times. It does when it is a finished run of the same
// solver case but for output.end_time (prefix_stamp_rule) whose records begin with this run's:
// the DEM's step for step (dem::record_steps), the SH's at this run's output times; to this
// run's end time, or all of them when it stopped at rest before. Both solvers step to each
// record time and read the end time only to stop, so those records are the ones this run would
// write (docs/dem.md, "Taking another run's DEM"; docs/savage-hutter.md, "Taking another run's SH").
struct Prefix {
  std::string why;
  std::size_t records = 0;
  std::vector<double> times;
  std::string stop_reason;
  bool same_case = false;  // the stamp matches with output.end_time too
  bool whole() const { return records == times.size(); }
};

Prefix output_prefix(const fs::path& src, Output kind, const Case& c) {
  Prefix p;
  std::error_code ec;
  if (!fs::is_regular_file(src, ec)) {
    p.why = fmt::format("no {} there", src.filename().string());
    return p;
  }
  try {
    nc::Reader r(src);
    if (r.status() != nc::status_complete) {
      p.why = fmt::format("its status is \"{}\"", r.status());
      return p;
    }
    const TomlValue stored = parse_stamp(r.att_text(nc::att_case)), cur = parse_stamp(c.resolved_text());
    const std::string d = stamp_difference(stored, cur, c.raw, prefix_stamp_rule(kind));
    if (!d.empty()) {
      p.why = fmt::format("made from another {} case: {}", kind == Output::dem ? "DEM" : "SH", d);
      return p;
    }
    p.same_case = stamp_matches(stored, cur, c.raw, stamp_rule(kind));
    p.stop_reason = r.att_text(nc::att_stop_reason);
    p.times = r.get_double(std::string(kind == Output::dem ? dem_nc::time.name : sh_nc::time.name));
    // This run's record times: the DEM's as step numbers of its time step, the SH's as times.
    std::vector<double> want;
    double tol = 0;  // s
    if (kind == Output::dem) {
      const double dt = r.att_double(dem_nc::att_time_step);
      for (const long step : dem::record_steps(c, dt)) want.push_back(static_cast<double>(step) * dt);
      tol = 0.5 * dt;  // the same step
    } else {
      want = c.output_times();
      tol = 1e-9 * std::max(1.0, c.output.end_time);  // the round-off of the SH's clock
    }
    p.records = std::min(p.times.size(), want.size());
    for (std::size_t k = 0; k < p.records; ++k)
      if (!(std::abs(p.times[k] - want[k]) < tol)) {
        p.why = fmt::format("its record {} (t = {} s) is not one of this run's", k, p.times[k]);
        return p;
      }
    if (p.records < want.size() && p.stop_reason != nc::stop_at_rest)
      p.why = fmt::format("it ends at t = {} s, before this run's end", p.times.empty() ? 0.0 : p.times.back());
    else if (p.records == 0)
      p.why = "it has no records";
  } catch (const std::exception& e) {
    p.why = std::string("unreadable: ") + e.what();
  }
  return p;
}

// Take the other run's output at `dest` when output_prefix says it holds this run's: hard-linked
// when it is of this very case, else its first records written here with this case as their
// stamp. The time it took goes to run_times.toml with `taken_from`. True when taken.
bool take_prefix(const fs::path& src, const fs::path& dest, Output kind, const Case& c, const Prefix& p,
                 const fs::path& from_dir, const Log& log) {
  const char* label = kind == Output::dem ? "dem" : "sh";
  const char* what = kind == Output::dem ? "DEM" : "SH";
  const double t0 = steady_seconds();
  if (p.whole() && p.same_case) {
    if (!link_or_copy(src, dest)) return false;
    log.info("{}: taking {} (the same {} case)", label, src.string(), what);
  } else {
    const double stop = p.times[p.records - 1];
    nc::copy_first_records(
        src, dest, p.records,
        {{std::string(nc::att_case), c.resolved_text()},
         {std::string(nc::att_stop_reason), p.whole() ? p.stop_reason : std::string(nc::stop_end_time)},
         {std::string(nc::att_status), std::string(nc::status_complete)},
         {"history", fmt::format("{} the first {} records of {} (the same {} case, to t = {} s) taken by chuteflow {}",
                                 utc_now(), p.records, fs::absolute(src).lexically_normal().string(), what,
                                 p.times.back(), CHUTEFLOW_VERSION)}},
        {{std::string(nc::att_stop_time), stop}});
    log.info("{}: taking the first {} records of {} (the same {} case, to t = {:.4g} s)", label, p.records,
             src.string(), what, stop);
  }
  Child taken;
  taken.label = label;
  taken.exit_code = 0;
  taken.wall_seconds = steady_seconds() - t0;
  record_times(dest.parent_path(), {taken}, from_dir);
  return true;
}

// --sh-from: what DIR/sh.nc of the other run directory offers this run.
enum class ShFrom { taken, wait, absent };

// Take the other directory's sh.nc (or its first records, take_prefix) when it holds this case's
// SH (and, with --force, was written after `since`: not a file the force is meant to redo);
// `wait` while a run holds that directory.
ShFrom take_sh_from(const PairedRequest& req, const Case& c, const RunOptions& o, fs::file_time_type since) {
  const fs::path src = req.sh_from / "sh.nc";
  std::error_code ec;
  const bool fresh = !o.force || fs::last_write_time(src, ec) >= since;
  if (fresh && !ec) {
    const Prefix p = output_prefix(src, Output::sh, c);
    if (p.why.empty() && take_prefix(src, req.dir / "sh.nc", Output::sh, c, p, req.sh_from, o.log))
      return ShFrom::taken;
  }
  return run_in_progress(req.sh_from) ? ShFrom::wait : ShFrom::absent;
}

// After the DEM: wait for the other directory's run to finish its SH; true when taken.
bool wait_for_sh_from(const PairedRequest& req, const Case& c, const RunOptions& o, fs::file_time_type since) {
  o.log.info("sh: waiting for {} (a run in progress there)", (req.sh_from / "sh.nc").string());
  for (;;) {
    const ShFrom f = take_sh_from(req, c, o, since);
    if (f != ShFrom::wait) return f == ShFrom::taken;
    if (o.should_stop()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
}

// --dem-from: DIR/dem.nc (or its first records) when it holds this run's DEM. True when taken.
bool take_dem_from(const PairedRequest& req, const Case& c, const RunOptions& o) {
  const fs::path src = req.dem_from / "dem.nc";
  const Prefix p = output_prefix(src, Output::dem, c);
  if (!p.why.empty()) {
    o.log.info("dem: not taking {}: {}", src.string(), p.why);
    return false;
  }
  return take_prefix(src, req.dir / "dem.nc", Output::dem, c, p, req.dem_from, o.log);
}

}  // namespace

void ensure_run_dir(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(fmt::format("--out {}: exists and is not a directory", dir.string()));
  fs::create_directories(dir, ec);
  if (ec) throw InputError(fmt::format("--out {}: cannot create the directory: {}", dir.string(), ec.message()));
}

bool paired_complete(const fs::path& dir, const Case& c, bool with_report) {
  const PairedState s = inspect(dir, c);
  return s.dem.reusable() && s.sh.reusable() && s.compare.reusable() && s.compare_newer &&
         (!with_report || s.report_newer);
}

bool link_or_copy(const fs::path& from, const fs::path& to) {
  const fs::path temp = nc::temporary_name(to);
  std::error_code ec;
  fs::create_hard_link(from, temp, ec);
  if (ec) {
    ec.clear();
    fs::copy_file(from, temp, fs::copy_options::overwrite_existing, ec);
  }
  if (!ec) fs::rename(temp, to, ec);
  if (!ec) return true;
  std::error_code rm;
  fs::remove(temp, rm);
  return false;
}

bool sh_held_in(const fs::path& dir, const Case& c) { return output_prefix(dir / "sh.nc", Output::sh, c).why.empty(); }

bool sh_finished_in(const fs::path& dir, const Case& c) {
  OutputState s = inspect_output(dir / "sh.nc", Output::sh, parse_stamp(c.resolved_text()), c.raw, c.output.end_time);
  require_complete_status(s, dir / "sh.nc");
  return s.reusable();
}

int paired_run(const PairedRequest& req, const RunOptions& o) {
  const FullCase fc = load_case(req.case_path, req.overrides);  // bad input: exit 2 before anything runs
  std::error_code ec;
  if (!req.sh_from.empty() && !fs::is_directory(req.sh_from, ec))
    throw InputError(fmt::format("--sh-from {}: no such run directory", req.sh_from.string()));
  if (!req.dem_from.empty() && !fs::is_directory(req.dem_from, ec))
    throw InputError(fmt::format("--dem-from {}: no such run directory", req.dem_from.string()));
  ensure_run_dir(req.dir);
  const Case& c = fc.base;
  const RunLock lock(req.dir, "paired", c.name, c.resolved_text());  // one writer: exit 2 if taken
  const Log& log = o.log;
  const PairedState st = inspect(req.dir, c);
  PairedPlan plan = plan_paired(st, o.force);
  // --sh-from: take the other directory's SH, or wait for it after the DEM, or run it here.
  const fs::file_time_type since = fs::file_time_type::clock::now();
  const bool reuse_sh = !plan.run_sh;
  bool wait_sh = false;
  if (plan.run_sh && !req.sh_from.empty()) {
    const ShFrom f = take_sh_from(req, c, o, since);
    plan.run_sh = f == ShFrom::absent;
    wait_sh = f == ShFrom::wait;
  }
  // --dem-from: take the other directory's DEM (or its first records), else run it here.
  const bool reuse_dem = !plan.run_dem;
  if (plan.run_dem && !o.force && !req.dem_from.empty() && take_dem_from(req, c, o))
    plan.run_dem = plan.resume_dem = false;
  if (reuse_dem)
    log.info("dem: reusing {}", (req.dir / "dem.nc").string());
  else if (plan.run_dem && st.dem.exists)
    log.info("dem: {} is {}", (req.dir / "dem.nc").string(), st.dem.why);
  if (reuse_sh) log.info("sh: reusing {}", (req.dir / "sh.nc").string());

  std::vector<Child> solvers = start_solvers(plan, req, o, c);
  if (run_stage(std::move(solvers), req.dir, o) == exit_interrupted || o.should_stop())
    return interrupted(req.dir, log);
  if (wait_sh && !wait_for_sh_from(req, c, o, since)) {
    if (o.should_stop()) return interrupted(req.dir, log);
    PairedPlan sh_only;
    sh_only.run_sh = true;
    log.info("sh: {} did not finish it; running here", req.sh_from.string());
    if (run_stage(start_solvers(sh_only, req, o, c), req.dir, o) == exit_interrupted || o.should_stop())
      return interrupted(req.dir, log);
  }

  PairedState after = inspect(req.dir, c);
  require_finished(after.dem, "dem.nc");
  require_finished(after.sh, "sh.nc");
  if (plan.run_compare || !after.compare.reusable() || !after.compare_newer) {
    std::vector<std::string> argv = {self_exe().string(), "compare", req.dir.string()};
    for (const auto& s : compare_overrides(c)) argv.insert(argv.end(), {"--set", s});
    if (log.verbosity == Verbosity::quiet) argv.push_back("-q");
    log.info("compare: running");
    if (run_stage({spawn("compare", argv)}, req.dir, o) == exit_interrupted) return interrupted(req.dir, log);
    after = inspect(req.dir, c);
    require_finished(after.compare, "compare.nc");
  } else {
    log.info("compare: reusing {}", (req.dir / "compare.nc").string());
  }
  if (req.closure && closure_stage(req, o, c) == exit_interrupted) return interrupted(req.dir, log);
  const bool closure_newer = req.closure && !newer_or_same(req.dir / "report.html", req.dir / "closure" / "compare.nc");
  if (!req.report) return exit_ok;
  if (closure_newer || plan.run_report || o.force || !inspect(req.dir, c).report_newer) {
    log.info("report: running");
    const double t0 = steady_seconds();
    const int rc = run_report_script("report", req.dir, log, o.stop_requested);
    if (rc == exit_interrupted) return interrupted(req.dir, log);
    Child r;
    r.label = "report";
    r.exit_code = rc;
    r.wall_seconds = steady_seconds() - t0;
    record_times(req.dir, {r});
    if (rc != 0) throw RunError(fmt::format("the report script exited with code {}", rc));
  } else {
    log.info("report: reusing {}", (req.dir / "report.html").string());
  }
  fmt::print("{}\n", (fs::absolute(req.dir) / "report.html").lexically_normal().string());
  return exit_ok;
}

}  // namespace cf::app
