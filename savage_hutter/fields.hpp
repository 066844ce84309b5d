#pragma once
// The unknowns (h, hu, hv) of one grid as flat arrays (model.hpp describes the storage), and
// the per-cell scratch both schemes use; allocated once per run, never in a step.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "savage_hutter/rows.hpp"

namespace cf::sh {

struct Fields {
  std::size_t n = 0;
  std::vector<double> data;  // h[n] | hu[n] | hv[n] | outflow volume (the ODE form integrates it)
  double* h() { return data.data(); }
  double* hu() { return data.data() + n; }
  double* hv() { return data.data() + 2 * n; }
  const double* h() const { return data.data(); }
  const double* hu() const { return data.data() + n; }
  const double* hv() const { return data.data() + 2 * n; }
};

inline Fields make_fields(std::size_t n) { return {n, std::vector<double>(3 * n + 1, 0.0)}; }

// Per source cell: limited slopes (change per cell) along s and y, the fluxes and pressures at
// the predicted state or at the faces, the driving source, and the positivity factor theta.
struct Scratch {
  std::vector<double> ds[3], dy[3], f[3], g[3], ps, py, src_s, src_y, theta;
  std::vector<double> beta_s, beta_y;
  std::vector<std::uint8_t> active;
  // Rest in TVD-NOC (rest.hpp): held cells of the primary and the staggered grid, and per
  // staggered cell the quarter volumes its four primary corners give it and take from it.
  std::vector<std::uint8_t> held, held_staggered;
  std::vector<double> give[4], take[4];
  std::vector<std::uint8_t> exchange;  // per staggered cell: held cells exchange through it (rest.hpp)
  Rows rows;                           // the columns a step visits (rows.hpp); every cell unless the scheme updates it
  Rows stage_rows;                     // central-upwind: the columns each right-hand side visits (rows.hpp)
};

// n = nx x ny cells of storage.
inline Scratch make_scratch(std::size_t nx, std::size_t ny) {
  const std::size_t n = nx * ny;
  Scratch s;
  s.rows = make_rows(nx, ny);
  s.stage_rows = make_rows(nx, ny);
  for (int c = 0; c < 3; ++c) {
    s.ds[c].assign(n, 0.0);
    s.dy[c].assign(n, 0.0);
    s.f[c].assign(n, 0.0);
    s.g[c].assign(n, 0.0);
  }
  s.ps.assign(n, 0.0);
  s.py.assign(n, 0.0);
  s.src_s.assign(n, 0.0);
  s.src_y.assign(n, 0.0);
  s.theta.assign(n, 1.0);
  s.beta_s.assign(n, 0.0);
  s.beta_y.assign(n, 0.0);
  s.active.assign(n, 0);
  s.held.assign(n, 0);
  s.held_staggered.assign(n, 0);
  s.exchange.assign(n, 0);
  for (int q = 0; q < 4; ++q) {
    s.give[q].assign(n, 0.0);
    s.take[q].assign(n, 0.0);
  }
  return s;
}

}  // namespace cf::sh
