#pragma once
// The TOML value type of case files: toml11 with ordered (std::map) tables, so the resolved
// case prints in a deterministic order.
#include <map>
#include <sstream>
#include <string>
#include <toml.hpp>
#include <vector>

namespace cf {
using TomlValue = toml::basic_value<toml::discard_comments, std::map, std::vector>;
using TomlTable = TomlValue::table_type;

// One value as TOML text (a --set right-hand side, a value in a message); 15 significant digits.
inline std::string toml_text(const TomlValue& v) {
  std::ostringstream os;
  os << toml::format(v, 0, 15);
  std::string s = os.str();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}
}  // namespace cf
