// `chuteflow report` on small synthetic files with the contract names (make_fixture.py):
// eleven sections and every figure; missing files or variables give sections that say so.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/cli.hpp"
#include "tests/support/files.hpp"

namespace fs = std::filesystem;

namespace {

using Result = cf::test::CliResult;
using cf::test::run_shell;

fs::path fixture(const std::string& name, const std::string& args = "") {
  const fs::path d = cf::test::fresh_dir("report_" + name);
  const Result r =
      run_shell("/usr/bin/python3 " CHUTEFLOW_SOURCE_DIR "/tests/app/make_fixture.py " + d.string() + " " + args);
  EXPECT_EQ(r.code, 0) << r.out;
  return d;
}

using cf::test::read_text;

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

}  // namespace

TEST(Report, ElevenSectionsWithEmbeddedFigures) {
  const fs::path d = fixture("full");
  const Result r = run_shell(std::string(CHUTEFLOW_EXE) + " report -q " + d.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("report.html"), std::string::npos);
  const std::string html = read_text(d / "report.html");
  EXPECT_EQ(count(html, "<h2>"), 11);
  for (const char* s : {"1. The case", "2. Particles and depth", "3. Froude number", "4. Discrepancy and breakdown",
                        "5. Centre-line profiles", "6. Velocity over depth", "7. Time series", "8. Deposits",
                        "9. Impact on the dam", "10. Rheology or depth-averaging?", "11. Metrics"})
    EXPECT_NE(html.find(s), std::string::npos) << s;
  // Self-contained: every figure embedded, and the same figures as files.
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(d / "figures")) pngs += e.path().extension() == ".png";
  EXPECT_GE(pngs, 11);
  EXPECT_EQ(count(html, "src=\"data:image/png;base64,"), pngs);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  // Nothing is missing but the run times (no paired run made these files).
  EXPECT_EQ(count(html, "class=missing"), 1) << html.substr(0, 2000);
  // The paper's case: the experiment's 17.5 % and the metrics of both models side by side.
  EXPECT_NE(html.find("runout"), std::string::npos);
  EXPECT_NE(html.find("1.76"), std::string::npos);
  // The force on the dam of both models (the fixture's DEM peaks at 11.7 N, the SH at 9.34 N).
  EXPECT_NE(html.find("11.7 N at t = 0.84 s"), std::string::npos);
  EXPECT_NE(html.find("9.34 N at t = 0.84 s"), std::string::npos);
  fs::remove_all(d);
}

TEST(Report, MissingFilesAndVariablesGiveSectionsThatSaySo) {
  const fs::path d = fixture("partial", "--without dem.nc --drop profile_u breakdown X Z sh.dam_force_s");
  Result r = run_shell(std::string(CHUTEFLOW_EXE) + " report -q " + d.string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::string html = read_text(d / "report.html");
  EXPECT_EQ(count(html, "<h2>"), 11);
  EXPECT_NE(html.find("Not found in"), std::string::npos);
  EXPECT_NE(html.find("dem.nc"), std::string::npos);
  EXPECT_NE(html.find("profile_u in compare.nc"), std::string::npos);
  EXPECT_NE(html.find("breakdown in compare.nc"), std::string::npos);
  EXPECT_NE(html.find("sh.nc has no dam_force_s"), std::string::npos);  // until the SH writes it
  // A directory with none of the three files is not a run: exit 2, the directory and the files
  // named, nothing written.
  const fs::path e = d / "empty";
  fs::create_directories(e);
  r = run_shell(std::string(CHUTEFLOW_EXE) + " report -q " + e.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(e.string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no dem.nc, sh.nc or compare.nc"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(e / "report.html"));
  // dem.nc and sh.nc swapped: each file's title says what it holds; exit 2, nothing written.
  const fs::path w = d / "swapped";
  fs::create_directories(w);
  fs::copy_file(d / "sh.nc", w / "dem.nc");
  fs::copy_file(d / "compare.nc", w / "compare.nc");
  r = run_shell(std::string(CHUTEFLOW_EXE) + " report -q " + w.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("holds \"chuteflow Savage-Hutter simulation\", not \"chuteflow DEM simulation\""),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(w / "report.html"));
  // Only sh.nc: a report, its DEM and comparison sections saying what they need.
  fs::copy_file(d / "sh.nc", e / "sh.nc");
  r = run_shell(std::string(CHUTEFLOW_EXE) + " report -q " + e.string());
  ASSERT_EQ(r.code, 0) << r.out;
  html = read_text(e / "report.html");
  EXPECT_EQ(count(html, "<h2>"), 11);
  EXPECT_GE(count(html, "is missing"), 8);
  // Not a directory: exit 2.
  EXPECT_EQ(run_shell(std::string(CHUTEFLOW_EXE) + " report " + (d / "sh.nc").string()).code, 2);
  fs::remove_all(d);
}
