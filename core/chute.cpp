#include "core/chute.hpp"

#include <algorithm>
#include <limits>

#include "core/error.hpp"

namespace cf {

Chute::Chute(const ChuteParams& chute, const DamParams& dam, const CapParams& cap)
    : shape_(chute.shape),
      zeta0_(deg_to_rad(chute.inclination_deg)),
      l1_(chute.upper_length),
      l2_(chute.shape == ChuteShape::plane ? 0.0 : chute.transition_length),
      l3_(chute.shape == ChuteShape::plane ? 0.0 : chute.runout_length),
      width_(chute.width),
      side_walls_(chute.side_walls),
      dam_(dam),
      cap_(cap) {
  cos0_ = std::cos(zeta0_);
  sin0_ = std::sin(zeta0_);
  radius_ = (l2_ > 0.0 && zeta0_ > 0.0) ? l2_ / zeta0_ : std::numeric_limits<double>::infinity();
  X1_ = l1_ * std::cos(zeta0_);
  Z1_ = -l1_ * std::sin(zeta0_);
  if (std::isfinite(radius_)) {
    X2_ = X1_ + radius_ * std::sin(zeta0_);
    Z2_ = Z1_ - radius_ * (1.0 - std::cos(zeta0_));
    CX_ = X1_ + radius_ * std::sin(zeta0_);
    CZ_ = Z1_ + radius_ * std::cos(zeta0_);
  } else {  // no arc: a kink (zeta0 = 0 or l2 = 0)
    X2_ = X1_;
    Z2_ = Z1_;
    CX_ = X1_;
    CZ_ = Z1_;
  }
}

double Chute::zeta(double s) const {
  if (shape_ == ChuteShape::plane || s <= l1_) return zeta0_;
  if (s < l1_ + l2_) return zeta0_ - (s - l1_) / radius_;
  return 0.0;
}

double Chute::kappa(double s) const {
  if (shape_ == ChuteShape::plane) return 0.0;
  if (s > l1_ && s < l1_ + l2_) return 1.0 / radius_;
  return 0.0;
}

std::array<double, 2> Chute::surface(double s) const {
  if (shape_ == ChuteShape::plane || s <= l1_) return {s * cos0_, -s * sin0_};
  if (s < l1_ + l2_) {
    const double z = zeta(s);
    return {X1_ + radius_ * (std::sin(zeta0_) - std::sin(z)), Z1_ - radius_ * (std::cos(z) - std::cos(zeta0_))};
  }
  return {X2_ + (s - l1_ - l2_), Z2_};
}

Vec3 Chute::normal(double s) const {
  if (shape_ == ChuteShape::plane || s <= l1_) return {sin0_, 0.0, cos0_};
  if (s >= l1_ + l2_) return {0.0, 0.0, 1.0};  // the run-out, zeta = 0
  const double z = zeta(s);
  return {std::sin(z), 0.0, std::cos(z)};
}

Vec3 Chute::tangent(double s) const {
  if (shape_ == ChuteShape::plane || s <= l1_) return {cos0_, 0.0, -sin0_};
  if (s >= l1_ + l2_) return {1.0, 0.0, 0.0};
  const double z = zeta(s);
  return {std::cos(z), 0.0, -std::sin(z)};
}

Vec3 Chute::to_lab(const ChutePoint& p) const {
  const auto P = surface(p.s);
  const Vec3 N = normal(p.s);
  return {P[0] + p.n * N[0], p.y, P[1] + p.n * N[2]};
}

ChutePoint Chute::to_chute(const Vec3& x) const {
  const double X = x[0], Z = x[2];
  const double c0 = cos0_, s0 = sin0_;
  // Upstream of the normal line through the start of the arc: the inclined plane.
  if (shape_ == ChuteShape::plane || (X - X1_) * c0 - (Z - Z1_) * s0 <= 0.0) {
    return {X * c0 - Z * s0, x[1], X * s0 + Z * c0};
  }
  // Downstream of the normal line through the end of the arc: the run-out.
  if (X >= X2_) return {l1_ + l2_ + (X - X2_), x[1], Z - Z2_};
  // The arc: polar coordinates about the centre of curvature.
  const double dX = X - CX_, dZ = Z - CZ_;
  const double r = std::hypot(dX, dZ);
  const double z = std::atan2(-dX, -dZ);
  return {l1_ + (zeta0_ - z) * radius_, x[1], radius_ - r};
}

Vec3 Chute::vector_to_chute(double s, const Vec3& v) const {
  const Vec3 t = tangent(s), N = normal(s);
  return {v[0] * t[0] + v[2] * t[2], v[1], v[0] * N[0] + v[2] * N[2]};
}

Vec3 Chute::vector_to_lab(double s, const Vec3& v) const {
  const Vec3 t = tangent(s), N = normal(s);
  return {v[0] * t[0] + v[2] * N[0], v[1], v[0] * t[2] + v[2] * N[2]};
}

WallDistance Chute::surface_distance(const Vec3& x) const {
  const ChutePoint p = to_chute(x);
  return {p.n, normal(p.s)};
}

WallDistance Chute::side_wall_distance(const Vec3& x) const {
  const double half = 0.5 * width_;
  if (x[1] >= 0.0) return {half - x[1], {0.0, -1.0, 0.0}};
  return {half + x[1], {0.0, 1.0, 0.0}};
}

ChuteBox Chute::dam_box() const {
  return {dam_.position, dam_.position + dam_.thickness, -0.5 * dam_.width, 0.5 * dam_.width, 0.0, dam_.height};
}

BoxDistance box_distance(const ChuteBox& b, const Vec3& p) {
  const double lo[3] = {b.s_min, b.y_min, b.n_min};
  const double hi[3] = {b.s_max, b.y_max, b.n_max};
  Vec3 d{};
  bool inside = true;
  for (int k = 0; k < 3; ++k) {
    if (p[k] < lo[k]) {
      d[k] = p[k] - lo[k];
      inside = false;
    } else if (p[k] > hi[k]) {
      d[k] = p[k] - hi[k];
      inside = false;
    }
  }
  if (!inside) {
    const double dist = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    return {dist, {d[0] / dist, d[1] / dist, d[2] / dist}};
  }
  // Inside: push out through the nearest face.
  double best = std::numeric_limits<double>::infinity();
  Vec3 normal{};
  for (int k = 0; k < 3; ++k) {
    if (p[k] - lo[k] < best) {
      best = p[k] - lo[k];
      normal = {0.0, 0.0, 0.0};
      normal[k] = -1.0;
    }
    if (hi[k] - p[k] < best) {
      best = hi[k] - p[k];
      normal = {0.0, 0.0, 0.0};
      normal[k] = 1.0;
    }
  }
  return {-best, normal};
}

WallDistance Chute::dam_distance(const Vec3& x) const {
  // The dam stands on the inclined plane, where the chute frame is Cartesian.
  const Vec3 t = tangent(0.0), N = normal(0.0);
  const Vec3 p{x[0] * t[0] + x[2] * t[2], x[1], x[0] * N[0] + x[2] * N[2]};
  const BoxDistance bd = box_distance(dam_box(), p);
  return {bd.distance, vector_to_lab(0.0, bd.normal)};
}

Vec3 Chute::cap_centre(double lift) const { return to_lab({cap_.position, 0.0, lift}); }

WallDistance Chute::cap_distance(const Vec3& x, double lift) const {
  // Hemispherical shell over the inclined plane, flat face at n = lift. Local Cartesian
  // coordinates q relative to the centre; two-sided: the normal points from the shell to x.
  const Vec3 t = tangent(0.0), N = normal(0.0);
  const Vec3 c = cap_centre(lift);
  const Vec3 r{x[0] - c[0], x[1] - c[1], x[2] - c[2]};
  const Vec3 q{r[0] * t[0] + r[2] * t[2], r[1], r[0] * N[0] + r[2] * N[2]};
  const double R = cap_.radius;
  Vec3 nq{};
  double dist;
  if (q[2] >= 0.0) {
    const double rho = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    if (rho == 0.0) return {R, vector_to_lab(0.0, {0.0, 0.0, -1.0})};
    const double sign = rho >= R ? 1.0 : -1.0;
    dist = std::abs(rho - R);
    nq = {sign * q[0] / rho, sign * q[1] / rho, sign * q[2] / rho};
  } else {  // below the rim plane: the closest point is on the rim circle
    const double rho = std::hypot(q[0], q[1]);
    const double es = rho > 0.0 ? R * q[0] / rho : R, ey = rho > 0.0 ? R * q[1] / rho : 0.0;
    const Vec3 d{q[0] - es, q[1] - ey, q[2]};
    dist = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    nq = {d[0] / dist, d[1] / dist, d[2] / dist};
  }
  return {dist, vector_to_lab(0.0, nq)};
}

bool Chute::under_dam(double s, double y) const {
  if (!dam_.present) return false;
  const ChuteBox b = dam_box();
  return s >= b.s_min && s <= b.s_max && y >= b.y_min && y <= b.y_max;
}

double Chute::dam_cover(double s0, double s1, double y0, double y1) const {
  if (!dam_.present) return 0.0;
  const ChuteBox b = dam_box();
  const double ls = std::max(0.0, std::min(s1, b.s_max) - std::max(s0, b.s_min));
  const double ly = std::max(0.0, std::min(y1, b.y_max) - std::max(y0, b.y_min));
  return ls * ly / ((s1 - s0) * (y1 - y0));
}

}  // namespace cf
