#pragma once
// The static part of a Savage-Hutter run: the grid with its ghost layers, what each cell is
// (fluid, solid wall or dam, outflow sink), the profile per column, the basal topography and
// its gradient on both grids of the staggered scheme, and the parameters of the physics.
//
// Storage: fields are flat arrays, y-major with s fastest, of nx = cells_s + 4 by
// ny = cells_y + 4 entries: two ghost layers around the cells. Primary storage index ix holds
// the cell centred at s = (ix - 1.5) ds; staggered index ix the corner point s = (ix - 1) ds,
// between primary ix and ix + 1 (the same in y). Layer 0 and nx - 1 are padding (always
// solid and empty); layer 1 and nx - 2 are the boundary: the top edge (ix = 1) is a wall, the
// end of the run-out (ix = nx - 2) a sink whose content leaves the chute (the outflow), the
// sides walls or sinks (no side walls: material falls off the sides). A one-dimensional run
// (cells_y = 1) always has walls at the sides.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/case.hpp"
#include "core/grid.hpp"
#include "savage_hutter/dam.hpp"
#include "savage_hutter/friction.hpp"
#include "savage_hutter/physics.hpp"
#include "savage_hutter/settings.hpp"

namespace cf::sh {

// Grids smaller than this run on one thread (a parallel region costs more than it saves).
inline constexpr std::size_t parallel_cells = 20000;

enum CellKind : std::uint8_t { cell_fluid = 0, cell_solid = 1, cell_sink = 2 };

struct Params {
  double dry_depth = 1e-4;
  FrictionLaw friction = Coulomb{};
  double cfl = 0.45;
  double bulk_density = 0;  // density x bulk_solid_fraction, kg/m3
  EarthPressureTable k;
  double band_s = 0, band_y = 0;  // 1 / (2 ds rest_strain_rate), across: physics.hpp passive_weight
  Limiter limiter = Limiter::minmod;
  Scheme scheme = Scheme::central_upwind;
};

// Flags of a cell as a source of the staggered update (bits) ...
inline constexpr std::uint8_t src_fluid = 1, src_slope_s = 2, src_slope_y = 4;
// ... and of a cell as its target: bits 0-3 quarter (a, b) non-solid (bit a + 2 b); bits 4-11
// the quarter across each boundary half edge non-solid: left (b = 0, 1), right (b = 0, 1),
// bottom (a = 0, 1), top (a = 0, 1); bit 12 the cell is updated at all.
inline constexpr std::uint16_t tgt_update = 1u << 12;

// Static data of one of the two grids (cell centres, or the staggered corners).
struct Layer {
  std::vector<Column> column;         // per storage column
  std::vector<std::uint8_t> source;   // src_* bits
  std::vector<std::uint16_t> target;  // quarter bits, tgt_update
};

struct Model {
  Grid grid;
  std::size_t nx = 0, ny = 0;  // storage dimensions
  bool one_dimensional = false;
  Params p;
  std::vector<std::uint8_t> kind;      // primary storage
  std::vector<double> b;               // primary storage: the bed, the dam's height on its footprint, m
  std::vector<std::uint8_t> retained;  // primary storage: in the shared retained region
  Layer primary, staggered;
  Dam dam;  // the footprint's faces (dam.hpp); empty without a dam
  std::size_t index(std::size_t ix, std::size_t iy) const { return iy * nx + ix; }
  std::size_t cells() const { return nx * ny; }
  // y of storage row iy at `offset` (1.5 cell centres, 1.0 staggered), computed so that mirror
  // rows get exactly opposite values (grid.y agrees to round-off): mirror symmetry to the bit.
  double row_y(std::size_t iy, double offset = 1.5) const {
    return (2.0 * (static_cast<double>(iy) - offset) - static_cast<double>(grid.ny())) * 0.5 * grid.dy;
  }
  double cell_area() const { return grid.ds * grid.dy; }
};

Model make_model(const Case& c, const Settings& s);

}  // namespace cf::sh
