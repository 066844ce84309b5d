#pragma once
// The TOML value type of case files: toml11 with ordered (std::map) tables, so the resolved
// case prints in a deterministic order.
#include <map>
#include <toml.hpp>
#include <vector>

namespace cf {
using TomlValue = toml::basic_value<toml::discard_comments, std::map, std::vector>;
using TomlTable = TomlValue::table_type;
}  // namespace cf
