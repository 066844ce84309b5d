// The sweep's run loop: paired children, as many at once as the cores allow.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <thread>

#include "app/child.hpp"
#include "app/commands.hpp"
#include "app/full_case.hpp"
#include "app/paired.hpp"
#include "app/report_tool.hpp"
#include "app/run_lock.hpp"
#include "app/stamp.hpp"
#include "app/summary.hpp"
#include "app/sweep.hpp"
#include "core/error.hpp"
#include "core/netcdf.hpp"

namespace cf::app {

namespace fs = std::filesystem;

namespace {

long requested_dem_threads(const Sweep& s, const std::vector<std::string>& cli) {
  long n = 0;
  auto scan = [&](const std::string& o) {
    if (o.rfind("dem.threads=", 0) == 0) n = std::atol(o.c_str() + 12);
  };
  for (const auto& r : s.runs)
    for (const auto& o : r.overrides) scan(o);
  for (const auto& o : cli) scan(o);
  return n;
}

// Runs that differ only in keys the settling does not read (the dam, the SH, the output: a sweep
// over dam.height) settle the same cap. A run about to start without a settled.nc gets a
// finished sibling's (hard-linked, else copied); its DEM reuses it only if the settled key
// stored in it is its own (dem/run.cpp), and settles anew otherwise, writing its own file.
void share_settled_cap(const Sweep& s, const fs::path& dir, const fs::path& run_dir) {
  if (fs::exists(run_dir / "settled.nc")) return;
  for (const auto& other : s.runs) {
    const fs::path cap = dir / other.name / "settled.nc";
    if (dir / other.name == run_dir || !fs::is_regular_file(cap)) continue;
    if (link_or_copy(cap, run_dir / "settled.nc")) return;
  }
}

// The lines of a log tail joined with " / ", without the indentation.
std::string one_line(const std::string& tail) {
  std::string out, line;
  std::istringstream is(tail);
  while (std::getline(is, line)) {
    const auto b = line.find_first_not_of(' ');
    if (b == std::string::npos) continue;
    if (!out.empty()) out += " / ";
    out += line.substr(b);
  }
  return out.empty() ? "see paired.log" : out;
}

struct Progress {
  const Log& log;
  std::size_t total, skipped;
  double t0 = steady_seconds();
  std::string last_counts;
  double last_print = -1e9;
  void draw(std::size_t done, std::size_t failed, std::size_t running, bool final) {
    if (log.verbosity == Verbosity::quiet) return;
    const double el = steady_seconds() - t0;
    const std::size_t ran = done + failed - skipped, left = total - done - failed;
    std::string eta;
    if (ran > 0 && left > 0)
      eta = ", ETA " + format_duration(el / static_cast<double>(ran) * static_cast<double>(left));
    const std::string counts =
        fmt::format("{}/{} runs finished ({} reused), {} failed, {} running", done, total, skipped, failed, running);
    const std::string line = fmt::format("sweep: {}, {}{}", counts, format_duration(el), eta);
    if (log.terminal) {
      std::fprintf(stderr, "\r\033[K%s%s", line.c_str(), final ? "\n" : "");
    } else if (counts != last_counts || final || el - last_print >= 60.0) {  // a log file: changes, once a minute
      std::fprintf(stderr, "%s\n", line.c_str());
      last_print = el;
    }
    last_counts = counts;
  }
};

// DIR/sweep_runs.toml: each run's status so far (done, running, failed, not run).
void write_manifest(const Sweep& s, const fs::path& dir, const std::vector<RunRecord>& rec) {
  nc::write_text_atomic(dir / "sweep_runs.toml", sweep_manifest(s.source.string(), s.mode, s.keys, rec));
}

void write_summary(const Sweep& s, const fs::path& dir, std::vector<RunRecord>& rec) {
  for (auto& r : rec) r.metrics = run_metrics(dir / r.name);
  nc::write_text_atomic(dir / "summary.csv", summary_csv(s.keys, rec));
  write_manifest(s, dir, rec);
}

}  // namespace

std::vector<long> shared_sh_runs(const std::vector<Case>& cases) {
  const StampRule rule = stamp_rule(Output::sh);
  std::vector<TomlValue> stamps;
  for (const Case& c : cases) stamps.push_back(parse_stamp(c.resolved_text()));
  std::vector<long> from(cases.size(), -1);
  for (std::size_t i = 0; i < cases.size(); ++i)
    for (std::size_t j = 0; j < i && from[i] < 0; ++j)
      if (from[j] < 0 && stamp_matches(stamps[j], stamps[i], cases[i].raw, rule)) from[i] = static_cast<long>(j);
  return from;
}

std::vector<std::string> paired_argv(const Sweep& s, const SweepRun& run, const fs::path& dir,
                                     const std::vector<std::string>& cli, int dem_threads, bool force,
                                     const fs::path& sh_from, const fs::path& dem_from) {
  std::vector<std::string> a = {self_exe().string(), "paired"};
  if (!s.base.empty()) a.push_back(s.base.string());
  a.insert(a.end(), {"--out", dir.string(), "-q"});
  // The run's share of the cores: the DEM's threads, and as many for the comparison after it.
  a.insert(a.end(), {"--set", fmt::format("dem.threads={}", dem_threads), "--set", "sh.threads=1", "--set",
                     fmt::format("compare.threads={}", dem_threads)});
  for (const auto& o : run.overrides) a.insert(a.end(), {"--set", o});
  for (const auto& o : cli) a.insert(a.end(), {"--set", o});
  if (force) a.push_back("--force");
  if (!sh_from.empty()) a.insert(a.end(), {"--sh-from", sh_from.string()});
  if (!dem_from.empty()) a.insert(a.end(), {"--dem-from", dem_from.string()});
  return a;
}

int sweep_run(const Sweep& s, const fs::path& dir, const std::vector<std::string>& cli, const RunOptions& o, int jobs,
              const std::vector<fs::path>& sh_sources, const fs::path& dem_source) {
  validate_sweep(s, cli);
  std::error_code ec;
  for (const fs::path& src : sh_sources)
    if (!fs::is_directory(src, ec)) throw InputError(fmt::format("--sh-from {}: no such run directory", src.string()));
  if (!dem_source.empty() && !fs::is_directory(dem_source, ec))
    throw InputError(fmt::format("--dem-from {}: no such run directory", dem_source.string()));
  ensure_run_dir(dir);
  const Log& log = o.log;
  std::vector<RunRecord> rec;
  std::vector<std::size_t> todo;
  std::vector<Case> cases;  // per run
  for (std::size_t i = 0; i < s.runs.size(); ++i) {
    const auto& run = s.runs[i];
    std::vector<std::string> ov = run.overrides;
    ov.insert(ov.end(), cli.begin(), cli.end());
    const FullCase fc = load_case(s.base.string(), ov);
    cases.push_back(fc.base);
    const bool finished = !o.force && paired_complete(dir / run.name, fc.base, true);
    rec.push_back({run.name, run.values, finished ? "done" : "not run", "", {}});
    if (!finished) todo.push_back(i);
  }
  write_manifest(s, dir, rec);
  const std::vector<long> sh_from = shared_sh_runs(cases);
  const SweepSlots sl = sweep_slots(usable_cores(), todo.size(), requested_dem_threads(s, cli), jobs);
  log.info("sweep: {} runs ({} to do), {} at once with {} DEM thread{} each; output in {}", s.runs.size(), todo.size(),
           sl.jobs, sl.dem_threads, sl.dem_threads == 1 ? "" : "s", dir.string());
  Progress pr{log, s.runs.size(), s.runs.size() - todo.size(), steady_seconds(), {}, -1e9};
  std::vector<Child> running;
  std::size_t next = 0, done = s.runs.size() - todo.size(), failed = 0;
  bool stopped = false;
  // Once stopped, the runs not yet started stay so: wait only for those running.
  const auto more_to_start = [&] { return !stopped && next < todo.size(); };
  while (more_to_start() || !running.empty()) {
    if (o.should_stop() && !stopped) {
      stopped = true;
      terminate_children(running);
    }
    while (more_to_start() && static_cast<int>(running.size()) < sl.jobs) {
      const std::size_t i = todo[next];
      const SweepRun& run = s.runs[i];
      // Its SH: the first run of its SH case's, or the first --sh-from that holds that case's SH.
      fs::path shared;
      if (sh_from[i] >= 0) {
        shared = dir / s.runs[static_cast<std::size_t>(sh_from[i])].name;
      } else {
        const auto held = std::find_if(sh_sources.begin(), sh_sources.end(),
                                       [&](const fs::path& src) { return sh_held_in(src, cases[i]); });
        if (held != sh_sources.end()) shared = *held;
      }
      // A run that takes its SH from one just started waits until that one holds its directory's
      // lock, so that it waits for that SH instead of running its own (paired --sh-from).
      const bool source_starting = sh_from[i] >= 0 && !fs::exists(shared / lock_name) &&
                                   std::any_of(running.begin(), running.end(), [&](const Child& c) {
                                     return c.label == s.runs[static_cast<std::size_t>(sh_from[i])].name;
                                   });
      if (source_starting) break;
      ++next;
      const fs::path rd = dir / run.name;
      fs::create_directories(rd);
      share_settled_cap(s, dir, rd);
      running.push_back(spawn(run.name, paired_argv(s, run, rd, cli, sl.dem_threads, o.force, shared, dem_source),
                              rd / "paired.log"));
      rec[i].status = "running";
      write_manifest(s, dir, rec);
    }
    poll_children(running);
    for (auto it = running.begin(); it != running.end();) {
      if (!it->done) {
        ++it;
        continue;
      }
      auto r = std::find_if(rec.begin(), rec.end(), [&](const RunRecord& x) { return x.name == it->label; });
      if (it->exit_code == 0) {
        r->status = "done", r->error.clear(), ++done;
      } else if (stopped || it->exit_code == exit_interrupted) {
        r->status = "not run", r->error = "interrupted";
      } else {
        r->status = "failed", ++failed;
        r->error = fmt::format("exit {}: {}", it->exit_code, one_line(log_tail(it->log, 3)));
        log.warn("sweep: run {} failed (exit {}); log: {}", it->label, it->exit_code, it->log.string());
      }
      it = running.erase(it);
      write_manifest(s, dir, rec);
    }
    pr.draw(done, failed, running.size(), false);
    if (!running.empty() || more_to_start()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  pr.draw(done, failed, 0, true);
  write_summary(s, dir, rec);
  if (stopped) {
    log.warn("interrupted: finished runs are kept; run the same command again to do the rest");
    return exit_interrupted;
  }
  const int rc = run_report_script("summary", dir, log, o.stop_requested);
  if (rc == exit_interrupted) return rc;
  if (rc != 0) log.warn("the summary page could not be drawn (exit {}); summary.csv is complete", rc);
  fmt::print("{}\n", (fs::absolute(dir) / "summary.html").lexically_normal().string());
  return failed > 0 ? exit_run_failed : exit_ok;
}

}  // namespace cf::app
