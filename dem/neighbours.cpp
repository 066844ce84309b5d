#include "dem/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace cf::dem {

namespace {

struct CellKey {
  long long ix, iy, iz;
};

long long pack(long long ix, long long iy, long long iz) {
  // 21 bits per axis with an offset: cells of >= 1 mm over +-1000 m.
  constexpr long long off = 1LL << 20;
  return ((ix + off) << 42) | ((iy + off) << 21) | (iz + off);
}

std::size_t bucket_of(long long key, std::size_t mask) {
  std::uint64_t h = static_cast<std::uint64_t>(key) * 0x9E3779B97F4A7C15ULL;
  return static_cast<std::size_t>(h >> 20) & mask;
}

// Visit the candidates j of particle i in the 27 cells around it.
template <class F>
void for_each_candidate(const Particles& p, const NeighbourList& nl, std::size_t mask, double inv_cell, std::size_t i,
                        F&& f) {
  const V3 x = p.position[i];
  const long long cx = static_cast<long long>(std::floor(x.x * inv_cell));
  const long long cy = static_cast<long long>(std::floor(x.y * inv_cell));
  const long long cz = static_cast<long long>(std::floor(x.z * inv_cell));
  for (long long dx = -1; dx <= 1; ++dx)
    for (long long dy = -1; dy <= 1; ++dy)
      for (long long dz = -1; dz <= 1; ++dz) {
        const long long key = pack(cx + dx, cy + dy, cz + dz);
        const std::size_t b = bucket_of(key, mask);
        for (int k = nl.bucket_start[b]; k < nl.bucket_start[b + 1]; ++k) {
          const int j = nl.bucket_particles[k];
          if (nl.cell[j] == key && static_cast<std::size_t>(j) != i) f(j);
        }
      }
}

}  // namespace

void build_neighbours(const Particles& p, NeighbourList& nl) {
  const std::size_t n = p.size();
  double r_max = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (p.active[i]) r_max = std::max(r_max, p.radius[i]);
  const double cell_size = std::max(2.0 * r_max + nl.skin, 1e-3);
  const double inv_cell = 1.0 / cell_size;
  std::size_t buckets = 1;
  while (buckets < 2 * n) buckets *= 2;
  const std::size_t mask = buckets - 1;

  // Counting sort of the active particles by bucket.
  nl.cell.assign(n, -1);
  nl.bucket_start.assign(buckets + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.active[i]) continue;
    const V3 x = p.position[i];
    nl.cell[i] =
        pack(static_cast<long long>(std::floor(x.x * inv_cell)), static_cast<long long>(std::floor(x.y * inv_cell)),
             static_cast<long long>(std::floor(x.z * inv_cell)));
    ++nl.bucket_start[bucket_of(nl.cell[i], mask) + 1];
  }
  for (std::size_t b = 0; b < buckets; ++b) nl.bucket_start[b + 1] += nl.bucket_start[b];
  nl.bucket_particles.resize(static_cast<std::size_t>(nl.bucket_start[buckets]));
  {
    std::vector<int> fill(nl.bucket_start.begin(), nl.bucket_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      if (p.active[i]) nl.bucket_particles[fill[bucket_of(nl.cell[i], mask)]++] = static_cast<int>(i);
  }

  // Two passes: count, then fill; each particle's list sorted by id.
  nl.count.assign(n, 0);
  auto in_range = [&](std::size_t i, int j) {
    const V3 d = p.position[i] - p.position[j];
    const double reach = p.radius[i] + p.radius[j] + nl.skin;
    return dot(d, d) < reach * reach;
  };
#pragma omp parallel for schedule(dynamic, 256) if (n > 1024)
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.active[i]) continue;
    int c = 0;
    for_each_candidate(p, nl, mask, inv_cell, i, [&](int j) { c += in_range(i, j); });
    nl.count[i] = c;
  }
  nl.start.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) nl.start[i + 1] = nl.start[i] + nl.count[i];
  nl.index.resize(static_cast<std::size_t>(nl.start[n]));
#pragma omp parallel for schedule(dynamic, 256) if (n > 1024)
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.active[i]) continue;
    int k = nl.start[i];
    for_each_candidate(p, nl, mask, inv_cell, i, [&](int j) {
      if (in_range(i, j)) nl.index[static_cast<std::size_t>(k++)] = j;
    });
    std::sort(nl.index.begin() + nl.start[i], nl.index.begin() + nl.start[i + 1],
              [&](int a, int b) { return p.id[a] < p.id[b]; });
  }
  nl.reference = p.position;
  nl.reference_radius = p.radius;
  ++nl.builds;
}

bool neighbours_stale(const Particles& p, const NeighbourList& nl) {
  const std::size_t n = p.size();
  if (nl.reference.size() != n) return true;
  const double limit = 0.5 * nl.skin;
  bool stale = false;
#pragma omp parallel for reduction(|| : stale) if (n > 1024)
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.active[i]) continue;
    const double moved = norm(p.position[i] - nl.reference[i]) + (p.radius[i] - nl.reference_radius[i]);
    if (moved > limit) stale = true;
  }
  return stale;
}

}  // namespace cf::dem
