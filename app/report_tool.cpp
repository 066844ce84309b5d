#include "app/report_tool.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <vector>

#include "app/child.hpp"
#include "core/error.hpp"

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

std::string report_python() {
  if (const char* env = std::getenv("CHUTEFLOW_PYTHON")) return env;
  return "/usr/bin/python3";
}

int run_report_script(const std::string& what, const std::filesystem::path& dir, const Log& log,
                      const std::atomic<bool>* stop) {
  const std::string py = report_python();
  if (!std::filesystem::exists(py))
    throw RunError(
        fmt::format("{} not found: the report needs Debian's python3 with matplotlib and netCDF4 "
                    "(scripts/install-deps installs them)",
                    py));
  std::vector<std::string> argv = {py, report_script().string(), what, dir.string()};
  if (log.verbosity == Verbosity::quiet) argv.push_back("--quiet");
  std::vector<Child> c = {spawn("report", argv)};
  const bool interrupted = wait_all(c, stop);
  return interrupted ? exit_interrupted : c[0].exit_code;
}

}  // namespace cf::app
