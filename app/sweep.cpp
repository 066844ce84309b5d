#include "app/sweep.hpp"

#include <fmt/format.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <thread>

#include "app/child.hpp"
#include "app/commands.hpp"
#include "app/full_case.hpp"
#include "app/paired.hpp"
#include "app/report_tool.hpp"
#include "app/summary.hpp"
#include "core/error.hpp"
#include "core/netcdf.hpp"
#include "core/toml_value.hpp"

namespace cf::app {

namespace fs = std::filesystem;

namespace {

// Nested tables flatten to dotted keys: [set.dem] threads = 1 -> "dem.threads".
void flatten(const TomlValue& t, const std::string& prefix, std::vector<std::pair<std::string, TomlValue>>& out) {
  for (const auto& [k, v] : t.as_table()) {
    const std::string key = prefix.empty() ? k : prefix + "." + k;
    if (v.is_table())
      flatten(v, key, out);
    else
      out.emplace_back(key, v);
  }
}

[[noreturn]] void fail(const fs::path& src, const std::string& what) {
  throw InputError(fmt::format("{}: {}", src.string(), what));
}

std::vector<std::vector<std::size_t>> combinations(const std::vector<std::size_t>& sizes, bool zip) {
  std::vector<std::vector<std::size_t>> out;
  if (zip) {
    for (std::size_t i = 0; i < sizes.front(); ++i) out.emplace_back(sizes.size(), i);
    return out;
  }
  std::vector<std::size_t> idx(sizes.size(), 0);
  for (;;) {
    out.push_back(idx);
    std::size_t d = sizes.size();
    while (d > 0 && ++idx[d - 1] == sizes[d - 1]) idx[--d] = 0;
    if (d == 0) return out;
  }
}

}  // namespace

std::string name_part(std::string_view text) {
  std::string s;
  for (char ch : text) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '.' ||
                    ch == '+' || ch == '-';
    if (ch == '"') continue;
    s += ok ? ch : '_';
  }
  return s;
}

Sweep parse_sweep(std::string_view text, const fs::path& source) {
  TomlValue root;
  root = parse_toml(text, source.string());  // InputError: not TOML, or nested too deep
  Sweep s;
  s.source = source;
  for (const auto& [k, v] : root.as_table())
    if (k != "base" && k != "sweep" && k != "set")
      fail(source,
           fmt::format("unknown key '{}'; a sweep file has base, [sweep] (mode, [sweep.parameters]), [set]{}", k,
                       root.contains("sweep") ? ""
                                              : " (this looks like a case file: run it with `chuteflow "
                                                "paired CASE`, or name it as the sweep's base)"));
  if (root.contains("base")) {
    if (!root.at("base").is_string()) fail(source, "base: expected a string, the path of a case file");
    fs::path b = root.at("base").as_string().str;
    if (b.is_relative()) b = source.parent_path() / b;
    if (!fs::is_regular_file(b)) fail(source, fmt::format("base = \"{}\": no such case file", b.string()));
    s.base = b;
  }
  if (!root.contains("sweep") || !root.at("sweep").is_table()) fail(source, "missing the [sweep] table");
  const TomlValue& sw = root.at("sweep");
  for (const auto& [k, v] : sw.as_table())
    if (k != "mode" && k != "parameters")
      fail(source, fmt::format("sweep.{}: unknown key; known: mode, parameters", k));
  s.mode = sw.contains("mode") && sw.at("mode").is_string() ? sw.at("mode").as_string().str : "";
  if (!sw.contains("mode")) s.mode = "product";
  if (s.mode != "product" && s.mode != "zip")
    fail(source, fmt::format("sweep.mode = {}: allowed \"product\" or \"zip\"", toml_text(sw.at("mode"))));
  if (!sw.contains("parameters") || !sw.at("parameters").is_table())
    fail(source, "missing [sweep.parameters]: case keys mapped to lists, e.g. \"dam.height\" = [0.02, 0.04]");
  std::vector<std::pair<std::string, TomlValue>> params, fixed;
  flatten(sw.at("parameters"), "", params);
  if (params.empty()) fail(source, "[sweep.parameters] is empty: give at least one case key with a list of values");
  std::vector<std::size_t> sizes;
  for (const auto& [k, v] : params) {
    if (!v.is_array())
      fail(source, fmt::format("sweep.parameters.\"{}\" = {}: expected a list of values", k, toml_text(v)));
    if (v.as_array().empty()) fail(source, fmt::format("sweep.parameters.\"{}\" is an empty list", k));
    std::vector<std::string> seen;
    for (const auto& x : v.as_array()) {
      std::string t = toml_text(x);
      if (std::find(seen.begin(), seen.end(), t) != seen.end())
        fail(source, fmt::format("sweep.parameters.\"{}\" lists {} twice: each value is one run", k, t));
      seen.push_back(std::move(t));
    }
    s.keys.push_back(k);
    sizes.push_back(v.as_array().size());
  }
  if (s.mode == "zip")
    for (std::size_t i = 1; i < sizes.size(); ++i)
      if (sizes[i] != sizes[0])
        fail(source,
             fmt::format("mode \"zip\": sweep.parameters.\"{}\" has {} values, \"{}\" has {}; they must be equal",
                         s.keys[i], sizes[i], s.keys[0], sizes[0]));
  if (root.contains("set")) {
    if (!root.at("set").is_table()) fail(source, "set: expected a table of case keys and values");
    flatten(root.at("set"), "", fixed);
  }
  const auto combos = combinations(sizes, s.mode == "zip");
  const int width = combos.size() < 100 ? 2 : combos.size() < 1000 ? 3 : 4;
  for (std::size_t r = 0; r < combos.size(); ++r) {
    SweepRun run;
    run.name = fmt::format("{:0{}}", r + 1, width);
    for (const auto& [k, v] : fixed) run.overrides.push_back(k + "=" + toml_text(v));
    for (std::size_t p = 0; p < params.size(); ++p) {
      const std::string value = toml_text(params[p].second.as_array()[combos[r][p]]);
      run.values.emplace_back(params[p].first, value);
      run.overrides.push_back(params[p].first + "=" + value);
      run.name += "_" + name_part(params[p].first) + "=" + name_part(value);
    }
    s.runs.push_back(std::move(run));
  }
  return s;
}

Sweep read_sweep_file(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the sweep file", path.string()));
  std::ostringstream os;
  os << in.rdbuf();
  return parse_sweep(os.str(), path);
}

void validate_sweep(const Sweep& s, const std::vector<std::string>& cli_overrides) {
  for (const auto& o : cli_overrides) {
    const std::string key = override_key(o);
    if (std::find(s.keys.begin(), s.keys.end(), key) != s.keys.end())
      throw InputError(
          fmt::format("{}: --set {}: the sweep varies {} ([sweep.parameters]); a --set would give every "
                      "run the same value under its swept name. Drop the --set, or the key from the "
                      "sweep file",
                      s.source.string(), o, key));
  }
  for (const auto& run : s.runs) {
    std::vector<std::string> ov = run.overrides;
    ov.insert(ov.end(), cli_overrides.begin(), cli_overrides.end());
    try {
      load_case(s.base.string(), ov);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: run {}: {}", s.source.string(), run.name, e.what()));
    }
  }
}

SweepSlots sweep_slots(int cores, std::size_t runs, long dem_threads_requested, int jobs_requested) {
  SweepSlots sl;
  cores = std::max(cores, 1);
  const int n = static_cast<int>(std::max<std::size_t>(runs, 1));
  if (jobs_requested > 0) {
    sl.jobs = std::min(jobs_requested, n);
    sl.dem_threads = dem_threads_requested > 0 ? static_cast<int>(dem_threads_requested) : std::max(1, cores / sl.jobs);
  } else if (dem_threads_requested > 0) {
    sl.dem_threads = static_cast<int>(dem_threads_requested);
    sl.jobs = std::clamp(cores / sl.dem_threads, 1, n);
  } else {
    sl.jobs = std::min(cores, n);  // one DEM thread per run scales better than threads per run
    sl.dem_threads = std::max(1, cores / sl.jobs);
  }
  return sl;
}

int usable_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace cf::app
