#pragma once
// Synthetic particle sets with known coarse-grained fields, and dem.nc / sh.nc files written
// to the solvers' output contracts (docs/compare.md) with core's nc::Writer.
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "compare/coarse_grain.hpp"
#include "compare/fields.hpp"
#include "compare/settings.hpp"
#include "core/case.hpp"
#include "core/grid.hpp"

namespace cf::test {

// A block of particles on a lattice in the chute frame: spacing `a` in s and y, `an` in n,
// `layers` particle layers from n = an/2 up, over [s0, s1] x [y0, y1]. Velocity along s of a
// particle at height n: profile(n); w = v = 0. Base force on the bottom layer: the weight of
// the column above it (normal g cos zeta, tangential -g sin zeta along s), if `hydrostatic`.
struct Block {
  double s0, s1, y0, y1;
  double a, an;
  int layers;
  double diameter;
  double density = 2900.0;
  std::function<double(double)> profile = [](double) { return 0.0; };
  bool hydrostatic = false;
};
compare::Particles make_block(const Chute& chute, const Block& b);
// Solid fraction of the lattice block and its thickness (layers x an).
double block_solid_fraction(const Block& b);

// Lab-frame arrays of a particle set (the inverse of compare::to_chute_frame).
struct LabParticles {
  std::vector<double> x, y, z, u, v, w, mass, diameter, fs, fy, fn;
};
LabParticles to_lab(const Chute& chute, const compare::Particles& p);

// The compare module's chain on one particle set (docs/physics.md §4): kernel weights, column
// and layer sums, the DEM fields for bulk density `density` x `nu_b`.
struct CoarseFields {
  compare::ColumnSums cs;
  compare::LayerSums ls;
  compare::DemFields f;
};
CoarseFields coarse_grain(const Grid& g, const Chute& chute, const compare::Particles& p, const compare::Settings& s,
                          double density = 2900.0, double nu_b = 0.6);

// dem.nc with every snapshot of the same particles (the same count); `omit` leaves out
// variables (to test the contract check).
void write_dem_nc(const std::filesystem::path& path, const Case& c, const std::vector<double>& times,
                  const std::vector<LabParticles>& snapshots, const std::set<std::string>& omit = {});

// sh.nc on grid g with fields per time, each [j * ns + i].
struct ShRecord {
  std::vector<double> h, u, v;
};
void write_sh_nc(const std::filesystem::path& path, const Case& c, const Grid& g, const std::vector<double>& times,
                 const std::vector<ShRecord>& records);

}  // namespace cf::test
