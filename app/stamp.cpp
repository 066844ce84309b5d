#include "app/stamp.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "app/full_case.hpp"
#include "core/netcdf.hpp"

namespace cf::app {

namespace {

bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

bool is_number(const TomlValue& v) { return v.is_integer() || v.is_floating(); }
double number(const TomlValue& v) { return v.is_integer() ? static_cast<double>(v.as_integer()) : v.as_floating(); }

// Equality of TOML values with numbers compared as doubles: 15 significant digits are stored,
// so a relative 1e-12 separates a changed value from a round trip through text.
bool value_equal(const TomlValue& a, const TomlValue& b) {
  if (is_number(a) && is_number(b)) {
    const double x = number(a), y = number(b);
    return x == y || std::abs(x - y) <= 1e-12 * std::max(std::abs(x), std::abs(y));
  }
  if (a.is_array() && b.is_array()) {
    const auto &p = a.as_array(), &q = b.as_array();
    if (p.size() != q.size()) return false;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!value_equal(p[i], q[i])) return false;
    return true;
  }
  if (a.is_table() && b.is_table()) {
    const auto &p = a.as_table(), &q = b.as_table();
    if (p.size() != q.size()) return false;
    for (const auto& [k, v] : p) {
      const auto it = q.find(k);
      if (it == q.end() || !value_equal(v, it->second)) return false;
    }
    return true;
  }
  return a == b;
}

const TomlValue* find(const TomlValue& t, const std::string& k) {
  if (!t.is_table()) return nullptr;
  const auto it = t.as_table().find(k);
  return it == t.as_table().end() ? nullptr : &it->second;
}

// A table with the ignored keys of `section` removed ("" = top level).
TomlTable without_ignored(const TomlValue& t, const std::string& section, const StampRule& rule) {
  TomlTable out;
  if (!t.is_table()) return out;
  for (const auto& [k, v] : t.as_table()) {
    const std::string full = section.empty() ? k : section + "." + k;
    if (!contains(rule.ignored_keys, full)) out[k] = v;
  }
  return out;
}

std::string section_difference(const std::string& name, const TomlValue* stored, const TomlValue* resolved,
                               const TomlValue* raw, const StampRule& rule) {
  if (resolved) {
    const TomlTable a = stored ? without_ignored(*stored, name, rule) : TomlTable{};
    const TomlTable b = without_ignored(*resolved, name, rule);
    for (const auto& [k, v] : b) {
      const auto it = a.find(k);
      if (it == a.end()) return fmt::format("{}.{} = {} (not in the output)", name, k, toml_text(v));
      if (!value_equal(it->second, v))
        return fmt::format("{}.{} = {} (the output has {})", name, k, toml_text(v), toml_text(it->second));
    }
    for (const auto& [k, v] : a)
      if (!b.count(k)) return fmt::format("{}.{} = {} in the output, not in the case", name, k, toml_text(v));
    return "";
  }
  if (raw && raw->is_table()) {  // a section this binary does not resolve: the keys given
    for (const auto& [k, v] : without_ignored(*raw, name, rule)) {
      const TomlValue* s = stored ? find(*stored, k) : nullptr;
      if (!s) return fmt::format("{}.{} = {} (not in the output)", name, k, toml_text(v));
      if (!value_equal(*s, v))
        return fmt::format("{}.{} = {} (the output has {})", name, k, toml_text(v), toml_text(*s));
    }
  }
  return "";
}

}  // namespace

StampRule stamp_rule(Output o) {
  StampRule r;
  r.ignored_keys = full_names_without_effect(key_tables());
  if (o == Output::dem) r.ignored_sections = {"sh", "compare"};
  if (o == Output::sh) r.ignored_sections = {"dem", "compare"};
  // compare.nc stores the shared sections and [compare] (it reads the case from dem.nc); the
  // solvers' sections are covered by the stamps of dem.nc and sh.nc, which must be older.
  if (o == Output::compare) r.ignored_sections = {"dem", "sh"};
  return r;
}

StampRule prefix_stamp_rule(Output o) {
  StampRule r = stamp_rule(o);
  r.ignored_keys.push_back("output.end_time");
  return r;
}

TomlValue parse_stamp(std::string_view text) {
  try {
    return parse_toml(text, "case attribute");  // nesting bounded before the parser recurses
  } catch (const std::exception&) {
    return TomlValue(TomlTable{});
  }
}

std::string stamp_difference(const TomlValue& stored, const TomlValue& current_resolved, const TomlValue& current_raw,
                             const StampRule& rule) {
  // Top-level values first (name, description: ignored by default).
  const TomlTable top_a = without_ignored(stored, "", rule), top_b = without_ignored(current_resolved, "", rule);
  for (const auto& [k, v] : top_b)
    if (!v.is_table() && (!top_a.count(k) || !value_equal(top_a.at(k), v)))
      return fmt::format("{} = {} differs", k, toml_text(v));
  for (const auto& [k, v] : top_a)
    if (!v.is_table() && !top_b.count(k)) return fmt::format("{} is in the output, not in the case", k);
  // Sections: the union of those in the output, the resolved case and the raw case.
  std::vector<std::string> sections;
  for (const TomlValue* t : {&stored, &current_resolved, &current_raw})
    if (t->is_table())
      for (const auto& [k, v] : t->as_table())
        if (v.is_table() && !contains(sections, k)) sections.push_back(k);
  for (const auto& name : sections) {
    if (contains(rule.ignored_sections, name)) continue;
    const TomlValue* s = find(stored, name);
    const TomlValue* r = find(current_resolved, name);
    const TomlValue* w = find(current_raw, name);
    if (!r && !w) {
      if (name == "dam") return "the output has a [dam], the case has none";
      continue;  // resolved by the writer only, all at defaults here
    }
    const std::string d = section_difference(name, s, r, w, rule);
    if (!d.empty()) return d;
  }
  return "";
}

bool stamp_matches(const TomlValue& stored, const TomlValue& current_resolved, const TomlValue& current_raw,
                   const StampRule& rule) {
  return stamp_difference(stored, current_resolved, current_raw, rule).empty();
}

OutputState inspect_output(const std::filesystem::path& file, Output kind, const TomlValue& current_resolved,
                           const TomlValue& current_raw, double end_time) {
  OutputState st;
  std::error_code ec;
  st.exists = std::filesystem::is_regular_file(file, ec);
  if (!st.exists) {
    st.why = "not there";
    return st;
  }
  try {
    nc::Reader r(file);
    const std::string d =
        stamp_difference(parse_stamp(r.att_text("case")), current_resolved, current_raw, stamp_rule(kind));
    st.matches = d.empty();
    if (!st.matches) st.why = "made from another case: " + d;
    if (r.has_var("time") && r.dim("time") > 0) {
      const std::size_t n = r.dim("time");
      const double last = r.get_double("time", {n - 1}, {1}).front();
      // The last record is at end_time to within a solver step (the DEM writes at the step
      // nearest an output time): 1 ms, far above one DEM step (~3e-5 s) and below any output
      // interval one would use. compare.nc covers the times common to both inputs, which were
      // checked themselves. A solver that ended at rest (output.stop_at_rest) before end_time is
      // complete too: run again, it would stop at the same record.
      const bool ended_at_rest =
          r.att_text(nc::att_stop_reason) == nc::stop_at_rest && r.status() == nc::status_complete;
      st.complete = kind == Output::compare || last >= end_time - completion_tolerance || ended_at_rest;
      if (!st.complete && st.matches) st.why = fmt::format("incomplete: ends at t = {} s of {} s", last, end_time);
    } else if (st.matches) {
      st.why = "has no time records";
    }
  } catch (const std::exception& e) {
    st.why = std::string("unreadable: ") + e.what();
  }
  return st;
}

}  // namespace cf::app
