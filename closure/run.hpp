#pragma once
// `chuteflow closure DIR` (docs/closure.md): the Pouliquen-Forterre law fitted to DIR/compare.nc's
// DEM basal friction, the measured K and alpha; writes DIR/closure.toml (a case fragment: `[sh]`
// friction = "pouliquen" and the five keys, the figures of merit in comments; merged over a
// case with `--with DIR/closure.toml`) and DIR/closure.nc (the samples, for the figures).
#include <filesystem>
#include <string>

#include "closure/fit.hpp"
#include "closure/measure.hpp"
#include "core/run_options.hpp"

namespace cf::closure {

struct Result {
  Measurement measured;
  FitResult fit;
  double h_stop_incline = 0;  // h_stop of the fitted law at the chute's upper inclination, m (NaN: none)
  // The samples at rest identify L only if they reach the static limit. Where the joint fit
  // puts L below min_L_diameters mean diameters (the cells at rest hold less friction than any
  // static limit: supported by the dam or the deposit, or on the flat run-out), beta is held at
  // the case's sh.pouliquen_beta and the moving samples alone are fitted (docs/closure.md); the
  // joint search ends at its first iterate there.
  bool beta_fixed = false;
  double L_joint = 0;  // L of the joint fit where it ended, m
};
inline constexpr double min_L_diameters = 0.1;

// Measure and fit (InputError for a missing or foreign compare.nc; RunError if too few samples).
Result analyse(const std::filesystem::path& compare_nc);
// The text of closure.toml.
std::string fragment_text(const Result& r, const std::filesystem::path& compare_nc);
void write_closure_nc(const std::filesystem::path& path, const Result& r);
// analyse DIR/compare.nc, write DIR/closure.toml and DIR/closure.nc; returns the result.
Result run(const std::filesystem::path& dir, const RunOptions& o);

}  // namespace cf::closure
