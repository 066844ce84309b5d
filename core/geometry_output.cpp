#include "core/geometry_output.hpp"

#include "core/netcdf_grid.hpp"

namespace cf {

signed char dam_mask_cell(const Chute& chute, const Grid& g, double s, double y) {
  // A cell belongs to the dam when the footprint covers any of it (above round-off), so a
  // dam thinner than a cell is never lost on a coarse grid.
  return chute.dam_cover(s - 0.5 * g.ds, s + 0.5 * g.ds, y - 0.5 * g.dy, y + 0.5 * g.dy) > 1e-9 ? 1 : 0;
}

void define_grid_coordinates(nc::Writer& w) {
  const int vs = w.var(nc::VarSpec{grid_nc::s, {}, false});
  const int vy = w.var(nc::VarSpec{grid_nc::y, {}, false});
  for (const nc::Var* v : {&grid_nc::X, &grid_nc::Z, &grid_nc::zeta}) w.var(nc::VarSpec{*v, {}, false});
  w.att(vs, "axis", "X");
  w.att(vy, "axis", "Y");
}

void put_grid_coordinates(nc::Writer& w, const Grid& grid, const Chute& chute) {
  std::vector<double> X, Z, zeta;
  for (double s : grid.s) {
    X.push_back(chute.X(s));
    Z.push_back(chute.Z(s));
    zeta.push_back(chute.zeta(s));
  }
  w.put(w.id(grid_nc::s.name), grid.s.data());
  w.put(w.id(grid_nc::y.name), grid.y.data());
  w.put(w.id(grid_nc::X.name), X.data());
  w.put(w.id(grid_nc::Z.name), Z.data());
  w.put(w.id(grid_nc::zeta.name), zeta.data());
}

void write_geometry(const Case& c, const Grid& grid, const std::filesystem::path& path) {
  const Chute chute = c.chute_geometry();
  nc::Writer w(path);
  w.dim(grid_nc::dim_s, grid.ns());
  w.dim(grid_nc::dim_y, grid.ny());
  define_grid_coordinates(w);
  const int vkappa = w.var(nc::VarSpec{grid_nc::kappa, {}, false});
  const int vmask = w.var(nc::VarSpec{grid_nc::dam_mask, {}, true});
  w.att(vmask, "flag_values", "0, 1");
  w.att(vmask, "flag_meanings", "open dam");
  w.standard_attributes(c, nc::title_geometry);
  w.att("inclination_deg", c.chute.inclination_deg);
  w.att("transition_radius", chute.radius());
  w.end_define();
  std::vector<double> kappa;
  for (double s : grid.s) kappa.push_back(chute.kappa(s));
  std::vector<signed char> mask;
  for (double y : grid.y)
    for (double s : grid.s) mask.push_back(dam_mask_cell(chute, grid, s, y));
  put_grid_coordinates(w, grid, chute);
  w.put(vkappa, kappa.data());
  w.put(vmask, mask.data());
  w.commit();
}

}  // namespace cf
