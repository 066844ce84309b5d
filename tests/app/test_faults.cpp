// Faults at run time (issue 25, items 1, 4, 6, 8, 11) with the real binary on a tiny case: a
// full disk exits 3 with a message and no temporary; one writer per run directory (a lock
// naming its owner, a stale one taken over) and no orphan solver after `paired` is killed;
// temporaries of dead processes cleaned by the next run; broken or mismatched inputs exit 2;
// the `status` attribute of files in progress, read by compare, report and paired.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netcdf.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/full_case.hpp"
#include "app/paired.hpp"
#include "app/run_lock.hpp"
#include "core/error.hpp"
#include "core/netcdf.hpp"
#include "core/netcdf_dem.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/files.hpp"

namespace fs = std::filesystem;

namespace {

using cf::test::fresh_dir;

using Result = cf::test::CliResult;
Result run(const std::string& args) { return cf::test::run_cli(args); }

const std::string tiny =
    " --set output.end_time=0.02 --set release.particles=20 --set sh.cells_s=64 --set sh.cells_y=16";

using cf::test::read_text;

std::vector<std::string> temporaries(const fs::path& d) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(d, ec))
    if (e.path().filename().string().find(".tmp") != std::string::npos) out.push_back(e.path().string());
  return out;
}

// A pid that is certainly not running: a child that has exited and been reaped.
long dead_pid() {
  const pid_t p = ::fork();
  if (p == 0) ::_exit(0);
  ::waitpid(p, nullptr, 0);
  return p;
}

// `chuteflow ARGS` in the background, output to `log`.
pid_t start(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv = {CHUTEFLOW_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t p = ::fork();
  if (p == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    std::vector<char*> a;
    for (auto& s : argv) a.push_back(s.data());
    a.push_back(nullptr);
    ::execv(a[0], a.data());
    ::_exit(127);
  }
  return p;
}

bool gone(pid_t pid) {  // not running (a zombie nobody reaps counts as gone)
  if (::kill(pid, 0) != 0) return true;
  const std::string stat = read_text(fs::path("/proc") / std::to_string(pid) / "stat");
  const auto close = stat.rfind(')');
  return close == std::string::npos || stat.size() < close + 3 || stat[close + 2] == 'Z';
}

template <class F>
bool wait_for(F&& done, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return done();
}

// The children of `parent` (from /proc).
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = read_text(e.path() / "stat");
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 2));
    char state = 0;
    long ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) out.push_back(std::stoi(name));
  }
  return out;
}

void set_global_text(const fs::path& file, const char* name, const std::string& value) {
  int ncid = -1;
  ASSERT_EQ(nc_open(file.c_str(), NC_WRITE, &ncid), NC_NOERR);
  nc_redef(ncid);
  ASSERT_EQ(nc_put_att_text(ncid, NC_GLOBAL, name, value.size(), value.data()), NC_NOERR);
  nc_close(ncid);
}

std::string global_text(const fs::path& file, const char* name) {
  const cf::nc::Reader r(file);
  return r.att_text(name);
}

// Tiny dem.nc and sh.nc of the default case and of a case with another basal friction, made
// once for the tests below.
struct Runs {
  fs::path base, other;
};
const Runs& runs() {
  static const Runs r = [] {
    Runs x{fresh_dir("base"), fresh_dir("other")};
    Result a = run("dem --out " + x.base.string() + tiny + " -q");
    EXPECT_EQ(a.code, 0) << a.out;
    a = run("sh --out " + x.base.string() + tiny + " -q");
    EXPECT_EQ(a.code, 0) << a.out;
    a = run("sh --out " + x.other.string() + tiny + " --set material.basal_friction_deg=30 -q");
    EXPECT_EQ(a.code, 0) << a.out;
    return x;
  }();
  return r;
}

// A tmpfs of `size` at `dir`; false (the caller skips) where mounting is not allowed.
bool mount_tmpfs(const fs::path& dir, const char* size) {
  fs::create_directories(dir);
  return ::mount("tmpfs", dir.c_str(), "tmpfs", 0, (std::string("size=") + size).c_str()) == 0;
}

// Fill the file system of `dir` but for about `leave` bytes.
void fill(const fs::path& dir, std::size_t leave) {
  const auto space = fs::space(dir);
  std::ofstream f(dir / "filler", std::ios::binary);
  const std::vector<char> block(4096, 'x');
  for (std::size_t n = 0; n + leave < space.available; n += block.size()) f.write(block.data(), block.size());
}

}  // namespace

// Item 1: a full disk exits 3 (not 139) with a message naming the file, and leaves no
// temporary; a text written atomically keeps the previous version.
TEST(Faults, FullDiskExitsThreeWithAMessageAndNoTemporary) {
  const fs::path mnt = fresh_dir("tmpfs");
  if (!mount_tmpfs(mnt, "2m")) GTEST_SKIP() << "cannot mount a tmpfs here (needs root): the full-disk test is skipped";
  const auto& r = runs();
  // sh: its output of the default grid (383 x 220, four float fields per record) outgrows 2 MB
  // within 1 s of simulated time.
  Result sh = run("sh --out " + (mnt / "sh").string() + " --set output.end_time=1 -q");
  EXPECT_EQ(sh.code, 3) << sh.out;
  EXPECT_NE(sh.out.find("sh.nc"), std::string::npos) << sh.out;
  // dem and compare on a disk with almost no room left.
  fs::create_directories(mnt / "dem");
  fill(mnt, 16 * 1024);
  Result dem = run("dem --out " + (mnt / "dem").string() + tiny + " -q");
  EXPECT_EQ(dem.code, 3) << dem.out;
  EXPECT_NE(dem.out.find("error: run failed"), std::string::npos) << dem.out;
  Result cmp = run("compare --dem " + (r.base / "dem.nc").string() + " --sh " + (r.base / "sh.nc").string() +
                   " --out " + (mnt / "cmp").string() + " -q");
  EXPECT_EQ(cmp.code, 3) << cmp.out;
  EXPECT_NE(cmp.out.find("compare.nc"), std::string::npos) << cmp.out;
  // run_times.toml and other texts: temp + rename, the old content survives a full disk.
  fs::remove(mnt / "filler");
  cf::nc::write_text_atomic(mnt / "run_times.toml", "# old\n");
  fill(mnt, 1024);
  EXPECT_THROW(cf::nc::write_text_atomic(mnt / "run_times.toml", std::string(64 * 1024, 'y')), cf::RunError);
  EXPECT_EQ(read_text(mnt / "run_times.toml"), "# old\n");
  for (const char* d : {"sh", "dem", "cmp"}) EXPECT_TRUE(temporaries(mnt / d).empty()) << d;
  EXPECT_TRUE(temporaries(mnt).empty());
  ::umount(mnt.c_str());
  fs::remove_all(mnt);
}

// Item 4: a second run into a directory in use exits 2 at once naming the owner; a stale lock
// is taken over; the lock is gone after the run.
TEST(Faults, OneWriterPerRunDirectory) {
  const fs::path d = fresh_dir("lock");
  const fs::path lock = d / std::string(cf::app::lock_name);
  std::ofstream(lock) << "pid = 1\ncommand = \"paired\"\ncase = \"x\"\ncase_hash = \"0\"\n";  // pid 1 is alive
  Result r = run("sh --out " + d.string() + tiny);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("in use"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pid = 1"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "sh.nc"));
  // A stale lock (its process is gone): taken over, and removed at the end of the run.
  std::ofstream(lock) << "pid = " << dead_pid() << "\ncommand = \"dem\"\n";
  r = run("sh --out " + d.string() + tiny + " -q");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(d / "sh.nc"));
  EXPECT_FALSE(fs::exists(lock));
  // A real owner: a DEM in progress holds the directory against a paired run.
  // (Twenty particles are at rest within a second; output.stop_at_rest would end the run then.)
  const pid_t dem = start({"dem", "--out", d.string(), "--set", "output.end_time=30", "--set", "release.particles=20",
                           "--set", "output.stop_at_rest=false"},
                          d / "dem.out");
  ASSERT_TRUE(wait_for([&] { return fs::exists(lock) || gone(dem); }, 60));
  r = run("paired --out " + d.string() + tiny);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("pid = " + std::to_string(dem)), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("command = \"dem\""), std::string::npos) << r.out;
  ::kill(dem, SIGKILL);
  ::waitpid(dem, nullptr, 0);
  fs::remove_all(d);
}

// Item 4: SIGKILL of `paired` leaves no orphan solver (they get SIGTERM when it dies).
TEST(Faults, SolversDieWithTheirPairedParent) {
  const fs::path d = fresh_dir("orphan");
  // A DEM of 1000 s simulated time (minutes of wall time): still running when its parent is
  // killed, and long after the wait below unless it is stopped.
  const pid_t paired = start({"paired", "--out", d.string(), "--set", "output.end_time=1000", "--set",
                              "release.particles=20", "--set", "output.stop_at_rest=false"},
                             d / "paired.out");
  std::vector<pid_t> kids;
  auto dem_started = [&] {
    kids = children_of(paired);
    for (pid_t k : kids)
      if (read_text(fs::path("/proc") / std::to_string(k) / "cmdline").find(std::string("dem\0", 4)) !=
          std::string::npos)
        return true;
    return gone(paired);
  };
  ASSERT_TRUE(wait_for(dem_started, 60)) << read_text(d / "paired.out");
  ASSERT_FALSE(gone(paired)) << read_text(d / "paired.out");
  ::kill(paired, SIGKILL);
  ::waitpid(paired, nullptr, 0);
  // SIGTERM makes a solver stop at its next step (the DEM after its settling, under a second
  // for 20 particles): well within 30 s even on a loaded machine.
  for (pid_t k : kids) EXPECT_TRUE(wait_for([&] { return gone(k); }, 30)) << "orphan " << k;
  for (pid_t k : kids)
    if (!gone(k)) ::kill(k, SIGKILL);
  fs::remove_all(d);
}

// Item 6: temporaries of dead processes are removed by the next run in the directory, those
// of live ones are kept.
TEST(Faults, TemporariesOfDeadProcessesAreCleanedByTheNextRun) {
  const fs::path d = fresh_dir("temps");
  const long dead = dead_pid();
  const std::vector<fs::path> stale = {d / (".dem.nc.tmp-" + std::to_string(dead) + "-0"),
                                       d / ("report.html.tmp" + std::to_string(dead)),
                                       d / "figures" / ("depth.png.tmp" + std::to_string(dead))};
  const fs::path live = d / ".compare.nc.tmp-1-3";  // pid 1 is alive
  fs::create_directories(d / "figures");
  for (const auto& f : stale) std::ofstream(f) << "partial";
  std::ofstream(live) << "partial";
  EXPECT_EQ(cf::app::temporary_owner(stale[0].filename().string()), dead);
  EXPECT_EQ(cf::app::temporary_owner(stale[1].filename().string()), dead);
  EXPECT_EQ(cf::app::temporary_owner("sh.nc"), 0);
  const Result r = run("sh --out " + d.string() + tiny + " -q");
  EXPECT_EQ(r.code, 0) << r.out;
  for (const auto& f : stale) EXPECT_FALSE(fs::exists(f)) << f;
  EXPECT_TRUE(fs::exists(live));
  fs::remove_all(d);
}

// Item 8: compare refuses a dem.nc whose positions are NaN; report refuses sh.nc and dem.nc
// of different cases; both exit 2 with a message and no traceback.
TEST(Faults, BrokenOrMismatchedInputsExitTwo) {
  const auto& r = runs();
  const fs::path d = fresh_dir("nan");
  fs::copy_file(r.base / "dem.nc", d / "dem.nc");
  fs::copy_file(r.base / "sh.nc", d / "sh.nc");
  {
    int ncid = -1, var = -1;
    ASSERT_EQ(nc_open((d / "dem.nc").c_str(), NC_WRITE, &ncid), NC_NOERR);
    ASSERT_EQ(nc_inq_varid(ncid, "x", &var), NC_NOERR);
    int dim[2];
    nc_inq_vardimid(ncid, var, dim);
    std::size_t nt = 0, np = 0;
    nc_inq_dimlen(ncid, dim[0], &nt);
    nc_inq_dimlen(ncid, dim[1], &np);
    const std::vector<float> nan(nt * np, std::numeric_limits<float>::quiet_NaN());
    const std::size_t start[2] = {0, 0}, count[2] = {nt, np};
    ASSERT_EQ(nc_put_vara_float(ncid, var, start, count, nan.data()), NC_NOERR);
    nc_close(ncid);
  }
  Result c = run("compare " + d.string());
  EXPECT_EQ(c.code, 2) << c.out;
  EXPECT_NE(c.out.find((d / "dem.nc").string()), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("'x'"), std::string::npos) << c.out;
  EXPECT_FALSE(fs::exists(d / "compare.nc"));
  EXPECT_TRUE(temporaries(d).empty());
  // report: dem.nc of the default case, sh.nc of another basal friction.
  const fs::path m = fresh_dir("mismatch");
  fs::copy_file(r.base / "dem.nc", m / "dem.nc");
  fs::copy_file(r.other / "sh.nc", m / "sh.nc");
  Result rep = run("report " + m.string());
  EXPECT_EQ(rep.code, 2) << rep.out;
  EXPECT_NE(rep.out.find("different cases"), std::string::npos) << rep.out;
  EXPECT_NE(rep.out.find("basal_friction_deg"), std::string::npos) << rep.out;
  EXPECT_EQ(rep.out.find("Traceback"), std::string::npos) << rep.out;
  fs::remove_all(d);
  fs::remove_all(m);
}

// Item 11: outputs carry `status`; compare refuses a "running" input unless --allow-running,
// report refuses it, paired reuses only "complete" files.
TEST(Faults, FilesSayWhetherTheyAreComplete) {
  const auto& r = runs();
  EXPECT_EQ(global_text(r.base / "dem.nc", "status"), "complete");
  EXPECT_EQ(global_text(r.base / "sh.nc", "status"), "complete");
  const fs::path d = fresh_dir("status");
  fs::copy_file(r.base / "dem.nc", d / "dem.nc");
  fs::copy_file(r.base / "sh.nc", d / "sh.nc");
  Result c = run("compare " + d.string() + " -q");
  ASSERT_EQ(c.code, 0) << c.out;
  EXPECT_EQ(global_text(d / "compare.nc", "status"), "complete");
  // paired_complete: everything there and complete (without the report), then the DEM not.
  const cf::app::FullCase fc =
      cf::app::load_case("", {"output.end_time=0.02", "release.particles=20", "sh.cells_s=64", "sh.cells_y=16"});
  EXPECT_TRUE(cf::app::paired_complete(d, fc.base, false));
  set_global_text(d / "dem.nc", "status", "interrupted");
  EXPECT_FALSE(cf::app::paired_complete(d, fc.base, false));
  set_global_text(d / "dem.nc", "status", "running");
  c = run("compare " + d.string() + " -q");
  EXPECT_EQ(c.code, 2) << c.out;
  EXPECT_NE(c.out.find("running"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("--allow-running"), std::string::npos) << c.out;
  c = run("compare " + d.string() + " --allow-running -q");
  EXPECT_EQ(c.code, 0) << c.out;
  Result rep = run("report " + d.string());
  EXPECT_EQ(rep.code, 2) << rep.out;
  EXPECT_NE(rep.out.find("running"), std::string::npos) << rep.out;
  fs::remove_all(d);
}

// Item 11: a DEM stopped by SIGTERM leaves dem.nc "interrupted". With a checkpoint every
// 20 ms, dem.nc is read between them, and held open by a reader across several (the writer then
// leaves that file alone and goes on without error); no temporary is left.
TEST(Faults, AStoppedDemSaysInterrupted) {
  const fs::path d = fresh_dir("sigterm");
  const pid_t dem = start({"dem", "--out", d.string(), "--set", "output.end_time=30", "--set", "release.particles=20",
                           "--set", "output.checkpoint_interval=0.02", "--set", "output.stop_at_rest=false"},
                          d / "dem.out");
  ASSERT_TRUE(wait_for([&] { return fs::exists(d / "dem.nc") || gone(dem); }, 120)) << read_text(d / "dem.out");
  EXPECT_EQ(global_text(d / "dem.nc", "status"), "running");
  {
    const cf::nc::Reader held(d / "dem.nc");
    const std::size_t records = held.dim("time");
    const std::vector<double> t = held.get_double("time");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_FALSE(gone(dem)) << read_text(d / "dem.out");
    EXPECT_EQ(held.dim("time"), records);
    EXPECT_EQ(held.get_double("time"), t);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(global_text(d / "dem.nc", "status"), "running");
  ::kill(dem, SIGTERM);
  int status = 0;
  ::waitpid(dem, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << read_text(d / "dem.out");
  EXPECT_EQ(WEXITSTATUS(status), 130) << read_text(d / "dem.out");
  EXPECT_EQ(global_text(d / "dem.nc", "status"), "interrupted");
  EXPECT_TRUE(temporaries(d).empty());
  fs::remove_all(d);
}

// Ctrl-C in a sweep with runs not yet started: the running one stops, the others are not
// started, and the sweep exits 130 listing them "not run" (it used to wait for them forever).
// While it runs, its manifest lists the running run as such.
TEST(Faults, AnInterruptedSweepStartsNoMoreRunsAndExits) {
  const fs::path d = fresh_dir("sweep_sigint");
  {
    std::ofstream f(d / "sweep.toml");
    f << "base = \"" << CHUTEFLOW_SOURCE_DIR << "/cases/chiou40_P1_h80.toml\"\n"
      << "[sweep]\nmode = \"product\"\n[sweep.parameters]\n\"dam.height\" = [0.02, 0.04, 0.08]\n";
  }
  // Three runs one at a time, each of 1000 s simulated time: the first is still running when
  // the signal comes, the other two have not started.
  const pid_t sweep = start({"sweep", (d / "sweep.toml").string(), "--out", (d / "out").string(), "--jobs", "1",
                             "--set", "output.end_time=1000", "--set", "release.particles=20", "--set",
                             "output.stop_at_rest=false", "--set", "sh.cells_s=64", "--set", "sh.cells_y=16"},
                            d / "sweep.out");
  const auto count = [](const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  // Once its first run has started, sweep_runs.toml says so, and that the others have not.
  const fs::path manifest_file = d / "out" / "sweep_runs.toml";
  ASSERT_TRUE(wait_for([&] { return count(read_text(manifest_file), "status = \"running\"") > 0 || gone(sweep); }, 60))
      << read_text(d / "sweep.out");
  ASSERT_FALSE(gone(sweep)) << read_text(d / "sweep.out");
  const std::string during = read_text(manifest_file);
  EXPECT_EQ(count(during, "status = \"running\""), 1u) << during;
  EXPECT_EQ(count(during, "status = \"not run\""), 2u) << during;
  ::kill(sweep, SIGINT);
  // The paired run stops its solvers at their next step (under a second for 20 particles); the
  // sweep then writes its manifest and exits: well within 60 s even on a loaded machine.
  const bool ended = wait_for([&] { return gone(sweep); }, 60);
  if (!ended) ::kill(sweep, SIGKILL);
  int status = 0;
  ::waitpid(sweep, &status, 0);
  ASSERT_TRUE(ended) << "the interrupted sweep did not exit\n" << read_text(d / "sweep.out");
  ASSERT_TRUE(WIFEXITED(status)) << read_text(d / "sweep.out");
  EXPECT_EQ(WEXITSTATUS(status), 130) << read_text(d / "sweep.out");
  const std::string manifest = read_text(manifest_file);
  EXPECT_EQ(count(manifest, "status = \"not run\""), 3u) << manifest;
  EXPECT_FALSE(fs::exists(d / "out" / "03_dam.height=0.08" / "paired.log")) << "a run started after the signal";
  fs::remove_all(d);
}
