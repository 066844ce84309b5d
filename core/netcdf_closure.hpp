#pragma once
// The contract of closure.nc (docs/closure.md): the samples of the Pouliquen-Forterre fit of
// `chuteflow closure` (dimension sample) and its results as scalars; written by
// closure/run.cpp, read by the figures (scripts/chuteflow_py/closure.py).
#include <iterator>
#include <vector>

#include "core/netcdf.hpp"

namespace cf::closure_nc {

using nc::Var;

inline constexpr std::string_view dim_sample = "sample";
inline constexpr std::array<std::string_view, 3> per_sample{dim_sample}, scalar{};

// Per sample (one cell at one record of compare.nc), in the order the writer fills them.
inline constexpr Var sample_vars[] = {
    {"sample_h", NC_FLOAT, per_sample, "m", "DEM mass-equivalent depth of the sample"},
    {"sample_froude", NC_FLOAT, per_sample, "1", "DEM Froude number of the sample, paper (P10)"},
    {"sample_mu_eff", NC_FLOAT, per_sample, "1", "DEM effective basal friction of the sample"},
    {"sample_weight", NC_FLOAT, per_sample, "kg m-2", "DEM mass per area of the sample (its fit weight)"},
    {"sample_moving", NC_FLOAT, per_sample, "1", "1 for a moving sample (mu_d), 0 for one at rest (mu_s)"},
    {"sample_mu_law", NC_FLOAT, per_sample, "1", "the fitted law's friction at the sample"},
};

// Scalars, in the order the writer fills them.
inline constexpr Var scalar_vars[] = {
    {"pouliquen_delta1_deg", NC_DOUBLE, scalar, "degree", "fitted delta1 of the Pouliquen-Forterre law"},
    {"pouliquen_delta2_deg", NC_DOUBLE, scalar, "degree", "fitted delta2 of the Pouliquen-Forterre law"},
    {"pouliquen_beta", NC_DOUBLE, scalar, "1", "fitted beta of the Pouliquen-Forterre law"},
    {"pouliquen_L", NC_DOUBLE, scalar, "m", "fitted L of the Pouliquen-Forterre law"},
    {"pouliquen_gamma", NC_DOUBLE, scalar, "1", "fitted Gamma of the Pouliquen-Forterre law"},
    {"rms_law", NC_DOUBLE, scalar, "1", "mass-weighted RMS of mu_law - mu_eff over the moving samples"},
    {"mu_constant", NC_DOUBLE, scalar, "1", "best constant mu over the moving samples (mass-weighted mean)"},
    {"rms_constant", NC_DOUBLE, scalar, "1", "mass-weighted RMS of mu_constant - mu_eff over the moving samples"},
    {"loss_scale", NC_DOUBLE, scalar, "1", "scale c of the Cauchy loss of the fit"},
    {"k_extension", NC_DOUBLE, scalar, "1", "measured earth-pressure ratio where d_s u > 0 (mass-weighted median)"},
    {"k_compression", NC_DOUBLE, scalar, "1", "measured earth-pressure ratio where d_s u < 0 (mass-weighted median)"},
    {"k_active", NC_DOUBLE, scalar, "1", "Savage-Hutter K_act of the case's phi and delta"},
    {"k_passive", NC_DOUBLE, scalar, "1", "Savage-Hutter K_pass of the case's phi and delta"},
    {"alpha_mean", NC_DOUBLE, scalar, "1", "DEM shape factor, mass-weighted mean over the moving samples"},
    {"pressure_ratio_mean", NC_DOUBLE, scalar, "1",
     "DEM non-hydrostatic ratio, mass-weighted mean over the moving samples"},
    {"min_depth", NC_DOUBLE, scalar, "m", "least depth of a sample (two mean diameters)"},
    {"h_stop_incline", NC_DOUBLE, scalar, "m", "h_stop of the fitted law at the chute's upper inclination (NaN: none)"},
    {"beta_fixed", NC_DOUBLE, scalar, "1", "1 if beta was held at the case's value (the samples at rest fix no L)"},
};

inline std::vector<const Var*> all() {
  std::vector<const Var*> v;
  for (const Var& x : sample_vars) v.push_back(&x);
  for (const Var& x : scalar_vars) v.push_back(&x);
  return v;
}

}  // namespace cf::closure_nc
