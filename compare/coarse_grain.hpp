#pragma once
// Particles -> (s, y) cells of the SH grid (docs/physics.md §4; Weinhart et al. 2012).
//
// Per cell c (cell centre (s_c, y_c)), with phi_ic the per-particle normalised 2D kernel
// weight (compare/kernel.hpp) of particle i:
//   m_A      = sum_i m_i phi_ic                      mass per area, kg/m2
//   j_A      = sum_i m_i v_i phi_ic                  momentum per area (chute-frame v_i)
//   f_A      = sum_i F_i phi_ic                      base force per area = basal stress
//   n_A      = sum_i m_i n_i phi_ic                  first moment over depth
// and the n-resolved column: `layers` bins of thickness dn_c = extent 2 n_A / m_A / layers
// (the column of a uniform block of thickness H has 2 n_A / m_A = H), each particle's mass
// spread over n as a sphere's volume (mass below n = 0 goes to the first bin, above the top
// to the last):
//   M_ck = sum_i m_i phi_ic f_ik, P_ck = sum_i m_i v_i phi_ic f_ik, E_ck = sum_i m_i |v_i|^2 phi_ic f_ik.
// sum_k M_ck = m_A exactly, so depth averages from the profile equal the direct sums.
//
// All arrays over cells are indexed c = j * ns + i (y slowest, as (y, s) in the netCDF files).
// The work is parallel over s-columns of cells: each column gathers from the particles whose
// kernel box reaches it, so no two threads write the same cell.
#include <cstddef>
#include <span>
#include <vector>

#include "compare/kernel.hpp"
#include "core/chute.hpp"
#include "core/grid.hpp"

namespace cf::compare {

// One snapshot's particles in the chute frame (structure of arrays).
struct Particles {
  std::vector<double> s, y, n;                    // position, m
  std::vector<double> u, v, w;                    // velocity along s, y, n at the particle, m/s
  std::vector<double> mass, radius;               // kg, m
  std::vector<double> force_s, force_y, force_n;  // force from the chute surface, N
  std::size_t size() const { return s.size(); }
  void resize(std::size_t n);
};

// Reorder the particles by their cell of g (s-cell slowest, then y-cell; off the grid last), so
// that the sums below read the particles and write the cells in memory order. Sums over cells
// are the same to round-off in any order.
void sort_by_cell(const Grid& g, Particles& p);

// Lab-frame positions and velocities -> chute frame, exactly (Chute::to_chute at the particle,
// then the velocity's components in the local basis at the particle's own s). Writes s, y, n,
// u, v, w of `out` (resized to the input length).
void to_chute_frame(const Chute& chute, std::span<const double> x, std::span<const double> y, std::span<const double> z,
                    std::span<const double> vx, std::span<const double> vy, std::span<const double> vz, Particles& out);

// Per-particle kernel boxes and normalised weights on a grid, and the particles sorted by the
// s-cell of their box.
struct Weights {
  int half_s = 0, half_y = 0;  // box = (2 half_s + 1) x (2 half_y + 1) cells
  std::vector<int> i0, j0;     // first cell of each particle's box (may lie off the grid)
  std::vector<double> w;       // [p * box + a * (2 half_y + 1) + b], 1/m2, sums to 1/(ds dy)
  std::vector<int> order;      // particles sorted by box start i0
  std::vector<int> bin_start;  // order[bin_start[k] .. bin_start[k+1]) have i0 = k - 2 half_s - 1
  std::size_t box() const { return static_cast<std::size_t>((2 * half_s + 1) * (2 * half_y + 1)); }
};
void kernel_weights(const Grid& g, const KernelParams& k, const Particles& p, Weights& out);

struct ColumnSums {
  std::vector<double> mass, mom_s, mom_y, mom_n, force_s, force_y, force_n, mass_n;
  void resize(std::size_t cells);
};
void column_sums(const Grid& g, const Particles& p, const Weights& wt, ColumnSums& out);

struct LayerSums {
  std::size_t layers = 0;
  std::vector<double> thickness;                          // dn per cell, m (0: empty column)
  std::vector<double> mass, mom_s, mom_y, mom_n, energy;  // [c * layers + k], per area
  void resize(std::size_t cells, std::size_t layers);
};
// Bin thickness per cell: extent 2 (n_A / m_A) / layers (0 where m_A = 0).
void layer_thickness(const ColumnSums& cs, double extent, LayerSums& out);
void layer_sums(const Grid& g, const Particles& p, const Weights& wt, LayerSums& out);

// Set the OpenMP thread count (0 = all cores) for the coarse-graining.
void set_threads(long threads);

}  // namespace cf::compare
