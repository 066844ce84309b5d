#pragma once
// The Pouliquen-Forterre law fitted to basal friction samples (docs/closure.md; the law in
// docs/physics.md §6, savage_hutter/friction_pouliquen.hpp). Samples of a moving layer carry
// mu_d(h, Fr) = tan d1 + (tan d2 - tan d1) / (beta h / (L (Fr + Gamma)) + 1), which depends on
// beta and L only through beta / L; samples of a layer at rest carry mu_s(h) = tan d1 + (tan d2
// - tan d1) / (1 + h / L), which fixes L. A layer at rest mobilises at most mu_s: its basal
// friction lies below the static limit (held by the dam or the deposit downstream), so mu_s
// is fitted as the upper envelope of the samples at rest, their tau-expectile (Newey & Powell
// 1987): a sample below mu_s weighs (1 - tau) / tau of one above. Eigen's Levenberg-Marquardt
// minimises the mass-weighted Cauchy loss sum w c^2 log(1 + (e / c)^2) of the residuals
// e = mu_law - mu, robust to the dilute cells' outliers; c is 1.4826 times the weighted median
// absolute residual of the moving samples after a least-squares pass (at least min_scale).
#include <span>

#include "savage_hutter/friction_pouliquen.hpp"

namespace cf::closure {

// One cell at one record.
struct Sample {
  double h = 0;        // mass-equivalent depth, m
  double froude = 0;   // |U| / sqrt(g cos zeta h), paper (P10)
  double mu = 0;       // DEM basal |tau| / sigma_nn
  double weight = 0;   // mass per area, kg/m2
  bool moving = true;  // false: at rest, the static branch mu_s(h)
};

// The law's five parameters as the case keys take them (sh.pouliquen_*).
struct Law {
  double delta1_deg = 0, delta2_deg = 0, beta = 0, L = 0, gamma = 0;
};
sh::Pouliquen to_pouliquen(const Law& l);
double law_mu(const sh::Pouliquen& p, const Sample& s);  // mu_d or mu_s by s.moving

struct FitOptions {
  double min_scale = 0.005;      // lower bound of the Cauchy scale c (exact data: residuals 0)
  double rest_expectile = 0.95;  // tau of the static branch's envelope
  double fixed_beta = 0;         // > 0: beta held at this value (the static branch not identified)
  double stop_below_L = 0;       // m: the search ends at its first iterate with L below this
  int max_evaluations = 4000;
};

struct FitResult {
  Law law;
  double scale = 0;         // the Cauchy scale c used
  double rms_law = 0;       // mass-weighted RMS of mu_law - mu over the moving samples
  double mu_constant = 0;   // best constant mu over the moving samples (mass-weighted mean)
  double rms_constant = 0;  // its mass-weighted RMS
  long moving = 0, resting = 0;
  int evaluations = 0;
  bool converged = false;
};

// Fit from `start`; throws RunError if there are fewer than ten moving samples or, beta free,
// none at rest.
FitResult fit_law(std::span<const Sample> samples, const Law& start, const FitOptions& o = {});

// A start from the data: tan d1, tan d2 from low and high weighted quantiles of mu, beta and
// Gamma of glass beads (Forterre & Pouliquen 2003), L from the mean diameter d (0.65 d).
Law starting_law(std::span<const Sample> samples, double mean_diameter);

// The mass-weighted q-quantile of the values (weights w), q in [0, 1].
double weighted_quantile(std::span<const double> values, std::span<const double> weights, double q);

}  // namespace cf::closure
