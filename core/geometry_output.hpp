#pragma once
// `chuteflow geometry`: DIR/geometry.nc with the profile and the dam mask on the SH grid.
#include <filesystem>

#include "core/case.hpp"
#include "core/grid.hpp"
#include "core/netcdf.hpp"

namespace cf {

// Variables: s(s), y(y) m; X(s), Z(s) m (lab coordinates of the surface); zeta(s) rad;
// kappa(s) 1/m; dam_mask(y, s) (1 under the dam). Written atomically.
// 1 where the dam's footprint covers any part of the cell centred at (s, y).
signed char dam_mask_cell(const Chute& chute, const Grid& grid, double s, double y);

void write_geometry(const Case& c, const Grid& grid, const std::filesystem::path& path);

// The SH grid's coordinates, shared by geometry.nc, sh.nc and compare.nc: s(s) and y(y) (the
// axes, dimensions "s" and "y" defined by the caller), X(s), Z(s) of the surface in the lab
// frame and its inclination zeta(s). Define before end_define(), put after.
void define_grid_coordinates(nc::Writer& w);
void put_grid_coordinates(nc::Writer& w, const Grid& grid, const Chute& chute);

}  // namespace cf
