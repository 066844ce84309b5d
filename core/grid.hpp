#pragma once
// The (s, y) grid of cell centres shared by the Savage-Hutter solver, geometry.nc and the
// comparison: cells_s cells over the chute length, cells_y across the width, centred on y = 0.
#include <cstddef>
#include <vector>

namespace cf {

struct Grid {
  std::vector<double> s, y;  // cell centres, m
  double ds = 0, dy = 0;     // cell sizes, m
  std::size_t ns() const { return s.size(); }
  std::size_t ny() const { return y.size(); }
};

inline Grid make_grid(double length, double width, std::size_t cells_s, std::size_t cells_y) {
  Grid g;
  g.ds = length / static_cast<double>(cells_s);
  g.dy = width / static_cast<double>(cells_y);
  for (std::size_t i = 0; i < cells_s; ++i) g.s.push_back((static_cast<double>(i) + 0.5) * g.ds);
  for (std::size_t j = 0; j < cells_y; ++j) g.y.push_back(-0.5 * width + (static_cast<double>(j) + 0.5) * g.dy);
  return g;
}

}  // namespace cf
