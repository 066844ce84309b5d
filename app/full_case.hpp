#pragma once
// A case with every solver section read: what each command of the CLI works on.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "compare/settings.hpp"
#include "core/case.hpp"
#include "core/case_keys.hpp"
#include "core/grid.hpp"
#include "dem/settings.hpp"
#include "savage_hutter/settings.hpp"

namespace cf::app {

struct FullCase {
  Case base;
  dem::Settings dem;
  sh::Settings sh;
  compare::Settings compare;
};

// CASE empty: the embedded default case. Throws InputError on bad input.
FullCase load_case(const std::string& case_path, const std::vector<std::string>& overrides);
// Read every solver section of an already parsed case (e.g. one stored in an output file).
FullCase complete_case(Case c);
Grid sh_grid(const FullCase& fc);
// Memory a run needs, estimated from the case before anything is allocated, bytes: the DEM's
// particle arrays and neighbour list, the Savage-Hutter grid's fields.
struct MemoryEstimate {
  double dem = 0, sh = 0;
};
MemoryEstimate memory_estimate(const FullCase& fc);
// Physical memory of the machine (or of the cgroup the process runs in), bytes.
double machine_memory();

// The key tables of every section (core/keys.hpp), top level first, in the order of the docs.
std::span<const KeyTable* const> key_tables();

// The keys of a case fragment (TOML sections of keys, such as closure.toml's [sh]) as
// `section.key=value` overrides (`--with FILE`); InputError naming the file.
std::vector<std::string> fragment_overrides(const std::string& file);

}  // namespace cf::app
