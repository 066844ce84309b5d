// `chuteflow geometry [CASE] --out DIR`: write DIR/geometry.nc.
#include <fmt/format.h>

#include "app/commands.hpp"
#include "app/full_case.hpp"
#include "core/geometry_output.hpp"

namespace cf::app {

int run_geometry(const CommonArgs& a) {
  const FullCase fc = load_case(a.case_path, a.overrides);
  prepare_out_dir(a.out_dir);
  const auto path = std::filesystem::path(a.out_dir) / "geometry.nc";
  write_geometry(fc.base, sh_grid(fc), path);
  const RunOptions o = a.run_options();
  o.log.info("wrote {}", path.string());
  return 0;
}

}  // namespace cf::app
