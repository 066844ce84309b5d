#include "dem/restitution.hpp"

#include <cmath>
#include <numbers>

namespace cf::dem {

namespace {

double release_angle(double eta) {
  const double s = std::sqrt(1.0 - eta * eta);
  return std::numbers::pi - std::atan2(2.0 * eta * s, 1.0 - 2.0 * eta * eta);
}

}  // namespace

double no_tension_restitution(double eta) {
  const double s = std::sqrt(1.0 - eta * eta);
  const double th = release_angle(eta);
  return -std::exp(-eta * th / s) * (std::cos(th) - eta / s * std::sin(th));
}

double no_tension_contact_duration(double eta, double w0) {
  const double s = std::sqrt(1.0 - eta * eta);
  const double wd = w0 * s, th = release_angle(eta);
  const double t1 = th / wd;
  // Overlap and its rate at t1 per unit approach speed; then free flight to delta = 0.
  const double decay = std::exp(-eta * th / s);
  const double delta = decay * std::sin(th) / wd;
  const double rate = decay * (std::cos(th) - eta / s * std::sin(th));  // < 0
  return t1 + delta / -rate;
}

double exact_damping_ratio(double e) {
  if (e >= 1.0) return 0.0;
  double lo = 0.0, hi = 0.999999;  // e(eta) decreases monotonically
  for (int k = 0; k < 200 && hi - lo > 1e-15; ++k) {
    const double mid = 0.5 * (lo + hi);
    (no_tension_restitution(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace cf::dem
