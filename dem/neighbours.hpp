#pragma once
// Neighbour search for polydisperse spheres: linked cells (cell size 2 r_max + skin) hashed
// into a table of about 2 N buckets, so the domain's extent costs nothing; a Verlet list of
// every pair closer than r_i + r_j + skin; a rebuild trigger on displacement.
#include "dem/system.hpp"

namespace cf::dem {

void build_neighbours(const Particles& p, NeighbourList& nl);
// True when some active particle moved (or grew) by more than half the skin since the build.
bool neighbours_stale(const Particles& p, const NeighbourList& nl);

}  // namespace cf::dem
