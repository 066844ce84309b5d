#pragma once
// `chuteflow compare`: depth-averaged DEM fields on the SH grid, breakdown indicators and
// discrepancy metrics (issue: comparison).
#include <filesystem>
#include <string>
#include <vector>

#include "core/run_options.hpp"

namespace cf::compare {

// Reads dem_nc and sh_nc (the case stored in them, [compare] settings overridable with
// `overrides`), writes out_nc. InputError for mismatched or incomplete inputs.
void run(const std::filesystem::path& dem_nc, const std::filesystem::path& sh_nc, const std::filesystem::path& out_nc,
         const std::vector<std::string>& overrides, const RunOptions& o);

}  // namespace cf::compare
