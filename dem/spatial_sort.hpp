#pragma once
// Spatial sorting of the particle arrays: active particles in Morton (Z-curve) order of their
// cells, removed ones at the end, so neighbours are near in memory. The contact history goes
// along (the pairs by id into NeighbourList::pending, the wall slots with their particle);
// the list must be rebuilt before the next force evaluation.
#include <cstdint>
#include <vector>

#include "dem/system.hpp"

namespace cf::dem {

// Interleaves the low 21 bits of three cell indices.
std::uint64_t morton_key(std::uint32_t ix, std::uint32_t iy, std::uint32_t iz);
// Reorders s.p; returns the permutation (new index -> old index).
std::vector<int> sort_particles(System& s, double cell_size);

}  // namespace cf::dem
