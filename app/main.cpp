// chuteflow: DEM and Savage-Hutter simulations of one granular avalanche on one chute, and
// their comparison. `chuteflow --help` lists the commands.
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include "app/commands.hpp"
#include "app/full_case.hpp"
#include "chuteflow_version.hpp"
#include "core/error.hpp"
#include "core/netcdf.hpp"

namespace {

std::atomic<bool> stop_requested{false};
extern "C" void on_signal(int) { stop_requested.store(true); }

}  // namespace

namespace cf::app {

RunOptions CommonArgs::run_options() const {
  RunOptions o;
  o.out_dir = out_dir;
  o.log = Log::detect(quiet ? Verbosity::quiet : verbose ? Verbosity::verbose : Verbosity::normal);
  o.resume = resume;
  o.force = force;
  o.stop_requested = &stop_requested;
  return o;
}

void prepare_out_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  if (fs::exists(dir) && !fs::is_directory(dir))
    throw InputError(fmt::format("--out {}: exists and is not a directory", dir));
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(fmt::format("--out {}: cannot create the directory: {}", dir, ec.message()));
  // Found now, not after the settling: a file can be created there.
  const fs::path probe = fs::path(dir) / fmt::format(".chuteflow-write-test-{}", ::getpid());
  if (!std::ofstream(probe))
    throw InputError(fmt::format("--out {}: cannot write in the directory: {}", dir, std::strerror(errno)));
  fs::remove(probe, ec);
}

int not_available(const char* name) {
  fmt::print(stderr, "error: 'chuteflow {}' is not available in this version\n", name);
  return exit_bad_input;
}

}  // namespace cf::app

int main(int argc, char** argv) {
  using namespace cf;
  using namespace cf::app;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  CLI::App app{
      "chuteflow: DEM and Savage-Hutter simulations of a granular avalanche on a laboratory chute "
      "with a dam, and where the depth-averaged model breaks down"};
  app.set_version_flag("--version", CHUTEFLOW_VERSION_TEXT);
  app.require_subcommand(1);
  CommonArgs args;
  CompareArgs compare_args;
  std::function<int()> action;

  // A subcommand with CASE (or the positional named `positional`; none if null), --out (unless
  // it writes nowhere or takes its directory as DIR), --set, -v, -q, whose action is `run`.
  auto add = [&](const char* name, const char* help, const char* positional, const char* positional_help,
                 std::function<int()> run, bool out = true) {
    CLI::App* sub = app.add_subcommand(name, help);
    if (positional) sub->add_option(positional, args.case_path, positional_help);
    if (out) sub->add_option("--out", args.out_dir, "output directory")->capture_default_str();
    sub->add_option("--set", args.overrides, "override a case key, e.g. --set dem.time_step=2e-5 (repeatable)")
        ->type_name("KEY=VALUE")
        ->allow_extra_args(false);
    sub->add_flag("-v,--verbose", args.verbose, "more messages");
    sub->add_flag("-q,--quiet", args.quiet, "no progress and no messages but errors and warnings");
    sub->callback([&action, run] { action = run; });
    return sub;
  };
  const char* case_help = "case file (TOML); default: the embedded case chiou40_P1_h80";
  auto with = [&](CLI::App* sub) {
    sub->add_option("--with", args.fragments,
                    "merge a case fragment (TOML sections of keys, e.g. closure.toml) over the case, before --set "
                    "(repeatable)")
        ->type_name("FILE")
        ->allow_extra_args(false);
    return sub;
  };

  with(add(
      "check", "validate a case and print what follows from it", "CASE", case_help, [&] { return run_check(args); },
      false));

  // Hidden (empty group): regenerates the key tables of docs/case-files.md (core/keys.hpp).
  std::string keys_file;
  auto* keys = app.add_subcommand("keys", "print the case-key tables, or FILE with its key blocks regenerated");
  keys->group("");
  keys->add_option("FILE", keys_file, "a Markdown file with <!-- keys SECTION --> blocks");
  keys->callback([&] { action = [&] { return run_keys(keys_file); }; });

  with(add("geometry", "write DIR/geometry.nc (profile, curvature, dam mask)", "CASE", case_help,
           [&] { return run_geometry(args); }));
  with(add("dem", "run the discrete-element simulation (DIR/dem.nc)", "CASE", case_help, [&] {
    return run_dem(args);
  }))->add_flag("--resume", args.resume, "continue from DIR/checkpoint.nc");
  with(add("sh", "run the Savage-Hutter simulation (DIR/sh.nc)", "CASE", case_help, [&] { return run_sh(args); }));

  auto* compare = add("compare",
                      "depth-average the DEM onto the SH grid and compare (DIR/compare.nc); the case is read from "
                      "the files",
                      nullptr, nullptr, [&] { return run_compare(args, compare_args); });
  compare->add_option("DIR", compare_args.dir, "run directory with dem.nc and sh.nc; compare.nc is written there");
  compare->add_option("--dem", compare_args.dem_file, "DEM output (default DIR/dem.nc)");
  compare->add_option("--sh", compare_args.sh_file, "SH output (default DIR/sh.nc)");
  compare->add_flag("--allow-running", compare_args.allow_running,
                    "accept inputs whose status is still \"running\" (a run in progress or killed)");

  add(
      "report", "write DIR/report.html and DIR/figures/ from the netCDF outputs", nullptr, nullptr,
      [&] { return run_report(args); }, false)
      ->add_option("DIR", args.out_dir, "run directory");
  auto* paired = with(add("paired", "run dem and sh on one case, then compare and report", "CASE", case_help,
                          [&] { return run_paired(args); }));
  paired->add_flag("--force", args.force, "redo finished parts");
  paired->add_flag("--closure", args.closure,
                   "also fit the closure to the DEM (chuteflow closure) and run SH with it in DIR/closure/ (sh.nc, "
                   "compare.nc); the report compares both SH runs");
  paired->add_option("--sh-from", args.sh_from,
                     "take sh.nc from this run directory (hard-linked) when it holds a finished SH run of the same "
                     "SH case, waiting for a run in progress there; else run the SH here (chuteflow sweep uses it "
                     "for runs that differ only in [dem] keys)");
  paired->add_option("--dem-from", args.dem_from,
                     "take dem.nc from this run directory when it holds a finished DEM run of the same DEM case to "
                     "an end time at least this run's (hard-linked, or its first records copied: the same "
                     "trajectory); else run the DEM here");

  std::string closure_dir;
  auto* closure = app.add_subcommand(
      "closure", "fit the Pouliquen-Forterre law, K and alpha to DIR/compare.nc's DEM (DIR/closure.toml, figures)");
  closure->add_option("DIR", closure_dir, "run directory with compare.nc");
  closure->add_flag("-v,--verbose", args.verbose, "more messages");
  closure->add_flag("-q,--quiet", args.quiet, "no messages but errors and warnings");
  closure->callback([&] { action = [&] { return run_closure(args, closure_dir); }; });

  auto* sweep = add("sweep", "paired runs over lists of case keys (DIR/summary.csv, summary.html)", "SWEEP",
                    "sweep file (TOML): a base case and parameter lists", [&] { return run_sweep(args); });
  sweep->add_flag("--force", args.force, "redo finished runs");
  sweep
      ->add_option("--emit", args.emit,
                   "slurm: write DIR/sweep.slurm (a job array, one paired run per task) instead of running")
      ->check(CLI::IsMember({"slurm"}));
  sweep
      ->add_option("--jobs", args.jobs,
                   "paired runs at once (default: the cores this process may use, divided by dem.threads)")
      ->check(CLI::Range(1, 4096));
  sweep->add_option("--sh-from", args.sh_from_dirs,
                    "a run directory whose finished SH the runs of its SH case take (paired --sh-from); "
                    "repeatable, each run taking the first that holds its SH case; the runs of one SH case run it "
                    "once in any case");
  sweep->add_option("--dem-from", args.dem_from,
                    "a run directory whose finished DEM the runs of its DEM case take, to their end time "
                    "(paired --dem-from)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // A first word that is no command: say so and list the commands (CLI11 would only say that
    // a command is required).
    if (argc > 1 && argv[1][0] != '-' && app.get_subcommands().empty()) {
      std::string names;
      for (const CLI::App* sub : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + sub->get_name();
      fmt::print(stderr, "error: unknown command '{}'; the commands are {} (chuteflow --help)\n", argv[1], names);
      return exit_bad_input;
    }
    app.exit(e);
    return exit_bad_input;
  }
  // After a netCDF file failed to close (a full disk), leave without the HDF5 exit handler.
  const auto finish = [](int code) {
    if (nc::close_failed()) nc::exit_now(code);
    return code;
  };
  try {
    if (args.verbose && args.quiet) throw InputError("-v and -q exclude each other");
    if (!args.case_path.empty() && !std::filesystem::is_regular_file(args.case_path))
      throw InputError(std::filesystem::is_directory(args.case_path)
                           ? fmt::format("{}: is a directory; expected a case file (TOML)", args.case_path)
                           : fmt::format("{}: no such file", args.case_path));
    if (!args.fragments.empty()) {
      std::vector<std::string> merged;
      for (const auto& f : args.fragments)
        for (auto& o : fragment_overrides(f)) merged.push_back(std::move(o));
      args.overrides.insert(args.overrides.begin(), merged.begin(), merged.end());
    }
    return finish(action());
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return finish(exit_bad_input);
  } catch (const RunError& e) {
    fmt::print(stderr, "error: run failed: {}\n", e.what());
    return finish(exit_run_failed);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: run failed: {}\n", e.what());
    return finish(exit_run_failed);
  }
}
