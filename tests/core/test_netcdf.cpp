// The netCDF layer: atomic writes, CF attributes, and geometry.nc's contract names.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "app/full_case.hpp"
#include "core/error.hpp"
#include "core/geometry_output.hpp"
#include "core/netcdf.hpp"
#include "tests/support/files.hpp"
#include "tests/support/netcdf.hpp"

using namespace cf;
namespace fs = std::filesystem;

namespace {
using cf::test::TempDir;
}  // namespace

TEST(NetCDF, AbandonedWriterLeavesNothing) {
  const TempDir d("abandon");
  {
    nc::Writer w(d / "out.nc");
    w.dim("x", 3);
  }
  EXPECT_TRUE(fs::is_empty(d));
}

TEST(NetCDF, CommitRenamesAndKeepsAnOldFileUntilThen) {
  const TempDir d("commit");
  nc::write_text_atomic(d / "out.nc", "old");
  {
    nc::Writer w(d / "out.nc");
    w.dim("x", 2);
    const int v = w.var({"x", NC_DOUBLE, {"x"}, "m", "a coordinate", "", {}, false});
    w.end_define();
    const double data[2] = {1, 2};
    w.put(v, data);
    EXPECT_EQ(fs::file_size(d / "out.nc"), 3u);  // the old file is intact while writing
    w.commit();
  }
  nc::Reader r(d / "out.nc");
  EXPECT_EQ(r.get_double("x")[1], 2.0);
  EXPECT_EQ(r.att_text("x", "units"), "m");
}

TEST(NetCDF, GeometryFileHasTheContractNames) {
  const app::FullCase fc = app::load_case("", {"sh.cells_s=100", "sh.cells_y=20"});
  const TempDir d("geometry");
  write_geometry(fc.base, app::sh_grid(fc), d / "geometry.nc");
  nc::Reader r(d / "geometry.nc");
  EXPECT_EQ(r.dim("s"), 100u);
  EXPECT_EQ(r.dim("y"), 20u);
  ASSERT_NO_FATAL_FAILURE(cf::test::expect_described(r, {"s", "y", "X", "Z", "zeta", "kappa", "dam_mask"}));
  EXPECT_EQ(r.var_dims("dam_mask"), (std::vector<std::string>{"y", "s"}));
  EXPECT_EQ(r.att_text("Conventions"), "CF-1.10");
  EXPECT_NE(r.att_text("source").find("chuteflow"), std::string::npos);
  // The stored case reads back as the same case.
  const app::FullCase again = app::complete_case(read_case_text(r.att_text("case"), "geometry.nc"));
  EXPECT_EQ(again.base.resolved_text(), fc.base.resolved_text());
  // The dam mask covers the dam's footprint: 160 mm x 10 mm is about 3 x 1 cells here.
  const auto mask = r.get_double("dam_mask");
  double cells = 0;
  for (double m : mask) cells += m;
  EXPECT_GE(cells, 1);
  EXPECT_LE(cells, 8);
  const auto kappa = r.get_double("kappa");
  const auto s = r.get_double("s");
  for (size_t i = 0; i < s.size(); ++i)
    if (s[i] > 0.94 && s[i] < 1.07) {
      EXPECT_NEAR(kappa[i], 1.0 / 0.20985, 0.01);
    }
}

TEST(NetCDF, ReaderErrorsAreInputErrors) {
  EXPECT_THROW(nc::Reader("/nonexistent.nc"), InputError);
  const TempDir d("reader");
  nc::write_text_atomic(d / "not.nc", "plain text");
  EXPECT_THROW(nc::Reader(d / "not.nc"), InputError);
}

// ---------------------------------------------------------------- checkpoints

namespace {

constexpr std::size_t particles = 40;

// A file in the shape of dem.nc: unlimited time, fixed particle, per-record fields deflated in
// one chunk per record, a static field and global attributes.
void define(nc::Writer& w) {
  w.dim("time", 0);
  w.dim("particle", particles);
  w.var({"time", NC_DOUBLE, {"time"}, "s", "time"});
  w.var({"x", NC_FLOAT, {"time", "particle"}, "m", "position", "", {1, particles}});
  w.var({"contacts", NC_INT, {"time", "particle"}, "1", "contacts", "", {1, particles}});
  w.var({"id", NC_INT, {"particle"}, "", "particle id"});
  w.att("note", "first");
  w.att(nc::att_status, nc::status_running);
  w.end_define();
}

void put_ids(nc::Writer& w, int offset) {
  std::vector<int> id(particles);
  for (std::size_t k = 0; k < particles; ++k) id[k] = static_cast<int>(k) + offset;
  w.put(w.id("id"), id.data());
}

// Record r with values depending on r and `version` (a record written again differs).
void put_record(nc::Writer& w, std::size_t r, int version = 0) {
  const double t = 0.1 * static_cast<double>(r);
  w.put(w.id("time"), {r}, {1}, &t);
  std::vector<float> x(particles);
  std::vector<int> c(particles);
  for (std::size_t k = 0; k < particles; ++k) {
    x[k] = static_cast<float>(r) + 0.01f * static_cast<float>(k) + 100.0f * static_cast<float>(version);
    c[k] = static_cast<int>((r + k) % 5) + version;
  }
  w.put(w.id("x"), {r, 0}, {1, particles}, x.data());
  w.put(w.id("contacts"), {r, 0}, {1, particles}, c.data());
}

// What the run does once it stops: attributes changed and added, then the commit.
void finish(nc::Writer& w) {
  w.redefine();
  w.att("note", "last");
  w.att("stop_time", 2.9);
  w.commit(nc::status_complete);
}

// A run's first checkpoint: the file defined, the static field and record 0 written.
void first_checkpoint(nc::Writer& w) {
  define(w);
  put_ids(w, 0);
  put_record(w, 0);
  w.checkpoint();
}

std::vector<std::string> files_in(const fs::path& d) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(d)) out.push_back(e.path().filename().string());
  return out;
}

enum class Checkpoints { none, copy, go_on };

// 30 records with a checkpoint every 6 (none; as the run did before checkpoint(): commit and a
// copy through Append; checkpoint()), the static field, a global and a variable attribute and
// an old record written again after the second (as a resumed run does). After each checkpoint the committed file is
// read while the writer goes on. What each checkpoint copied.
std::vector<nc::Writer::Copied> write_with(const fs::path& path, Checkpoints how) {
  std::vector<nc::Writer::Copied> copied;
  auto w = std::make_unique<nc::Writer>(path);
  define(*w);
  put_ids(*w, 0);
  for (std::size_t r = 0; r < 30; ++r) {
    put_record(*w, r);
    if (r == 13) {
      put_ids(*w, 7);
      put_record(*w, 10, 1);
      w->redefine();
      w->att("note", "middle");
      w->att(w->id("x"), "comment", "record 10 written twice");
    }
    if ((r + 1) % 6 != 0 || r + 1 == 30 || how == Checkpoints::none) continue;
    if (how == Checkpoints::go_on) {
      w->checkpoint();
    } else {
      w->commit(nc::status_running);
      w = std::make_unique<nc::Writer>(path, nc::Append{});
    }
    copied.push_back(w->last_checkpoint());
    const nc::Reader now(path);  // while the writer goes on
    EXPECT_EQ(now.dim("time"), r + 1);
    EXPECT_EQ(now.status(), nc::status_running);
    EXPECT_FLOAT_EQ(now.get_float("x", {r, 1}, {1, 1})[0], static_cast<float>(r) + 0.01f);
  }
  finish(*w);
  return copied;
}

}  // namespace

// Checkpoints that go on in the previous file give the file that commit and copy gave (the
// attributes in the same order), which holds what one written straight through holds; each
// checkpoint after the first copies the records since the one before, not the file.
TEST(NetCDF, CheckpointsGiveTheFileOfACopyAndCopyOnlyTheNewRecords) {
  const TempDir d("checkpoints");
  for (const char* sub : {"straight", "copy", "b"}) fs::create_directories(d / sub);
  write_with(d / "straight" / "out.nc", Checkpoints::none);
  write_with(d / "copy" / "out.nc", Checkpoints::copy);
  const std::vector<nc::Writer::Copied> copied = write_with(d / "b" / "out.nc", Checkpoints::go_on);
  EXPECT_EQ(cf::test::first_difference(d / "copy" / "out.nc", d / "b" / "out.nc"), "");
  // The order of attributes rewritten with another length follows the writes (netCDF-4).
  EXPECT_EQ(cf::test::first_difference(d / "straight" / "out.nc", d / "b" / "out.nc", {}, false), "");
  EXPECT_EQ(files_in(d / "b"), std::vector<std::string>{"out.nc"});
  ASSERT_EQ(copied.size(), 4u);
  EXPECT_TRUE(copied[0].whole_file);  // the first: nothing committed before
  for (std::size_t k = 1; k < 4; ++k) EXPECT_FALSE(copied[k].whole_file) << k;
  // Per record: time (8 bytes), x and contacts (4 x 40 each).
  const std::uintmax_t record = 8 + 2 * 4 * particles;
  EXPECT_EQ(copied[1].records, 6u);
  EXPECT_EQ(copied[1].bytes, 6 * record);
  // Records 10 to 17 (10 written again) and the static field.
  EXPECT_EQ(copied[2].records, 8u);
  EXPECT_EQ(copied[2].bytes, 8 * record + 4 * particles);
  EXPECT_EQ(copied[3].records, 6u);
  EXPECT_EQ(copied[3].bytes, copied[1].bytes);  // does not grow with the file
}

// A resumed writer (Append) copies the file once and goes on in it at its first checkpoint.
TEST(NetCDF, AContinuedFileCheckpointsWithoutCopyingAgain) {
  const TempDir d("continued");
  fs::create_directories(d / "a");
  fs::create_directories(d / "b");
  {
    nc::Writer w(d / "a" / "out.nc");
    define(w);
    put_ids(w, 0);
    for (std::size_t r = 0; r < 12; ++r) put_record(w, r);
    finish(w);
  }
  {
    nc::Writer w(d / "b" / "out.nc");
    define(w);
    put_ids(w, 0);
    for (std::size_t r = 0; r < 5; ++r) put_record(w, r);
    w.commit(nc::status_interrupted);
  }
  {
    nc::Writer w(d / "b" / "out.nc", nc::Append{});
    EXPECT_TRUE(w.last_checkpoint().whole_file);
    for (std::size_t r = 4; r < 8; ++r) put_record(w, r);  // from the checkpoint's record on
    w.checkpoint();
    EXPECT_FALSE(w.last_checkpoint().whole_file);
    EXPECT_EQ(w.last_checkpoint().records, 4u);
    for (std::size_t r = 8; r < 12; ++r) put_record(w, r);
    finish(w);
  }
  EXPECT_EQ(cf::test::first_difference(d / "a" / "out.nc", d / "b" / "out.nc"), "");
}

// A reader that holds the committed file open (HDF5 locks it) keeps it as it was: the next
// checkpoint copies the new file instead of going on in the held one, and the one after goes on
// in the previous file again. Interrupting the writer leaves the last
// checkpoint and no temporary.
TEST(NetCDF, CheckpointsDoNotWriteUnderAReaderAndLeaveNoTemporary) {
  const char* locking = std::getenv("HDF5_USE_FILE_LOCKING");
  if (locking && std::string_view(locking) == "FALSE") GTEST_SKIP() << "HDF5 file locking is off";
  const TempDir d("reader");
  {
    nc::Writer w(d / "out.nc");
    first_checkpoint(w);
    put_record(w, 1);
    w.checkpoint();
    EXPECT_FALSE(w.last_checkpoint().whole_file);
    {
      const nc::Reader held(d / "out.nc");  // 2 records
      put_record(w, 2);
      w.checkpoint();  // the previous file is the one the reader holds
      EXPECT_TRUE(w.last_checkpoint().whole_file);
      put_record(w, 3);
      w.checkpoint();  // and now the one committed in its place
      EXPECT_FALSE(w.last_checkpoint().whole_file);
      EXPECT_EQ(held.dim("time"), 2u);
      EXPECT_EQ(held.get_float("x", {1, 0}, {1, 1})[0], 1.0f);
    }
    put_record(w, 4);
    w.checkpoint();
    EXPECT_FALSE(w.last_checkpoint().whole_file);
    put_record(w, 5);
    // Destroyed without commit: an exception or a signal.
  }
  EXPECT_EQ(files_in(d), std::vector<std::string>{"out.nc"});
  const nc::Reader r(d / "out.nc");
  EXPECT_EQ(r.dim("time"), 5u);
  EXPECT_EQ(r.status(), nc::status_running);
  EXPECT_EQ(r.get_float("x", {4, 2}, {1, 1})[0], 4.02f);
}

// A committed file replaced by another process is not taken for the previous checkpoint.
TEST(NetCDF, ACheckpointDoesNotGoOnInAFileSomeoneElseReplaced) {
  const TempDir d("replaced");
  nc::Writer w(d / "out.nc");
  first_checkpoint(w);
  nc::write_text_atomic(d / "out.nc", "someone else's");
  put_record(w, 1);
  w.checkpoint();
  EXPECT_TRUE(w.last_checkpoint().whole_file);
  put_record(w, 2);
  w.checkpoint();
  EXPECT_FALSE(w.last_checkpoint().whole_file);
  w.commit();
  const nc::Reader r(d / "out.nc");
  EXPECT_EQ(r.dim("time"), 3u);
  EXPECT_EQ(r.get_double("time")[2], 0.2);
  EXPECT_EQ(files_in(d), std::vector<std::string>{"out.nc"});
}

// The first records of a file, copied, are the file a writer that stopped there writes: the
// same dimensions, variables, values to the bit and attributes (those given set over the
// copied ones), the same storage; nothing else is left in the directory. A copy of more
// records than there are is the whole file.
TEST(NetCDF, TheFirstRecordsCopiedAreTheFileOfAShorterWrite) {
  const TempDir d("first_records");
  auto write_records = [&](const fs::path& path, std::size_t n) {
    nc::Writer w(path);
    define(w);
    put_ids(w, 0);
    for (std::size_t r = 0; r < n; ++r) put_record(w, r);
    finish(w);
  };
  write_records(d / "long.nc", 30);
  write_records(d / "short.nc", 12);
  nc::copy_first_records(d / "long.nc", d / "cut.nc", 12, {{"note", "cut"}}, {{"stop_time", 1.1}});
  EXPECT_EQ(cf::test::first_difference(d / "short.nc", d / "cut.nc", {"note", "stop_time", "history"}, false), "");
  const nc::Reader r(d / "cut.nc");
  EXPECT_EQ(r.dim("time"), 12u);
  EXPECT_EQ(r.att_text("note"), "cut");
  EXPECT_EQ(r.att_double("stop_time"), 1.1);
  EXPECT_EQ(r.status(), nc::status_complete);
  {
    int a = -1, b = -1;
    ASSERT_EQ(nc_open((d / "long.nc").c_str(), NC_NOWRITE, &a), NC_NOERR);
    ASSERT_EQ(nc_open((d / "cut.nc").c_str(), NC_NOWRITE, &b), NC_NOERR);
    int va = -1, vb = -1, shuffle_a = 0, deflate_a = 0, level_a = 0, shuffle_b = 0, deflate_b = 0, level_b = 0;
    nc_inq_varid(a, "x", &va);
    nc_inq_varid(b, "x", &vb);
    nc_inq_var_deflate(a, va, &shuffle_a, &deflate_a, &level_a);
    nc_inq_var_deflate(b, vb, &shuffle_b, &deflate_b, &level_b);
    EXPECT_EQ(std::vector<int>({shuffle_a, deflate_a, level_a}), std::vector<int>({shuffle_b, deflate_b, level_b}));
    std::size_t ca[2] = {0, 0}, cb[2] = {0, 0};
    int sa = 0, sb = 0;
    nc_inq_var_chunking(a, va, &sa, ca);
    nc_inq_var_chunking(b, vb, &sb, cb);
    EXPECT_EQ(sa, sb);
    EXPECT_EQ(std::vector<std::size_t>(ca, ca + 2), std::vector<std::size_t>(cb, cb + 2));
    nc_close(a);
    nc_close(b);
  }
  nc::copy_first_records(d / "long.nc", d / "all.nc", 1000);
  EXPECT_EQ(cf::test::first_difference(d / "long.nc", d / "all.nc", {"history"}), "");
  std::vector<std::string> files = files_in(d);
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"all.nc", "cut.nc", "long.nc", "short.nc"}));
  EXPECT_THROW(nc::copy_first_records(d / "absent.nc", d / "x.nc", 1), RunError);
  EXPECT_FALSE(fs::exists(d / "x.nc"));
}
