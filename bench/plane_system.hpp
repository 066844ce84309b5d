#pragma once
// Shared by the DEM benchmarks: the case's chute as one plane and a System on it, set up
// outside the timed steps.
#include <cstddef>

#include "app/full_case.hpp"
#include "core/chute.hpp"
#include "dem/release.hpp"
#include "dem/system.hpp"

namespace cf::dem::bench {

// `plane` (the caller's length, width, side walls) as a plane chute, with the case's dam if `dam`.
inline Chute plane_chute(const app::FullCase& fc, ChuteParams plane, bool dam) {
  plane.shape = ChuteShape::plane;
  DamParams d = fc.base.dam;
  d.present = dam;
  return Chute(plane, d, fc.base.cap);
}

// The case's model on `chute`: neighbour skin `skin`, `tile` particles per tile of the row pass
// and prefetch from row `prefetch_from` where given (> 0, >= 0); walls: the surface, the side
// walls and the dam where the chute has them, no cap, nothing removed at the end.
inline void setup(System& s, const app::FullCase& fc, const Chute& chute, double skin, long tile, long prefetch_from) {
  s.model = make_model(fc.base, fc.dem);
  s.nl.skin = skin;
  if (tile > 0) s.nl.tile = static_cast<std::size_t>(tile);
  if (prefetch_from >= 0) s.nl.prefetch_from = static_cast<std::size_t>(prefetch_from);
  s.walls.chute = &chute;
  s.walls.surface = true;
  s.walls.side_walls = chute.side_walls();
  s.walls.dam = chute.has_dam();
  s.walls.cap = false;
  s.walls.remove_at_end = false;
}

}  // namespace cf::dem::bench
