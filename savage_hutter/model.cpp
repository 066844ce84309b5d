#include "savage_hutter/model.hpp"

#include "core/geometry_output.hpp"

namespace cf::sh {

namespace {

Params make_params(const Case& c, const Settings& s) {
  Params p;
  p.dry_depth = s.dry_depth;
  const double phi = deg_to_rad(c.material.internal_friction_deg);
  const double delta = deg_to_rad(c.material.basal_friction_deg);
  p.friction = s.friction;
  p.cfl = s.cfl;
  p.bulk_density = c.material.density * c.material.bulk_solid_fraction;
  p.k = earth_pressure_table(phi, delta, s.earth_pressure == EarthPressure::isotropic);
  p.limiter = s.limiter;
  p.scheme = s.scheme;
  return p;
}

std::vector<std::uint8_t> cell_kinds(const Model& m, const Chute& chute, const Case& c) {
  std::vector<std::uint8_t> kind(m.cells(), cell_solid);
  const bool side_walls = c.chute.side_walls || m.one_dimensional;
  for (std::size_t iy = 1; iy + 1 < m.ny; ++iy) {
    for (std::size_t ix = 1; ix + 1 < m.nx; ++ix) {
      const bool side = iy == 1 || iy == m.ny - 2;
      std::uint8_t k = cell_fluid;
      if (ix == 1)
        k = cell_solid;  // closed top edge
      else if (side)
        k = side_walls ? cell_solid : cell_sink;
      else if (ix == m.nx - 2)
        k = cell_sink;  // end of the run-out
      else if (chute.has_dam() && dam_mask_cell(chute, m.grid, m.grid.s[ix - 2], m.grid.y[iy - 2]))
        k = cell_solid;
      kind[m.index(ix, iy)] = k;
    }
  }
  return kind;
}

// The profile at the points of one grid; offset 1.5 (primary) or 1.0 (staggered) cells between
// storage index and position.
void fill_geometry(Layer& L, const Model& m, const Chute& chute, double offset) {
  const Grid& g = m.grid;
  L.column.resize(m.nx);
  for (std::size_t ix = 0; ix < m.nx; ++ix) {
    const double s = (static_cast<double>(ix) - offset) * g.ds;
    const double z = chute.zeta(s);
    L.column[ix] = {std::cos(z), std::sin(z), chute.kappa(s)};
  }
}

bool open(const Model& m, std::size_t ix, std::size_t iy) { return m.kind[m.index(ix, iy)] != cell_solid; }

// Flags of the primary cells: as sources (slopes only between non-solid neighbours) and as
// targets of the staggered-to-primary half step.
void primary_flags(Model& m) {
  Layer& L = m.primary;
  L.source.assign(m.cells(), 0);
  L.target.assign(m.cells(), 0);
  for (std::size_t iy = 1; iy + 1 < m.ny; ++iy)
    for (std::size_t ix = 1; ix + 1 < m.nx; ++ix) {
      const std::size_t k = m.index(ix, iy);
      if (!open(m, ix, iy)) continue;
      std::uint8_t f = src_fluid;
      if (m.kind[k] == cell_fluid && open(m, ix - 1, iy) && open(m, ix + 1, iy)) f |= src_slope_s;
      if (m.kind[k] == cell_fluid && open(m, ix, iy - 1) && open(m, ix, iy + 1)) f |= src_slope_y;
      L.source[k] = f;
      std::uint16_t t = 0xF | tgt_update;
      if (open(m, ix - 1, iy)) t |= 0x3u << 4;
      if (open(m, ix + 1, iy)) t |= 0x3u << 6;
      if (open(m, ix, iy - 1)) t |= 0x3u << 8;
      if (open(m, ix, iy + 1)) t |= 0x3u << 10;
      L.target[k] = t;
    }
}

// Staggered cell (ix, iy) covers the quarters of primary (ix + a, iy + b), a, b in {0, 1}.
void staggered_flags(Model& m) {
  Layer& L = m.staggered;
  L.source.assign(m.cells(), 0);
  L.target.assign(m.cells(), 0);
  auto quarters = [&](std::size_t ix, std::size_t iy) {
    unsigned q = 0;
    for (unsigned b = 0; b < 2; ++b)
      for (unsigned a = 0; a < 2; ++a)
        if (open(m, ix + a, iy + b)) q |= 1u << (a + 2 * b);
    return q;
  };
  for (std::size_t iy = 1; iy + 2 < m.ny; ++iy)
    for (std::size_t ix = 1; ix + 2 < m.nx; ++ix) {
      const unsigned q = quarters(ix, iy);
      if (q == 0) continue;
      const std::size_t k = m.index(ix, iy);
      // Across a boundary half edge lies the other half of the same primary cell.
      std::uint16_t t = static_cast<std::uint16_t>(q | tgt_update);
      for (unsigned b = 0; b < 2; ++b) {
        if (q & (1u << (2 * b))) t |= 1u << (4 + b);
        if (q & (1u << (1 + 2 * b))) t |= 1u << (6 + b);
      }
      for (unsigned a = 0; a < 2; ++a) {
        if (q & (1u << a)) t |= 1u << (8 + a);
        if (q & (1u << (a + 2))) t |= 1u << (10 + a);
      }
      L.target[k] = t;
      // A slope along s keeps the open quarters' integral (so the scheme conservative) when the
      // open quarters come in pairs along s; the neighbours must have the same open part.
      std::uint8_t f = src_fluid;
      const bool pairs_s = ((q & 0x5) << 1) == (q & 0xA), pairs_y = ((q & 0x3) << 2) == (q & 0xC);
      auto same = [&](std::size_t x, std::size_t y) {
        return x >= 1 && y >= 1 && x + 2 < m.nx && y + 2 < m.ny && quarters(x, y) == q;
      };
      if (pairs_s && same(ix - 1, iy) && same(ix + 1, iy)) f |= src_slope_s;
      if (pairs_y && same(ix, iy - 1) && same(ix, iy + 1)) f |= src_slope_y;
      L.source[k] = f;
    }
}

}  // namespace

Model make_model(const Case& c, const Settings& s) {
  Model m;
  const Chute chute = c.chute_geometry();
  m.grid = make_grid(chute.length(), chute.width(), static_cast<std::size_t>(s.cells_s),
                     static_cast<std::size_t>(s.cells_y));
  m.nx = m.grid.ns() + 4;
  m.ny = m.grid.ny() + 4;
  m.one_dimensional = s.cells_y == 1;
  m.p = make_params(c, s);
  m.p.band_s = 1.0 / (2.0 * m.grid.ds * rest_strain_rate);
  m.p.band_y = 1.0 / (2.0 * m.grid.dy * rest_strain_rate);
  m.kind = cell_kinds(m, chute, c);
  m.b.assign(m.cells(), 0.0);
  m.retained.assign(m.cells(), 0);
  for (std::size_t iy = 2; iy + 2 < m.ny; ++iy)
    for (std::size_t ix = 2; ix + 2 < m.nx; ++ix) {
      const double sc = m.grid.s[ix - 2], yc = m.row_y(iy);
      if (m.kind[m.index(ix, iy)] == cell_solid && chute.has_dam() &&
          dam_mask_cell(chute, m.grid, m.grid.s[ix - 2], m.grid.y[iy - 2]))
        m.b[m.index(ix, iy)] = chute.dam().height;  // the footprint: a bed step of the dam's height
      m.retained[m.index(ix, iy)] = in_retained_region(c, sc, yc) ? 1 : 0;
    }
  fill_geometry(m.primary, m, chute, 1.5);
  fill_geometry(m.staggered, m, chute, 1.0);
  primary_flags(m);
  staggered_flags(m);
  if (chute.has_dam()) m.dam = make_dam(m, chute.dam().height);
  return m;
}

}  // namespace cf::sh
