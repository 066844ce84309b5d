#pragma once
// Neighbour search for polydisperse spheres: linked cells (cell size 2 r_max + skin) hashed
// into a table of about 2 N buckets, so the domain's extent costs nothing, searched a cell at a
// time with its half stencil (docs/dem.md); a half Verlet list of every pair closer than
// r_i + r_j + skin with the contact history moved over by the pairs' array indices (or their
// ids after a sort); the walls near each particle; a rebuild trigger on displacement.
#include "dem/system.hpp"

namespace cf::dem {

// The particle pairs (and their history). Without walls every particle checks every wall.
void build_neighbours(const Particles& p, NeighbourList& nl);
// The pairs and the walls within r + skin of each particle.
void build_neighbours(System& s);
// The walls' part of the rebuild test (the drift tests the displacements): other walls switched
// on, or the cap lifted by more than half the skin.
bool walls_stale(const NeighbourList& nl, const Walls& w);

// The particle-particle contacts of the list (entries touching), by the pair's ids.
ContactHistory contact_history(const Particles& p, const NeighbourList& nl);
// The same keyed by the particles' array indices (valid while their order is unchanged): the
// list's touching entries in row order; written into h, whose storage is reused.
void row_history(const NeighbourList& nl, std::size_t n, ContactHistory& h);
// The place of the contact of ids a and b in h (its history is stored as seen from the lower
// id); -1 if none.
int find_contact(const ContactHistory& h, int a, int b);
// The tangential spring of the contact of ids a and b as seen from a; nullptr if none.
const V3* find_spring(const ContactHistory& h, int a, int b, V3& out);

// Bits of NeighbourList::near_walls.
inline unsigned char wall_bit(int wall_id) { return static_cast<unsigned char>(1u << (-wall_id - 1)); }
// The walls switched on, as bits.
inline unsigned char enabled_walls(const Walls& w) {
  return static_cast<unsigned char>((w.surface ? wall_bit(wall_surface) : 0) |
                                    (w.side_walls ? wall_bit(wall_side_plus) | wall_bit(wall_side_minus) : 0) |
                                    (w.dam ? wall_bit(wall_dam) : 0) | (w.cap ? wall_bit(wall_cap) : 0));
}
// The walls particle i must check: those near it at the build, or all if the walls changed.
inline unsigned char walls_to_check(const NeighbourList& nl, const Walls& w, std::size_t i) {
  const unsigned char on = enabled_walls(w);
  return nl.near_walls.empty() || nl.reference_walls != on ? on : static_cast<unsigned char>(nl.near_walls[i] & on);
}

}  // namespace cf::dem
