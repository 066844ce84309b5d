#include "closure/fit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <unsupported/Eigen/LevenbergMarquardt>
#include <unsupported/Eigen/NumericalDiff>
#include <vector>

#include "core/error.hpp"

namespace cf::closure {

namespace {

constexpr double deg = std::numbers::pi / 180.0;

// The unknowns, unconstrained: x = (log tan d1, log(tan d2 - tan d1), log beta, log L, sqrt Gamma),
// so that every law the search visits passes the keys' ranges (d1 > 0, d2 > d1, beta, L > 0,
// Gamma >= 0).
sh::Pouliquen from_x(const Eigen::VectorXd& x, double fixed_beta) {
  sh::Pouliquen p;
  p.tan1 = std::exp(x[0]);
  p.tan2 = p.tan1 + std::exp(x[1]);
  p.beta = fixed_beta > 0 ? fixed_beta : std::exp(x[2]);
  p.L = std::exp(x[3]);
  p.gamma = x[4] * x[4];
  return p;
}

Eigen::VectorXd to_x(const Law& l) {
  const sh::Pouliquen p = to_pouliquen(l);
  Eigen::VectorXd x(5);
  x << std::log(p.tan1), std::log(p.tan2 - p.tan1), std::log(p.beta), std::log(p.L), std::sqrt(p.gamma);
  return x;
}

Law to_law(const sh::Pouliquen& p) { return {std::atan(p.tan1) / deg, std::atan(p.tan2) / deg, p.beta, p.L, p.gamma}; }

// Residuals f_i with sum f_i^2 the loss: sqrt(w) e (least squares, scale <= 0) or the Cauchy
// form sqrt(w) c sign(e) sqrt(log(1 + (e / c)^2)); a sample at rest below mu_s (e > 0) counts
// with the factor (1 - tau) / tau of one above it (the tau-expectile: mu_s is the envelope).
struct Residuals : Eigen::DenseFunctor<double> {
  std::span<const Sample> samples;
  std::vector<double> root_w;
  double scale, below, fixed_beta;  // below = sqrt((1 - tau) / tau)
  Residuals(std::span<const Sample> s, std::vector<double> rw, double c, double tau, double beta)
      : DenseFunctor<double>(5, static_cast<int>(s.size())),
        samples(s),
        root_w(std::move(rw)),
        scale(c),
        below(std::sqrt((1.0 - tau) / tau)),
        fixed_beta(beta) {}
  int operator()(const InputType& x, ValueType& f) const {
    const sh::Pouliquen p = from_x(x, fixed_beta);
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const double e = law_mu(p, samples[i]) - samples[i].mu;
      const double r = scale > 0 ? std::copysign(scale * std::sqrt(std::log1p((e / scale) * (e / scale))), e) : e;
      f[static_cast<Eigen::Index>(i)] = root_w[i] * r * (!samples[i].moving && e > 0 ? below : 1.0);
    }
    return 0;
  }
};

// The Jacobian by central differences (Eigen's NumericalDiff). Eigen takes it at each accepted
// iterate, so that one with L below `min_L` ends the search there (FitOptions::stop_below_L).
struct Jacobian : Eigen::NumericalDiff<Residuals, Eigen::Central> {
  double min_L = 0;
  Jacobian(const Residuals& f, double stop_below_L)
      : Eigen::NumericalDiff<Residuals, Eigen::Central>(f), min_L(stop_below_L) {}
  int df(const InputType& x, JacobianType& J) const {
    if (from_x(x, fixed_beta).L < min_L) return -1;  // Eigen: LevenbergMarquardtSpace::UserAsked
    return Eigen::NumericalDiff<Residuals, Eigen::Central>::df(x, J);
  }
};

struct Moments {
  double rms_law = 0, mean = 0, rms_const = 0;
};
Moments moving_moments(std::span<const Sample> samples, const sh::Pouliquen& p) {
  double w = 0, wmu = 0, we2 = 0;
  for (const Sample& s : samples)
    if (s.moving) {
      const double e = law_mu(p, s) - s.mu;
      w += s.weight;
      wmu += s.weight * s.mu;
      we2 += s.weight * e * e;
    }
  Moments m;
  m.mean = wmu / w;
  m.rms_law = std::sqrt(we2 / w);
  double wd2 = 0;
  for (const Sample& s : samples)
    if (s.moving) wd2 += s.weight * (s.mu - m.mean) * (s.mu - m.mean);
  m.rms_const = std::sqrt(wd2 / w);
  return m;
}

}  // namespace

sh::Pouliquen to_pouliquen(const Law& l) {
  sh::Pouliquen p;
  p.tan1 = std::tan(l.delta1_deg * deg);
  p.tan2 = std::tan(l.delta2_deg * deg);
  p.beta = l.beta;
  p.L = l.L;
  p.gamma = l.gamma;
  return p;
}

double law_mu(const sh::Pouliquen& p, const Sample& s) {
  if (!s.moving) return p.static_limit(s.h);
  // mu_d with Fr given (sh::Pouliquen::dynamic takes the speed): docs/physics.md §6.
  return p.tan1 + (p.tan2 - p.tan1) / (p.beta * s.h / (p.L * (s.froude + p.gamma)) + 1.0);
}

double weighted_quantile(std::span<const double> values, std::span<const double> weights, double q) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
  double acc = 0;
  for (std::size_t i : order) {
    acc += weights[i];
    if (acc >= q * total) return values[i];
  }
  return order.empty() ? std::nan("") : values[order.back()];
}

Law starting_law(std::span<const Sample> samples, double mean_diameter) {
  std::vector<double> mu, w;
  for (const Sample& s : samples) {
    mu.push_back(s.mu);
    w.push_back(s.weight);
  }
  const double t1 = std::max(weighted_quantile(mu, w, 0.1), 0.05);
  const double t2 = std::max(weighted_quantile(mu, w, 0.9), t1 + 0.05);
  return {std::atan(t1) / deg, std::atan(t2) / deg, 0.136, 0.65 * mean_diameter, 0.77};
}

FitResult fit_law(std::span<const Sample> samples, const Law& start, const FitOptions& o) {
  FitResult r;
  for (const Sample& s : samples) (s.moving ? r.moving : r.resting) += 1;
  if (r.moving < 10 || (r.resting < 1 && !(o.fixed_beta > 0)))
    throw RunError(
        fmt::format("closure: {} moving and {} resting samples; the fit needs at least 10 moving and 1 at "
                    "rest (h above two mean diameters)",
                    r.moving, r.resting));
  // Weights normalised to a mean of 1 (the loss's scale does not depend on the units of mass).
  double total = 0;
  for (const Sample& s : samples) total += s.weight;
  std::vector<double> root_w;
  root_w.reserve(samples.size());
  for (const Sample& s : samples) root_w.push_back(std::sqrt(s.weight * static_cast<double>(samples.size()) / total));

  Eigen::VectorXd x = to_x(start);
  auto minimise = [&](double scale) {
    Residuals f(samples, root_w, scale, o.rest_expectile, o.fixed_beta);
    Jacobian df(f, o.stop_below_L);
    Eigen::LevenbergMarquardt<Jacobian> lm(df);
    lm.setMaxfev(o.max_evaluations);
    lm.setXtol(1e-12);
    lm.setFtol(1e-14);
    const auto status = lm.minimize(x);
    r.evaluations += static_cast<int>(lm.nfev());
    r.converged = status != Eigen::LevenbergMarquardtSpace::TooManyFunctionEvaluation &&
                  status != Eigen::LevenbergMarquardtSpace::ImproperInputParameters &&
                  status != Eigen::LevenbergMarquardtSpace::UserAsked;
  };
  minimise(0.0);
  // The Cauchy scale from the least-squares residuals: 1.4826 x the weighted median |e|.
  {
    const sh::Pouliquen p = from_x(x, o.fixed_beta);
    std::vector<double> e, w;
    for (const Sample& s : samples)
      if (s.moving) {
        e.push_back(std::abs(law_mu(p, s) - s.mu));
        w.push_back(s.weight);
      }
    r.scale = std::max(1.4826 * weighted_quantile(e, w, 0.5), o.min_scale);
  }
  minimise(r.scale);
  const sh::Pouliquen p = from_x(x, o.fixed_beta);
  r.law = to_law(p);
  const Moments m = moving_moments(samples, p);
  r.rms_law = m.rms_law;
  r.mu_constant = m.mean;
  r.rms_constant = m.rms_const;
  return r;
}

}  // namespace cf::closure
