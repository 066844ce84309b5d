#include "dem/spatial_sort.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "dem/neighbours.hpp"

namespace cf::dem {

namespace {

std::uint64_t spread(std::uint32_t v) {  // 21 bits -> every third bit of 63
  std::uint64_t x = v & 0x1fffffu;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

template <class T>
void permute(std::vector<T>& v, const std::vector<int>& order, std::size_t stride, std::vector<T>& scratch) {
  scratch.resize(v.size());
  const std::size_t n = order.size();
#pragma omp parallel for schedule(static) if (n > 4096)
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t q = 0; q < stride; ++q)
      scratch[i * stride + q] = v[static_cast<std::size_t>(order[i]) * stride + q];
  v.swap(scratch);
}

}  // namespace

std::uint64_t morton_key(std::uint32_t ix, std::uint32_t iy, std::uint32_t iz) {
  return spread(ix) | spread(iy) << 1 | spread(iz) << 2;
}

std::vector<int> sort_particles(System& s, double cell_size) {
  Particles& p = s.p;
  const std::size_t n = p.size();
  V3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  for (std::size_t i = 0; i < n; ++i)
    if (p.active[i])
      lo = {std::min(lo.x, p.position[i].x), std::min(lo.y, p.position[i].y), std::min(lo.z, p.position[i].z)};
  std::vector<std::pair<std::uint64_t, int>> key(n);
  const double inv = 1.0 / cell_size;
  auto cell = [&](double x, double x0) {
    return static_cast<std::uint32_t>(std::clamp(std::floor((x - x0) * inv), 0.0, 2097151.0));
  };
  for (std::size_t i = 0; i < n; ++i) {
    const V3 x = p.position[i];
    key[i] = {p.active[i] ? morton_key(cell(x.x, lo.x), cell(x.y, lo.y), cell(x.z, lo.z))
                          : std::numeric_limits<std::uint64_t>::max(),
              static_cast<int>(i)};
  }
  std::sort(key.begin(), key.end());
  std::vector<int> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = key[i].second;

  // The pair history by ids, taken in the old order.
  if (!s.nl.has_pending) {
    s.nl.pending = contact_history(p, s.nl);
    s.nl.has_pending = true;
  }
  std::vector<V3> sv;
  std::vector<double> sd;
  std::vector<int> si;
  std::vector<signed char> sc;
  for (auto* v : {&p.position, &p.velocity, &p.omega, &p.force, &p.torque, &p.base_force, &p.dam_force})
    permute(*v, order, 1, sv);
  std::vector<StarMotion> sm;
  permute(p.star, order, 1, sm);
  for (auto* v : {&p.radius, &p.mass, &p.inv_mass, &p.inv_inertia, &p.rolling_load}) permute(*v, order, 1, sd);
  for (auto* v : {&p.id, &p.contacts, &p.wall_used}) permute(*v, order, 1, si);
  permute(p.active, order, 1, sc);
  permute(p.asleep, order, 1, sc);
  permute(p.calm, order, 1, si);
  permute(p.loaded, order, 1, sc);
  permute(p.wall_partner, order, max_wall_contacts, si);
  permute(p.wall_spring, order, max_wall_contacts, sv);
  permute(p.wall_rolling, order, max_wall_contacts, sv);
  s.nl.reference.clear();  // stale: rebuild before the next force evaluation
  ++s.nl.sorts;
  return order;
}

}  // namespace cf::dem
