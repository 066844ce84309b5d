// chuteflow: DEM and Savage-Hutter simulations of one granular avalanche on one chute, and
// their comparison. `chuteflow --help` lists the commands.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <functional>

#include "app/commands.hpp"
#include "chuteflow_version.hpp"
#include "core/error.hpp"

namespace {

std::atomic<bool> stop_requested{false};
extern "C" void on_signal(int) { stop_requested.store(true); }

}  // namespace

namespace cf::app {

RunOptions CommonArgs::run_options() const {
  RunOptions o;
  o.out_dir = out_dir;
  o.log = Log::detect(quiet ? Verbosity::quiet : verbose ? Verbosity::verbose : Verbosity::normal);
  o.stop_requested = &stop_requested;
  return o;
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
  app.set_version_flag("--version", fmt::format("chuteflow {} (git {})", CHUTEFLOW_VERSION, CHUTEFLOW_GIT_REVISION));
  app.require_subcommand(1);
  CommonArgs args;
  std::function<int()> action;

  auto common = [&](CLI::App* sub, bool with_case = true) {
    if (with_case)
      sub->add_option("CASE", args.case_path, "case file (TOML); default: the embedded case chiou40_P1_h80")
          ->check(CLI::ExistingFile);
    sub->add_option("--out", args.out_dir, "output directory")->capture_default_str();
    sub->add_option("--set", args.overrides, "override a case key, e.g. --set dem.time_step=2e-5 (repeatable)")
        ->type_name("KEY=VALUE");
    sub->add_flag("-v,--verbose", args.verbose, "more messages");
    sub->add_flag("-q,--quiet", args.quiet, "no progress and no messages but errors");
  };

  auto* check = app.add_subcommand("check", "validate a case and print what follows from it");
  common(check);
  check->callback([&] { action = [&] { return run_check(args); }; });

  auto* geometry = app.add_subcommand("geometry", "write DIR/geometry.nc (profile, curvature, dam mask)");
  common(geometry);
  geometry->callback([&] { action = [&] { return run_geometry(args); }; });

  struct Reserved {
    const char* name;
    const char* help;
  };
  for (const Reserved r : {Reserved{"dem", "run the discrete-element simulation (DIR/dem.nc)"},
                           Reserved{"sh", "run the Savage-Hutter simulation (DIR/sh.nc)"},
                           Reserved{"compare", "depth-average the DEM onto the SH grid and compare (DIR/compare.nc)"},
                           Reserved{"report", "write DIR/report.html from the netCDF outputs"},
                           Reserved{"paired", "run dem and sh on one case, compare, report"},
                           Reserved{"sweep", "paired runs over lists of case keys"}}) {
    auto* sub = app.add_subcommand(r.name, std::string(r.help) + " (not available in this version)");
    common(sub);
    const std::string name = r.name;
    sub->callback([&, name] {
      action = [name] {
        fmt::print(stderr, "error: 'chuteflow {}' is not available in this version\n", name);
        return exit_bad_input;
      };
    });
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return exit_bad_input;
  }
  try {
    if (args.verbose && args.quiet) throw InputError("-v and -q exclude each other");
    return action();
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_bad_input;
  } catch (const RunError& e) {
    fmt::print(stderr, "error: run failed: {}\n", e.what());
    return exit_run_failed;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: run failed: {}\n", e.what());
    return exit_run_failed;
  }
}
