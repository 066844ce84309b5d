#include "compare/coarse_grain.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace cf::compare {

void Particles::resize(std::size_t count) {
  for (auto* v : {&s, &y, &n, &u, &v, &w, &mass, &radius, &force_s, &force_y, &force_n}) v->assign(count, 0.0);
}

void sort_by_cell(const Grid& g, Particles& p) {
  const std::size_t count = p.size(), ns = g.ns(), ny = g.ny(), off = ns * ny;
  const double width = g.dy * static_cast<double>(ny);
  std::vector<std::size_t> key(count);
  std::vector<int> start(off + 2, 0);
  for (std::size_t i = 0; i < count; ++i) {
    const double fs = std::floor(p.s[i] / g.ds), fy = std::floor((p.y[i] + 0.5 * width) / g.dy);
    const bool on = fs >= 0.0 && fs < static_cast<double>(ns) && fy >= 0.0 && fy < static_cast<double>(ny);
    key[i] = on ? static_cast<std::size_t>(fs) * ny + static_cast<std::size_t>(fy) : off;  // NaN: off
    ++start[key[i] + 1];
  }
  for (std::size_t k = 0; k <= off; ++k) start[k + 1] += start[k];
  std::vector<std::size_t> from(count);
  for (std::size_t i = 0; i < count; ++i) from[static_cast<std::size_t>(start[key[i]]++)] = i;
  std::vector<double> tmp(count);
  for (auto* v : {&p.s, &p.y, &p.n, &p.u, &p.v, &p.w, &p.mass, &p.radius, &p.force_s, &p.force_y, &p.force_n}) {
    if (v->size() != count) continue;
    for (std::size_t k = 0; k < count; ++k) tmp[k] = (*v)[from[k]];
    v->swap(tmp);
  }
}

void ColumnSums::resize(std::size_t cells) {
  for (auto* v : {&mass, &mom_s, &mom_y, &mom_n, &force_s, &force_y, &force_n, &mass_n}) v->assign(cells, 0.0);
}

void LayerSums::resize(std::size_t cells, std::size_t nl) {
  if (layers == nl && thickness.size() == cells) return;  // layer_sums clears what it fills
  layers = nl;
  thickness.assign(cells, 0.0);
  for (auto* v : {&mass, &mom_s, &mom_y, &mom_n, &energy}) v->assign(cells * nl, 0.0);
}

void set_threads(long threads) {
  if (threads > 0) omp_set_num_threads(static_cast<int>(threads));
}

void to_chute_frame(const Chute& chute, std::span<const double> x, std::span<const double> y, std::span<const double> z,
                    std::span<const double> vx, std::span<const double> vy, std::span<const double> vz,
                    Particles& out) {
  const std::size_t count = x.size();
  for (auto* v : {&out.s, &out.y, &out.n, &out.u, &out.v, &out.w}) v->resize(count);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < count; ++i) {
    const ChutePoint q = chute.to_chute({x[i], y[i], z[i]});
    const Vec3 c = chute.vector_to_chute(q.s, {vx[i], vy[i], vz[i]});
    out.s[i] = q.s;
    out.y[i] = q.y;
    out.n[i] = q.n;
    out.u[i] = c[0];
    out.v[i] = c[1];
    out.w[i] = c[2];
  }
}

namespace {

// Weights of one particle over its box; returns false if it does not reach the grid.
bool particle_weights(const Grid& g, const KernelParams& k, double s, double y, int i0, int j0, int hs, int hy,
                      double* w) {
  const int ns = static_cast<int>(g.ns()), ny = static_cast<int>(g.ny());
  const int bs = 2 * hs + 1, by = 2 * hy + 1;
  double total = 0.0;
  for (int a = 0; a < bs; ++a) {
    const int i = i0 + a;
    for (int b = 0; b < by; ++b) {
      const int j = j0 + b;
      double value = 0.0;
      if (i >= 0 && i < ns && j >= 0 && j < ny) {
        const double ds = g.s[static_cast<std::size_t>(i)] - s, dy = g.y[static_cast<std::size_t>(j)] - y;
        value = kernel_value(k, ds * ds + dy * dy);
      }
      w[a * by + b] = value;
      total += value;
    }
  }
  const double cell = g.ds * g.dy;
  if (total > 0.0) {
    const double scale = 1.0 / (total * cell);  // sum_c w_c ds dy = 1 exactly
    for (int m = 0; m < bs * by; ++m) w[m] *= scale;
    return true;
  }
  // Narrower than a cell: the whole weight on the particle's own cell, if it lies on the grid.
  const double length = g.ds * static_cast<double>(ns), width = g.dy * static_cast<double>(ny);
  if (s < 0.0 || s >= length || y < -0.5 * width || y >= 0.5 * width) return false;
  w[hs * by + hy] = 1.0 / cell;
  return true;
}

}  // namespace

void kernel_weights(const Grid& g, const KernelParams& k, const Particles& p, Weights& out) {
  const double cut = kernel_cutoff(k);
  // Cell centres within the cutoff R of a particle in cell ic: |i - ic| < R / ds + 1/2.
  out.half_s = static_cast<int>(std::ceil(cut / g.ds + 0.5)) - 1;
  out.half_y = static_cast<int>(std::ceil(cut / g.dy + 0.5)) - 1;
  const std::size_t count = p.size(), box = out.box();
  out.i0.assign(count, 0);
  out.j0.assign(count, 0);
  out.w.assign(count * box, 0.0);
  const int ns = static_cast<int>(g.ns());
  const double width = g.dy * static_cast<double>(g.ny());
  const int lo = -2 * out.half_s - 1, hi = ns;  // box starts that can touch the grid
  std::vector<char> on_grid(count, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < count; ++i) {
    const double fs = std::floor(p.s[i] / g.ds), fy = std::floor((p.y[i] + 0.5 * width) / g.dy);
    if (!(std::abs(fs) < 1e9 && std::abs(fy) < 1e9)) continue;  // NaN or far away
    out.i0[i] = static_cast<int>(fs) - out.half_s;
    out.j0[i] = static_cast<int>(fy) - out.half_y;
    if (out.i0[i] <= lo || out.i0[i] >= hi) continue;
    on_grid[i] =
        particle_weights(g, k, p.s[i], p.y[i], out.i0[i], out.j0[i], out.half_s, out.half_y, &out.w[i * box]) ? 1 : 0;
  }
  // Counting sort of the particles on the grid by box start.
  const std::size_t bins = static_cast<std::size_t>(hi - lo);
  out.bin_start.assign(bins + 1, 0);
  for (std::size_t i = 0; i < count; ++i)
    if (on_grid[i]) ++out.bin_start[static_cast<std::size_t>(out.i0[i] - lo) + 1];
  for (std::size_t b = 0; b < bins; ++b) out.bin_start[b + 1] += out.bin_start[b];
  out.order.assign(static_cast<std::size_t>(out.bin_start[bins]), 0);
  std::vector<int> next(out.bin_start.begin(), out.bin_start.end() - 1);
  for (std::size_t i = 0; i < count; ++i)
    if (on_grid[i])
      out.order[static_cast<std::size_t>(next[static_cast<std::size_t>(out.i0[i] - lo)]++)] = static_cast<int>(i);
}

namespace {

// Calls f(particle, weight, j) for every particle whose box covers s-column i, for each of its
// cells (i, j) on the grid with a non-zero weight.
template <class F>
void for_column(const Grid& g, const Weights& wt, int i, F&& f) {
  const int lo = -2 * wt.half_s - 1, by = 2 * wt.half_y + 1, ny = static_cast<int>(g.ny());
  const std::size_t box = wt.box();
  const int first = std::max(0, i - 2 * wt.half_s - lo),
            last = std::min(static_cast<int>(wt.bin_start.size()) - 2, i - lo);
  for (int bin = first; bin <= last; ++bin) {
    for (int q = wt.bin_start[static_cast<std::size_t>(bin)]; q < wt.bin_start[static_cast<std::size_t>(bin) + 1];
         ++q) {
      const std::size_t p = static_cast<std::size_t>(wt.order[static_cast<std::size_t>(q)]);
      const int a = i - wt.i0[p];
      const double* w = &wt.w[p * box + static_cast<std::size_t>(a * by)];
      for (int b = 0; b < by; ++b) {
        const int j = wt.j0[p] + b;
        if (j < 0 || j >= ny || w[b] == 0.0) continue;
        f(p, w[b], static_cast<std::size_t>(j));
      }
    }
  }
}

}  // namespace

void column_sums(const Grid& g, const Particles& p, const Weights& wt, ColumnSums& out) {
  const std::size_t ns = g.ns();
  out.resize(ns * g.ny());
#pragma omp parallel for schedule(dynamic, 8)
  for (int i = 0; i < static_cast<int>(ns); ++i) {
    for_column(g, wt, i, [&](std::size_t q, double w, std::size_t j) {
      const std::size_t c = j * ns + static_cast<std::size_t>(i);
      const double m = w * p.mass[q];
      out.mass[c] += m;
      out.mom_s[c] += m * p.u[q];
      out.mom_y[c] += m * p.v[q];
      out.mom_n[c] += m * p.w[q];
      out.mass_n[c] += m * p.n[q];
      out.force_s[c] += w * p.force_s[q];
      out.force_y[c] += w * p.force_y[q];
      out.force_n[c] += w * p.force_n[q];
    });
  }
}

void layer_thickness(const ColumnSums& cs, double extent, LayerSums& out) {
  const double layers = static_cast<double>(out.layers);
  for (std::size_t c = 0; c < cs.mass.size(); ++c) {
    if (cs.mass[c] <= 0.0) {
      out.thickness[c] = 0.0;
      continue;
    }
    const double top = extent * 2.0 * cs.mass_n[c] / cs.mass[c];
    out.thickness[c] = std::max(top, 1e-6) / layers;  // 1 um floor: a column flattened into the base
  }
}

void layer_sums(const Grid& g, const Particles& p, const Weights& wt, LayerSums& out) {
  const std::size_t ns = g.ns(), ny = g.ny(), nl = out.layers;
  const int top = static_cast<int>(nl) - 1;
#pragma omp parallel for schedule(dynamic, 8)
  for (int i = 0; i < static_cast<int>(ns); ++i) {
    // Clear this column's profiles (only columns with mass are filled, and read).
    for (std::size_t j = 0; j < ny; ++j) {
      const std::size_t c = j * ns + static_cast<std::size_t>(i);
      if (out.thickness[c] <= 0.0) continue;
      for (auto* v : {&out.mass, &out.mom_s, &out.mom_y, &out.mom_n, &out.energy})
        std::fill_n(v->begin() + static_cast<std::ptrdiff_t>(c * nl), nl, 0.0);
    }
    for_column(g, wt, i, [&](std::size_t q, double w, std::size_t j) {
      const std::size_t c = j * ns + static_cast<std::size_t>(i);
      const double dn = out.thickness[c];
      if (dn <= 0.0) return;
      const double n = p.n[q], r = p.radius[q], m = w * p.mass[q], u = p.u[q], v = p.v[q], vn = p.w[q];
      const double e = u * u + v * v + vn * vn;
      // Layers k_lo..k_hi hold the sphere [n - r, n + r]; below the first and above the
      // last boundary inside it the fraction is 0 and 1 (mass off the range is clamped in).
      const int k_lo = std::clamp(static_cast<int>(std::floor((n - r) / dn)), 0, top);
      const int k_hi = std::clamp(static_cast<int>(std::floor((n + r) / dn)), 0, top);
      double below = 0.0;
      for (int k = k_lo; k <= k_hi; ++k) {
        const double above = k == k_hi ? 1.0 : sphere_fraction_below((k + 1) * dn, n, r);
        const double fm = (above - below) * m;
        below = above;
        const std::size_t ck = c * nl + static_cast<std::size_t>(k);
        out.mass[ck] += fm;
        out.mom_s[ck] += fm * u;
        out.mom_y[ck] += fm * v;
        out.mom_n[ck] += fm * vn;
        out.energy[ck] += fm * e;
      }
    });
  }
}

}  // namespace cf::compare
