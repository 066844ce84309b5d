#include "dem/neighbours.hpp"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "dem/tile_share.hpp"

namespace cf::dem {

namespace {

long long pack(long long ix, long long iy, long long iz) {
  // 21 bits per axis with an offset: cells of >= 1 mm over +-1000 m.
  constexpr long long off = 1LL << 20;
  return ((ix + off) << 42) | ((iy + off) << 21) | (iz + off);
}

// Fibonacci hashing: the top bits of key x 2^64 / golden ratio (every bit of the key enters
// them; the low bits of the product would ignore the key's high bits, the x cell index).
std::size_t bucket_of(long long key, std::size_t mask) {
  const std::uint64_t h = static_cast<std::uint64_t>(key) * 0x9E3779B97F4A7C15ULL;
  return static_cast<std::size_t>(h >> (64 - std::popcount(mask))) & mask;
}

// Counting sort of the active particles into the buckets of their cells.
void hash_cells(const Particles& p, NeighbourList& nl, double inv_cell, std::size_t buckets) {
  const std::size_t n = p.size(), mask = buckets - 1;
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
  nl.bucket_entries.resize(static_cast<std::size_t>(nl.bucket_start[buckets]));
  nl.count.assign(nl.bucket_start.begin(), nl.bucket_start.end() - 1);  // fill pointers
  for (std::size_t i = 0; i < n; ++i)
    if (p.active[i]) {
      const auto k = static_cast<std::size_t>(nl.count[bucket_of(nl.cell[i], mask)]++);
      nl.bucket_entries[k] = {p.position[i], p.radius[i], nl.cell[i], static_cast<int>(i)};
    }
}

// The key of the cell (dx, dy, dz) away: pack() is linear in each axis within its 21 bits.
long long neighbour_key(long long key, long long dx, long long dy, long long dz) {
  return key + dx * (1LL << 42) + dy * (1LL << 21) + dz;
}

// The half stencil: the 13 neighbour cells after a cell in (x, y, z) order, so that every pair
// of distinct neighbouring cells is visited once.
constexpr int half_stencil[13][3] = {{0, 0, 1},  {0, 1, -1}, {0, 1, 0}, {0, 1, 1},  {1, -1, -1}, {1, -1, 0}, {1, -1, 1},
                                     {1, 0, -1}, {1, 0, 0},  {1, 0, 1}, {1, 1, -1}, {1, 1, 0},   {1, 1, 1}};

// Each occupied cell's key once (a bucket may hold several cells).
void list_cells(const NeighbourList& nl, std::vector<long long>& cells) {
  cells.clear();
  const std::size_t buckets = nl.bucket_start.size() - 1;
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t first = cells.size();
    for (int k = nl.bucket_start[b]; k < nl.bucket_start[b + 1]; ++k) {
      const long long key = nl.bucket_entries[static_cast<std::size_t>(k)].key;
      bool seen = false;
      for (std::size_t c = first; c < cells.size() && !seen; ++c) seen = cells[c] == key;
      if (!seen) cells.push_back(key);
    }
  }
}

// Append the particles of cell `key` (in increasing index) to the gathered candidates g[0, m).
void gather_cell(const NeighbourList& nl, std::size_t mask, long long key, BuildScratch& g, std::size_t& m) {
  const std::size_t b = bucket_of(key, mask);
  const auto first = static_cast<std::size_t>(nl.bucket_start[b]),
             end = static_cast<std::size_t>(nl.bucket_start[b + 1]);
  if (m + (end - first) > g.id.size()) g.grow(2 * (m + end - first));
  for (std::size_t k = first; k < end; ++k) {
    const BucketEntry& c = nl.bucket_entries[k];
    if (c.key != key) continue;
    g.x[m] = c.x.x;
    g.y[m] = c.x.y;
    g.z[m] = c.x.z;
    g.r[m] = c.r;
    g.reach[m] = c.r + nl.skin;
    g.id[m] = c.id;
    ++m;
  }
}

// The pairs of one cell: among its own particles and with those of its half stencil, each pair
// (lo, hi) by array index appended to g.pairs when |x_lo - x_hi| < (r_lo + skin) + r_hi, the
// test and its rounding being those of the row's own particle lo.
void pairs_of_cell(const NeighbourList& nl, std::size_t mask, long long cell, BuildScratch& g) {
  std::size_t m = 0;
  gather_cell(nl, mask, cell, g, m);
  const std::size_t home = m;
  for (const auto& o : half_stencil) gather_cell(nl, mask, neighbour_key(cell, o[0], o[1], o[2]), g, m);
  const double *x = g.x.data(), *y = g.y.data(), *z = g.z.data(), *r = g.r.data(), *reach = g.reach.data();
  const int* id = g.id.data();
  unsigned char* hit = g.hit.data();
  for (std::size_t a = 0; a < home; ++a) {
    const double xa = x[a], ya = y[a], za = z[a], ra = r[a], reach_a = reach[a];
    const int i = id[a];
    // Home particles come in increasing index, so those after a have the larger one.
#pragma omp simd
    for (std::size_t c = a + 1; c < m; ++c) {
      const double dx = xa - x[c], dy = ya - y[c], dz = za - z[c];
      const double d2 = dx * dx + dy * dy + dz * dz, from_a = reach_a + r[c], from_c = reach[c] + ra;
      const bool a_lo = i < id[c];  // both tests computed, one kept: no branch in the loop
      hit[c] = static_cast<unsigned char>((a_lo & (d2 < from_a * from_a)) | (!a_lo & (d2 < from_c * from_c)));
    }
    // The hits are few: read them eight at a time.
    for (std::size_t c0 = a + 1; c0 < m; c0 += 8) {
      std::uint64_t word = 0;
      std::memcpy(&word, hit + c0, 8);
      for (; word != 0; word &= word - 1) {
        const std::size_t c = c0 + static_cast<std::size_t>(std::countr_zero(word)) / 8;
        if (c >= m) break;
        const int j = id[c];
        g.pairs.push_back(std::min(i, j));
        g.pairs.push_back(std::max(i, j));
      }
    }
  }
}

// The rows: each thread finds the pairs of a share of the occupied cells; the pairs are then
// placed in their rows (CSR over the lower index) and each row sorted by j, so the list does not
// depend on which thread found what.
void build_rows(const Particles& p, NeighbourList& nl, std::size_t mask) {
  const std::size_t n = p.size();
  const TilePlan plan = plan_tiles(nl, n);
  list_cells(nl, nl.cells);
  nl.build_scratch.resize(std::max(nl.build_scratch.size(), static_cast<std::size_t>(plan.threads)));
  nl.start.assign(n + 1, 0);
#pragma omp parallel num_threads(plan.threads)
  {
    // The team may be smaller than planned: only its own scratch enters.
    const auto t = static_cast<std::size_t>(omp_get_thread_num()),
               team = static_cast<std::size_t>(omp_get_num_threads());
    BuildScratch& g = nl.build_scratch[t];
    g.pairs.clear();
#pragma omp for schedule(dynamic, 32)
    for (std::size_t c = 0; c < nl.cells.size(); ++c) pairs_of_cell(nl, mask, nl.cells[c], g);
    // Each thread's pairs per row, then its place in each row after the threads before it.
    g.row_count.assign(n, 0);
    for (std::size_t k = 0; k < g.pairs.size(); k += 2) ++g.row_count[static_cast<std::size_t>(g.pairs[k])];
#pragma omp barrier
#pragma omp for
    for (std::size_t i = 0; i < n; ++i) {
      int place = 0;
      for (std::size_t u = 0; u < team; ++u) place += nl.build_scratch[u].row_count[i];
      nl.start[i + 1] = place;
    }
#pragma omp single
    {
      for (std::size_t i = 0; i < n; ++i) nl.start[i + 1] += nl.start[i];
      nl.index.resize(static_cast<std::size_t>(nl.start[n]));
    }
#pragma omp for
    for (std::size_t i = 0; i < n; ++i) {
      int place = nl.start[i];
      for (std::size_t u = 0; u < team; ++u) {
        const int count = nl.build_scratch[u].row_count[i];
        nl.build_scratch[u].row_count[i] = place;
        place += count;
      }
    }
    for (std::size_t k = 0; k < g.pairs.size(); k += 2)
      nl.index[static_cast<std::size_t>(g.row_count[static_cast<std::size_t>(g.pairs[k])]++)] = g.pairs[k + 1];
#pragma omp barrier
    for_owned_particles(
        plan, [&](std::size_t i) { std::sort(nl.index.begin() + nl.start[i], nl.index.begin() + nl.start[i + 1]); });
  }
}

// Entries k = (i, j) with j beyond i's tile, listed under j in increasing k (so increasing i).
void build_reverse(NeighbourList& nl, std::size_t n) {
  const std::size_t tile = tile_size(nl, n);
  // f(k, j) for the entries of rows i whose partner j lies beyond i's tile, in increasing k.
  auto each_beyond = [&](auto&& f) {
    for (std::size_t first = 0; first < n; first += tile) {
      const std::size_t end = std::min(n, first + tile);
      for (auto k = static_cast<std::size_t>(nl.start[first]); k < static_cast<std::size_t>(nl.start[end]); ++k) {
        const auto j = static_cast<std::size_t>(nl.index[k]);
        if (j >= end) f(k, j);
      }
    }
  };
  nl.reverse_start.assign(n + 1, 0);
  each_beyond([&](std::size_t, std::size_t j) { ++nl.reverse_start[j + 1]; });
  for (std::size_t j = 0; j < n; ++j) nl.reverse_start[j + 1] += nl.reverse_start[j];
  const auto places = static_cast<std::size_t>(nl.reverse_start[n]);
  nl.reverse_slot.assign(nl.index.size(), -1);
  nl.reverse_partner.resize(places);
  nl.reverse_force.resize(places);
  if (nl.rolling_history) nl.reverse_torque.resize(places);
  nl.count.assign(nl.reverse_start.begin(), nl.reverse_start.end() - 1);
  // The row of entry k: rows are walked in order, so keep a cursor.
  std::size_t i = 0;
  each_beyond([&](std::size_t k, std::size_t j) {
    while (static_cast<std::size_t>(nl.start[i + 1]) <= k) ++i;
    const int q = nl.count[j]++;
    nl.reverse_slot[k] = q;
    nl.reverse_partner[static_cast<std::size_t>(q)] = static_cast<int>(i);
  });
}

// The list's history arrays sized for its new rows; every entry is then written by its row.
void size_history(NeighbourList& nl) {
  const std::size_t m = nl.index.size();
  nl.touching.resize(m);
  nl.spring.resize(m);
  if (nl.rolling_history)
    nl.rolling.resize(m);
  else
    nl.rolling.clear();
  nl.reverse_touching.resize(nl.reverse_partner.size());
}

// Entry e's history: in contact with these springs, or not (spring nullptr).
void set_history(NeighbourList& nl, std::size_t e, const V3* spring, const V3* rolling) {
  nl.touching[e] = spring ? 1 : 0;
  if (nl.reverse_slot[e] >= 0) nl.reverse_touching[static_cast<std::size_t>(nl.reverse_slot[e])] = nl.touching[e];
  nl.spring[e] = spring ? *spring : V3{};
  if (nl.rolling_history) nl.rolling[e] = rolling ? *rolling : V3{};
}

// The history of the pairs that are still listed, keyed by the pairs' ids, or by their array
// indices (row_history); the others have separated by more than skin.
void apply_history(const Particles& p, NeighbourList& nl, const ContactHistory& h, bool by_index) {
  size_history(nl);
  const bool rolling = nl.rolling_history && h.rolling.size() == h.size();
  const TilePlan plan = plan_tiles(nl, p.size());
#pragma omp parallel num_threads(plan.threads)
  for_owned_particles(plan, [&](std::size_t i) {
    for (int k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const auto e = static_cast<std::size_t>(k);
      const auto j = static_cast<std::size_t>(nl.index[e]);
      const int a = by_index ? static_cast<int>(i) : p.id[i], b = by_index ? static_cast<int>(j) : p.id[j];
      const int q = find_contact(h, a, b);  // -1 for an empty history too
      if (q < 0) {
        set_history(nl, e, nullptr, nullptr);
        continue;
      }
      const double sign = a < b ? 1.0 : -1.0;  // the history is stored as seen from the lower id
      const auto u = static_cast<std::size_t>(q);
      const V3 spring = sign * h.spring[u], roll = rolling ? sign * h.rolling[u] : V3{};
      set_history(nl, e, &spring, rolling ? &roll : nullptr);
    }
  });
}

}  // namespace

ContactHistory contact_history(const Particles& p, const NeighbourList& nl) {
  ContactHistory h;
  if (nl.touching.size() != nl.index.size() || nl.start.size() != p.size() + 1) return h;
  int max_id = -1;
  for (const int id : p.id) max_id = std::max(max_id, id);
  h.start.assign(static_cast<std::size_t>(max_id) + 2, 0);
  const std::size_t n = p.size();
  auto each = [&](auto&& f) {
    for (std::size_t i = 0; i < n; ++i)
      for (int k = nl.start[i]; k < nl.start[i + 1]; ++k)
        if (nl.touching[static_cast<std::size_t>(k)])
          f(p.id[i], p.id[static_cast<std::size_t>(nl.index[static_cast<std::size_t>(k)])],
            static_cast<std::size_t>(k));
  };
  each([&](int a, int b, std::size_t) { ++h.start[static_cast<std::size_t>(std::min(a, b)) + 1]; });
  for (std::size_t k = 0; k + 1 < h.start.size(); ++k) h.start[k + 1] += h.start[k];
  h.partner.resize(static_cast<std::size_t>(h.start.back()));
  h.spring.resize(h.partner.size());
  const bool rolling = nl.rolling.size() == nl.index.size() && !nl.rolling.empty();
  if (rolling) h.rolling.resize(h.partner.size());
  std::vector<int> fill(h.start.begin(), h.start.end() - 1);
  each([&](int a, int b, std::size_t k) {
    const std::size_t q = static_cast<std::size_t>(fill[static_cast<std::size_t>(std::min(a, b))]++);
    const double sign = a < b ? 1.0 : -1.0;
    h.partner[q] = std::max(a, b);
    h.spring[q] = sign * nl.spring[k];
    if (rolling) h.rolling[q] = sign * nl.rolling[k];
  });
  return h;
}

void row_history(const NeighbourList& nl, std::size_t n, ContactHistory& h) {
  h.start.assign(n + 1, 0);
  h.partner.clear();
  h.spring.clear();
  h.rolling.clear();
  if (nl.touching.size() != nl.index.size() || nl.start.size() != n + 1) return;
  const bool rolling = nl.rolling.size() == nl.index.size() && !nl.rolling.empty();
  for (std::size_t i = 0; i < n; ++i) {
    for (auto k = static_cast<std::size_t>(nl.start[i]); k < static_cast<std::size_t>(nl.start[i + 1]); ++k)
      if (nl.touching[k]) {
        h.partner.push_back(nl.index[k]);
        h.spring.push_back(nl.spring[k]);
        if (rolling) h.rolling.push_back(nl.rolling[k]);
      }
    h.start[i + 1] = static_cast<int>(h.partner.size());
  }
}

int find_contact(const ContactHistory& h, int a, int b) {
  const int lo = std::min(a, b), hi = std::max(a, b);
  if (lo < 0 || static_cast<std::size_t>(lo) + 1 >= h.start.size()) return -1;
  for (int q = h.start[static_cast<std::size_t>(lo)]; q < h.start[static_cast<std::size_t>(lo) + 1]; ++q)
    if (h.partner[static_cast<std::size_t>(q)] == hi) return q;
  return -1;
}

const V3* find_spring(const ContactHistory& h, int a, int b, V3& out) {
  const int q = find_contact(h, a, b);
  if (q < 0) return nullptr;
  out = (a < b ? 1.0 : -1.0) * h.spring[static_cast<std::size_t>(q)];
  return &out;
}

void build_neighbours(const Particles& p, NeighbourList& nl) {
  const std::size_t n = p.size();
  nl.sphere.resize(n);
  for (std::size_t i = 0; i < n; ++i) nl.sphere[i] = {p.position[i], p.radius[i]};
  // Between sorts and restarts the particles keep their places: the history is taken by the
  // pairs' array indices, a pass over the rows; otherwise by their ids.
  const bool same_order = !nl.has_pending && nl.start.size() == n + 1 && nl.touching.size() == nl.index.size();
  if (same_order)
    row_history(nl, n, nl.carried);
  else
    nl.carried = nl.has_pending ? std::move(nl.pending) : contact_history(p, nl);
  nl.pending = ContactHistory{};
  nl.has_pending = false;
  double r_max = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (p.active[i]) r_max = std::max(r_max, p.radius[i]);
  const double inv_cell = 1.0 / std::max(2.0 * r_max + nl.skin, 1e-3);
  std::size_t buckets = 1;
  while (buckets < 2 * n) buckets *= 2;
  hash_cells(p, nl, inv_cell, buckets);
  build_rows(p, nl, buckets - 1);
  if (n >= nl.release_scratch_from) {
    // The cell hash and the pairs found are not needed past this point: for large N their
    // memory goes back before the reverse rows and the history are sized (the peak).
    std::vector<BucketEntry>().swap(nl.bucket_entries);
    std::vector<long long>().swap(nl.cell);
    std::vector<long long>().swap(nl.cells);
    for (BuildScratch& g : nl.build_scratch) g = BuildScratch{};
  }
  build_reverse(nl, n);
  apply_history(p, nl, nl.carried, same_order);
  nl.near_walls.clear();
  nl.reference = p.position;
  nl.reference_radius = p.radius;
  ++nl.builds;
}

void build_neighbours(System& s) {
  s.nl.rolling_history =
      RollingResistances::visit(s.model.rolling_resistance, [](auto model) { return decltype(model)::has_history; });
  build_neighbours(s.p, s.nl);
  const Particles& p = s.p;
  const Walls& w = s.walls;
  const Chute& ch = *w.chute;
  const std::size_t n = p.size();
  const double skin = s.nl.skin;
  s.nl.near_walls.assign(n, 0);
  const TilePlan plan = plan_tiles(s.nl, n);
#pragma omp parallel num_threads(plan.threads)
  for_owned_particles(plan, [&](std::size_t i) {
    if (!p.active[i]) return;
    const Vec3 x = to_vec3(p.position[i]);
    const double reach = p.radius[i] + skin;
    unsigned char bits = 0;
    if (w.surface && std::abs(x[1]) <= 0.5 * ch.width() + skin) {
      const ChutePoint c = ch.to_chute(x);
      if (std::abs(c.n) < reach && c.s <= ch.length() + skin) bits |= wall_bit(wall_surface);
    }
    if (w.side_walls && ch.side_wall_distance(x).distance < reach)
      bits |= wall_bit(wall_side_plus) | wall_bit(wall_side_minus);
    if (w.dam && ch.dam_distance(x).distance < reach) bits |= wall_bit(wall_dam);
    if (w.cap && ch.cap_distance(x, w.cap_lift).distance < reach) bits |= wall_bit(wall_cap);
    s.nl.near_walls[i] = bits;
  });
  s.nl.reference_cap_lift = w.cap_lift;
  s.nl.reference_walls = enabled_walls(w);
}

bool walls_stale(const NeighbourList& nl, const Walls& w) {
  if (nl.near_walls.empty()) return false;  // every wall is checked
  if (nl.reference_walls != enabled_walls(w)) return true;
  return w.cap && std::abs(w.cap_lift - nl.reference_cap_lift) > 0.5 * nl.skin;
}

}  // namespace cf::dem
