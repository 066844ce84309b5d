#include "closure/fit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <unsupported/Eigen/LevenbergMarquardt>
#include <utility>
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
// The Jacobian is analytic (df): one pass over the samples where central differences take ten.
struct Residuals : Eigen::DenseFunctor<double> {
  std::span<const Sample> samples;
  std::vector<double> root_w;
  double scale, below, fixed_beta, min_L;  // below = sqrt((1 - tau) / tau)
  Residuals(std::span<const Sample> s, std::vector<double> rw, double c, const FitOptions& o)
      : DenseFunctor<double>(5, static_cast<int>(s.size())),
        samples(s),
        root_w(std::move(rw)),
        scale(c),
        below(std::sqrt((1.0 - o.rest_expectile) / o.rest_expectile)),
        fixed_beta(o.fixed_beta),
        min_L(o.stop_below_L) {}
  // rho(e) of the loss and its derivative d rho / d e (1 at e = 0 in both forms).
  std::pair<double, double> rho(double e) const {
    if (!(scale > 0)) return {e, 1.0};
    const double z2 = (e / scale) * (e / scale), l = std::log1p(z2), root = std::sqrt(l);
    if (root == 0) return {e, 1.0};
    return {std::copysign(scale * root, e), std::abs(e) / (scale * root * (1.0 + z2))};
  }
  double weight(std::size_t i, double e) const { return root_w[i] * (!samples[i].moving && e > 0 ? below : 1.0); }
  int operator()(const InputType& x, ValueType& f) const {
    const sh::Pouliquen p = from_x(x, fixed_beta);
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const double e = law_mu(p, samples[i]) - samples[i].mu;
      f[static_cast<Eigen::Index>(i)] = weight(i, e) * rho(e).first;
    }
    return 0;
  }
  // d f_i / d x_k through mu_law (docs/closure.md): with D = tan d2 - tan d1,
  // mu_d = tan d1 + D / (q + 1), q = beta h / (L (Fr + Gamma)); mu_s = tan d1 + D / (1 + h / L).
  // Eigen evaluates it at each accepted iterate: one with L below min_L ends the search there
  // (FitOptions::stop_below_L).
  int df(const InputType& x, JacobianType& J) const {
    const sh::Pouliquen p = from_x(x, fixed_beta);
    if (p.L < min_L) return -1;
    const double D = p.tan2 - p.tan1, beta_free = fixed_beta > 0 ? 0.0 : 1.0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const Sample& s = samples[i];
      const auto row = static_cast<Eigen::Index>(i);
      const double e = law_mu(p, s) - s.mu, g = weight(i, e) * rho(e).second;
      double d[5] = {p.tan1, 0, 0, 0, 0};
      if (s.moving) {
        const double q = p.beta * s.h / (p.L * (s.froude + p.gamma)), dq = -D / ((q + 1.0) * (q + 1.0));
        d[1] = D / (q + 1.0);
        d[2] = beta_free * dq * q;
        d[3] = -dq * q;
        d[4] = -dq * q * 2.0 * x[4] / (s.froude + p.gamma);
      } else {
        const double r = s.h / p.L;
        d[1] = D / (1.0 + r);
        d[3] = D * r / ((1.0 + r) * (1.0 + r));
      }
      for (Eigen::Index k = 0; k < 5; ++k) J(row, k) = g * d[k];
    }
    return 0;
  }
};

// sqrt of the weights normalised to a mean of 1 (the loss's scale does not depend on the units
// of mass).
std::vector<double> root_weights(std::span<const Sample> samples) {
  double total = 0;
  for (const Sample& s : samples) total += s.weight;
  std::vector<double> root_w;
  root_w.reserve(samples.size());
  for (const Sample& s : samples) root_w.push_back(std::sqrt(s.weight * static_cast<double>(samples.size()) / total));
  return root_w;
}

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

void loss_residuals(std::span<const Sample> samples, std::span<const double, 5> x, double scale, const FitOptions& o,
                    std::vector<double>& f, std::vector<double>& J) {
  const Residuals r(samples, root_weights(samples), scale, o);
  const Eigen::VectorXd at = Eigen::Map<const Eigen::VectorXd>(x.data(), 5);
  Eigen::VectorXd fv(r.values());
  Eigen::MatrixXd Jm(r.values(), 5);
  r(at, fv);
  if (r.df(at, Jm) < 0) throw RunError("closure: L below FitOptions::stop_below_L");
  f.assign(fv.data(), fv.data() + fv.size());
  J.resize(f.size() * 5);
  for (std::size_t i = 0; i < f.size(); ++i)
    for (std::size_t k = 0; k < 5; ++k) J[i * 5 + k] = Jm(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k));
}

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
  const std::vector<double> root_w = root_weights(samples);
  Eigen::VectorXd x = to_x(start);
  auto minimise = [&](double scale) {
    Residuals f(samples, root_w, scale, o);
    Eigen::LevenbergMarquardt<Residuals> lm(f);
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
