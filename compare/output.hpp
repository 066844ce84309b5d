#pragma once
// compare.nc: definition and one record per comparison time (the contract names of the issue;
// docs/compare.md lists every variable).
#include <span>
#include <vector>

#include "compare/fields.hpp"
#include "core/case.hpp"
#include "core/grid.hpp"
#include "core/netcdf.hpp"

namespace cf::compare {

// Side-view profiles at the stations, [station * layers + k].
struct Profiles {
  std::size_t stations = 0, layers = 0;
  std::vector<double> u, density, n;
};
// The column of the cell nearest to (s, 0) for each station.
std::vector<std::size_t> station_cells(const Grid& g, std::span<const double> stations);
void station_profiles(const LayerSums& ls, std::span<const std::size_t> cells, Profiles& out);

struct Record {
  double time = 0;
  const DemFields* dem = nullptr;
  const ShFields* sh = nullptr;
  const Discrepancy* disc = nullptr;
  double mass_retained_dem = 0, mass_retained_sh = 0, front_s_dem = 0, front_s_sh = 0, mass_dem = 0;
  const Profiles* profiles = nullptr;
};

void define_output(nc::Writer& w, const Case& c, const Grid& g, const Chute& chute, std::span<const double> stations,
                   std::size_t layers);
void write_record(nc::Writer& w, std::size_t k, const Grid& g, const Record& r);
void write_metrics(nc::Writer& w, const DepositMetrics& m, double final_time);

}  // namespace cf::compare
