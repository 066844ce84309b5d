#pragma once
// What the grains say about the depth-averaged model's closure, read from compare.nc
// (docs/closure.md; fields docs/physics.md §4): the basal friction samples for the
// Pouliquen-Forterre fit, the earth-pressure ratio K in extension and compression and the
// shape factor alpha.
//
// K by the depth-integrated momentum balance along s (docs/physics.md §6, "The closure learnt
// from the grains"; §3 with alpha):
//   d_s P = m g sin(zeta) + tau_s - d_t(m u) - d_s(alpha m u^2) - d_y(m u v),
// m = rho_s nu_b h the mass per area, tau_s = -mu_eff sigma_nn u / |U| the basal shear on the
// grains, sigma_nn = Pi m (g cos zeta + kappa u^2) the basal normal stress. P = int sigma_ss dn
// is integrated along s from the dry cell upstream of each moving run (P = 0 there), and
// K = P / (sigma_nn h / 2), the normal stress along s over the one along n, depth-integrated
// (a hydrostatic column carries int sigma_nn dn = sigma_nn h / 2). Extension where d_s u > 0,
// compression where d_s u < 0; Savage-Hutter's K_act and K_pass of the case's phi, delta are
// the comparison.
#include <filesystem>
#include <vector>

#include "closure/fit.hpp"
#include "core/case.hpp"

namespace cf::closure {

struct Selection {
  double min_depth = 0;   // h of a sample, m (2 mean diameters)
  double min_speed = 0;   // a moving sample (compare.min_speed), m/s
  double rest_speed = 0;  // a sample at rest (output.rest_speed), m/s
};

// A weighted distribution: median and quartiles (mass weights), its sample count.
struct Spread {
  double median = 0, q25 = 0, q75 = 0, mean = 0;
  long count = 0;
};
Spread spread(std::span<const double> values, std::span<const double> weights);

struct Measurement {
  std::vector<Sample> samples;  // moving and at rest, h >= min_depth, t > 0, not on the dam
  Spread k_extension, k_compression, alpha, pressure_ratio;
  double k_active = 0, k_passive = 0;  // Savage-Hutter's, of the case's phi and delta
  double phi_deg = 0, delta_deg = 0, mean_diameter = 0;
  Selection selection;
  long records = 0;
  Case kase;  // the case stored in compare.nc
};

// Reads `compare_nc`; InputError naming the file if it is missing or lacks a variable.
Measurement measure(const std::filesystem::path& compare_nc);

}  // namespace cf::closure
