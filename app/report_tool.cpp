#include "app/report_tool.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <utility>
#include <vector>

#include "app/child.hpp"
#include "app/stamp.hpp"
#include "chuteflow_version.hpp"
#include "core/error.hpp"
#include "core/netcdf.hpp"

namespace cf::app {

std::filesystem::path report_script() {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("CHUTEFLOW_REPORT_SCRIPT")) candidates.emplace_back(env);
  candidates.push_back(self_exe().parent_path() / "../../scripts/report.py");
  candidates.emplace_back(CHUTEFLOW_SOURCE_DIR "/scripts/report.py");
  std::error_code ec;
  for (const auto& c : candidates)
    if (fs::is_regular_file(c, ec)) return fs::weakly_canonical(c, ec);
  throw InputError(
      fmt::format("the report script scripts/report.py was not found (looked at {}); set "
                  "CHUTEFLOW_REPORT_SCRIPT to its path",
                  candidates.back().string()));
}

void require_finished_file(const std::filesystem::path& file, std::string_view accept) {
  const nc::Reader r(file);
  if (r.status() == nc::status_running)
    throw InputError(fmt::format(
        "{}: its status is \"{}\": the run writing it has not finished (or was killed: rerun it, `dem "
        "--resume` continues a DEM){}",
        file.string(), nc::status_running, accept.empty() ? "" : fmt::format("; {} reads it anyway", accept)));
}

void check_report_inputs(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::vector<fs::path> present;
  const std::pair<const char*, std::string_view> outputs[] = {
      {"dem.nc", nc::title_dem}, {"sh.nc", nc::title_sh}, {"compare.nc", nc::title_compare}};
  // A run with only some files gets sections that say what they need; a directory with none is
  // no run.
  if (std::none_of(std::begin(outputs), std::end(outputs), [&](const auto& f) { return fs::exists(dir / f.first); }))
    throw InputError(
        fmt::format("report {}: no dem.nc, sh.nc or compare.nc in it (run `chuteflow paired CASE --out "
                    "{}` first, or give the directory of a run)",
                    dir.string(), dir.string()));
  // What the report writes must be able to go where it goes, before anything is replaced.
  if (fs::exists(dir / "report.html") && !fs::is_regular_file(dir / "report.html"))
    throw InputError(fmt::format("report {}: report.html is there but is not a file (move it away)", dir.string()));
  if (fs::exists(dir / "figures") && !fs::is_directory(dir / "figures"))
    throw InputError(fmt::format("report {}: figures is there but is not a directory (move it away)", dir.string()));
  for (const auto& [name, title] : outputs) {
    const auto f = dir / name;
    if (!std::filesystem::is_regular_file(f)) continue;
    present.push_back(f);
    // A file under another's name (dem.nc and sh.nc swapped): the sections would misread it.
    const std::string held = nc::Reader(f).att_text(nc::att_title);
    if (!held.empty() && held != title)
      throw InputError(
          fmt::format("{}: it holds \"{}\", not \"{}\"; give each file its own name", f.string(), held, title));
  }
  for (const auto& f : present) require_finished_file(f);
  const auto dem = dir / "dem.nc", sh = dir / "sh.nc";
  if (!std::filesystem::is_regular_file(dem) || !std::filesystem::is_regular_file(sh)) return;
  const nc::Reader d(dem), s(sh);
  StampRule rule = stamp_rule(Output::dem);
  rule.ignored_sections.push_back("dem");
  const std::string diff =
      stamp_difference(parse_stamp(s.att_text(nc::att_case)), parse_stamp(d.att_text(nc::att_case)),
                       parse_stamp(d.att_text(nc::att_case)), rule);
  if (!diff.empty())
    throw InputError(
        fmt::format("report {}: sh.nc and dem.nc are of different cases ({}); rerun `chuteflow paired` "
                    "with one case into this directory",
                    dir.string(), diff));
}

std::string report_python() {
  if (const char* env = std::getenv("CHUTEFLOW_PYTHON")) return env;
  return "/usr/bin/python3";
}

bool written_by_this_version(const std::filesystem::path& html) {
  std::ifstream in(html, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  // page.py write_html: <meta name='generator' content='...'> (HTML-escaped, the version text has
  // no character to escape).
  return head.find(fmt::format("<meta name='generator' content='{}'>", CHUTEFLOW_VERSION_TEXT)) != std::string::npos;
}

int run_report_script(const std::string& what, const std::filesystem::path& dir, const Log& log,
                      const std::atomic<bool>* stop) {
  const std::string py = report_python();
  if (!std::filesystem::exists(py))
    throw RunError(
        fmt::format("{} not found: the report needs Debian's python3 with matplotlib and netCDF4 "
                    "(scripts/install-deps installs them)",
                    py));
  if (what == "report") check_report_inputs(dir);
  std::vector<std::string> argv = {py, report_script().string(), what, dir.string()};
  if (log.verbosity == Verbosity::quiet) argv.push_back("--quiet");
  argv.insert(argv.end(), {"--generator", CHUTEFLOW_VERSION_TEXT});
  std::vector<Child> c = {spawn("report", argv)};
  const bool interrupted = wait_all(c, stop);
  return interrupted ? exit_interrupted : c[0].exit_code;
}

}  // namespace cf::app
