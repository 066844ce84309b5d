#pragma once
// DIR/dem.nc (the contract of the DEM issue; docs/dem.md): dimensions time (unlimited) and
// particle; per-particle fields in float32; scalars per time; VTK files on request.
#include <filesystem>
#include <memory>
#include <vector>

#include "core/case.hpp"
#include "core/netcdf.hpp"
#include "dem/system.hpp"

namespace cf::dem {

struct Scalars {
  double kinetic_energy = 0, mass_on_chute = 0, mass_retained = 0, front_s = 0;
  Vec3 dam_force{};  // (s, y, n) at the dam's upstream face, N
};
// Kinetic energy (translation and rotation) of the active particles, their mass, the mass in
// the retained region slower than rest_speed, the largest s of an active particle, and the
// force on the dam.
Scalars scalars(const System& s, const Case& c);
// The force the particles exert on the dam at the last force evaluation: minus the sum of the
// dam's contact forces on them, in the chute frame (s, y, n) at the dam's upstream face, N.
Vec3 force_on_dam(const System& s);

struct DemOutput {
  std::unique_ptr<nc::Writer> writer;
  std::vector<float> buffer;
  std::vector<int> ibuffer;
  std::vector<signed char> bbuffer;
};

// A new dem.nc (static fields written), or the existing one continued (resume).
DemOutput open_output(const std::filesystem::path& path, const Case& c, const System& s, bool append,
                      const std::string& note);
// Writes the record and returns its scalars.
Scalars write_record(DemOutput& out, std::size_t record, const System& s, const Case& c);
// The largest speed of an active particle, m/s (0 with none).
double max_speed(const Particles& p);
// VTK XML unstructured grid of the active particles: DIR/vtk/dem_NNNN.vtu; the collection
// DIR/dem.pvd lists the records 0..records-1 at their times.
void write_vtk(const std::filesystem::path& dir, std::size_t record, const System& s);
void write_pvd(const std::filesystem::path& dir, const std::vector<double>& times);

}  // namespace cf::dem
