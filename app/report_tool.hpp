#pragma once
// The figure and HTML script (scripts/report.py, run by Debian's /usr/bin/python3 with
// matplotlib and netCDF4) and how `report`, `paired` and `sweep` call it.
#include <atomic>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/progress.hpp"

namespace cf::app {

// $CHUTEFLOW_REPORT_SCRIPT, else scripts/report.py next to the build tree (<exe>/../../), else
// in the source tree this binary was built from. InputError when none exists.
std::filesystem::path report_script();
// $CHUTEFLOW_PYTHON, else /usr/bin/python3.
std::string report_python();

// InputError if the netCDF file's `status` is "running" (its run has not finished, or was
// killed); `accept`, if given, names the option that reads it anyway.
void require_finished_file(const std::filesystem::path& file, std::string_view accept = {});
// Before the report of DIR: at least one of dem.nc, sh.nc, compare.nc, each holding what its
// name says (its title), none still "running", sh.nc of the case of dem.nc (the sections they
// share), and report.html and figures/ free to be written; InputError naming the problem.
void check_report_inputs(const std::filesystem::path& dir);

// Whether the page (report.html, summary.html) was written by this chuteflow: the generator
// the script puts in its head (page.py write_html) is this binary's --version text.
bool written_by_this_version(const std::filesystem::path& html);

// `report.py report DIR` or `report.py summary DIR`. Returns the script's exit code
// (130 when interrupted); throws RunError when it cannot start.
int run_report_script(const std::string& what, const std::filesystem::path& dir, const Log& log,
                      const std::atomic<bool>* stop);

}  // namespace cf::app
