#include "core/netcdf.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <limits>

#include "chuteflow_version.hpp"
#include "core/case.hpp"
#include "core/error.hpp"

namespace cf::nc {

std::filesystem::path temporary_name(const std::filesystem::path& path) {
  static int counter = 0;
  return path.parent_path() /
         fmt::format(".{}.tmp-{}-{}", path.filename().string(), static_cast<long>(::getpid()), counter++);
}

namespace {
bool close_failed_ = false;
}  // namespace

bool close_failed() { return close_failed_; }
void note_close_failed() { close_failed_ = true; }

void exit_now(int code) {
  std::fflush(stdout);
  std::fflush(stderr);
  std::_Exit(code);
}

void write_text_atomic(const std::filesystem::path& path, std::string_view text) {
  const auto temp = temporary_name(path);
  std::error_code ec;
  {
    std::ofstream out(temp, std::ios::binary);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();  // the data reach the disk here (a full disk fails here, not in write)
    if (!out) {
      std::filesystem::remove(temp, ec);
      throw RunError(fmt::format("{}: cannot write (disk full or not writable)", path.string()));
    }
  }
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    throw RunError(fmt::format("{}: cannot write: {}", path.string(), ec.message()));
  }
}

// ---------------------------------------------------------------- Writer

VarSpec::VarSpec(const Var& v, std::vector<std::size_t> chunks_, bool deflate_, bool fill_)
    : name(v.name),
      type(v.type),
      units(v.units),
      long_name(v.long_name),
      standard_name(v.standard_name),
      chunks(std::move(chunks_)),
      deflate(deflate_),
      fill(fill_) {
  for (std::string_view d : v.dims)
    if (!d.empty()) dims.emplace_back(d);
}

// Every record is written as whole chunks, so a small chunk cache per variable suffices; the
// library's default (16-64 MB per variable) held 300 MB for the 16 fields of an 18,000-particle
// dem.nc.
void small_chunk_cache() { nc_set_chunk_cache(4u << 20, 31, 0.75f); }

Writer::Writer(std::filesystem::path final_path) : final_(std::move(final_path)) {
  // Found now, not when the finished file is renamed into place at the end of a run.
  if (std::filesystem::is_directory(final_))
    throw InputError(
        fmt::format("{}: is a directory; the output file goes there (move the directory away)", final_.string()));
  if (final_.has_parent_path()) std::filesystem::create_directories(final_.parent_path());
  temp_ = temporary_name(final_);
  small_chunk_cache();
  check(nc_create(temp_.c_str(), NC_NETCDF4 | NC_CLOBBER, &ncid_), "create");
}

Writer::~Writer() {
  if (committed_) return;
  if (ncid_ >= 0 && nc_close(ncid_) != NC_NOERR) close_failed_ = true;
  std::error_code ec;
  std::filesystem::remove(temp_, ec);
}

void Writer::check(int status, std::string_view what) const {
  if (status == NC_NOERR) return;
  // HDF5 reports a full disk or a refused write only as "HDF error".
  const char* hint = status == NC_EHDFERR ? " (is the disk full, or the directory not writable?)" : "";
  throw RunError(fmt::format("{}: netCDF {} failed: {}{}", final_.string(), what, nc_strerror(status), hint));
}

void Writer::dim(std::string_view dim_name, std::size_t length) {
  int id = 0;
  const std::string name(dim_name);
  check(nc_def_dim(ncid_, name.c_str(), length == 0 ? NC_UNLIMITED : length, &id), "define dimension " + name);
  defined_ = true;
}

int Writer::var(const VarSpec& spec) {
  std::vector<int> dimids;
  std::vector<std::size_t> lengths;
  bool has_unlimited = false;
  for (const auto& d : spec.dims) {
    int id = 0;
    check(nc_inq_dimid(ncid_, d.c_str(), &id), "find dimension " + d + " for " + spec.name);
    dimids.push_back(id);
    std::size_t len = 0;
    check(nc_inq_dimlen(ncid_, id, &len), "dimension length");
    int unlimited = -1;
    nc_inq_unlimdim(ncid_, &unlimited);
    if (id == unlimited) {
      has_unlimited = true;
      len = 1;
    }
    lengths.push_back(len == 0 ? 1 : len);
  }
  int varid = 0;
  check(nc_def_var(ncid_, spec.name.c_str(), spec.type, static_cast<int>(dimids.size()), dimids.data(), &varid),
        "define variable " + spec.name);
  defined_ = true;
  if (!dimids.empty()) {
    std::vector<std::size_t> chunks = spec.chunks.empty() ? lengths : spec.chunks;
    // Keep chunks below ~4 MB: cut the slowest fixed dimension.
    std::size_t bytes = 8;
    for (auto c : chunks) bytes *= c;
    for (std::size_t k = has_unlimited ? 1 : 0; k < chunks.size() && bytes > (4u << 20); ++k) {
      const std::size_t cut = std::max<std::size_t>(1, chunks[k] * (4u << 20) / bytes);
      bytes = bytes / chunks[k] * cut;
      chunks[k] = cut;
    }
    check(nc_def_var_chunking(ncid_, varid, NC_CHUNKED, chunks.data()), "chunk " + spec.name);
    if (spec.deflate) check(nc_def_var_deflate(ncid_, varid, 1, 1, spec.deflate_level), "deflate " + spec.name);
    if (spec.significant_bits > 0 && (spec.type == NC_FLOAT || spec.type == NC_DOUBLE))
      check(nc_def_var_quantize(ncid_, varid, NC_QUANTIZE_BITROUND, spec.significant_bits), "quantize " + spec.name);
  }
  if (spec.fill) {
    if (spec.type == NC_FLOAT) {
      const float nan = std::numeric_limits<float>::quiet_NaN();
      check(nc_def_var_fill(ncid_, varid, 0, &nan), "fill " + spec.name);
    } else if (spec.type == NC_DOUBLE) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      check(nc_def_var_fill(ncid_, varid, 0, &nan), "fill " + spec.name);
    }
  }
  if (!spec.units.empty()) att(varid, "units", spec.units);
  if (!spec.long_name.empty()) att(varid, "long_name", spec.long_name);
  if (!spec.standard_name.empty()) att(varid, "standard_name", spec.standard_name);
  return varid;
}

void Writer::att(std::string_view name, std::string_view text) { att(NC_GLOBAL, name, text); }

void Writer::att(int varid, std::string_view name, std::string_view text) {
  if (varid != NC_GLOBAL) att_vars_.push_back(varid);
  check(nc_put_att_text(ncid_, varid, std::string(name).c_str(), text.size(), text.data()),
        fmt::format("attribute {}", name));
}

void Writer::att(std::string_view name, double value) { att(NC_GLOBAL, name, value); }

void Writer::att(int varid, std::string_view name, double value) {
  if (varid != NC_GLOBAL) att_vars_.push_back(varid);
  check(nc_put_att_double(ncid_, varid, std::string(name).c_str(), NC_DOUBLE, 1, &value),
        fmt::format("attribute {}", name));
}

void Writer::att(int varid, std::string_view name, nc_type type, const std::vector<int>& values) {
  if (varid != NC_GLOBAL) att_vars_.push_back(varid);
  check(nc_put_att_int(ncid_, varid, std::string(name).c_str(), type, values.size(), values.data()),
        fmt::format("attribute {}", name));
}

void Writer::att(std::string_view name, long long value) {
  check(nc_put_att_longlong(ncid_, NC_GLOBAL, std::string(name).c_str(), NC_INT64, 1, &value),
        fmt::format("attribute {}", name));
}

void Writer::standard_attributes(const Case& c, std::string_view title) {
  att("Conventions", "CF-1.10");
  att(att_title, title);
  att("institution", "chuteflow");
  att("source", CHUTEFLOW_VERSION_TEXT);
  att("case_name", c.name);
  att("case_source", c.source);
  att(att_case, c.resolved_text());
  const std::time_t now = std::time(nullptr);
  char stamp[64];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  att("history", fmt::format("{} written by chuteflow {}", stamp, CHUTEFLOW_VERSION));
  att(att_status, status_running);
}

void Writer::end_define() { check(nc_enddef(ncid_), "end define mode"); }

namespace {
std::size_t first_record(const std::vector<std::size_t>& start) { return start.empty() ? 0 : start[0]; }
}  // namespace

void Writer::wrote(int varid, std::size_t from, int status) {
  check(status, "write");
  touch(varid, from);
}

void Writer::put(int varid, const double* data) { wrote(varid, 0, nc_put_var_double(ncid_, varid, data)); }
void Writer::put(int varid, const float* data) { wrote(varid, 0, nc_put_var_float(ncid_, varid, data)); }
void Writer::put(int varid, const int* data) { wrote(varid, 0, nc_put_var_int(ncid_, varid, data)); }
void Writer::put(int varid, const signed char* data) { wrote(varid, 0, nc_put_var_schar(ncid_, varid, data)); }
void Writer::put(int varid, const std::vector<std::size_t>& start, const std::vector<std::size_t>& count,
                 const double* data) {
  wrote(varid, first_record(start), nc_put_vara_double(ncid_, varid, start.data(), count.data(), data));
}
void Writer::put(int varid, const std::vector<std::size_t>& start, const std::vector<std::size_t>& count,
                 const float* data) {
  wrote(varid, first_record(start), nc_put_vara_float(ncid_, varid, start.data(), count.data(), data));
}
void Writer::put(int varid, const std::vector<std::size_t>& start, const std::vector<std::size_t>& count,
                 const int* data) {
  wrote(varid, first_record(start), nc_put_vara_int(ncid_, varid, start.data(), count.data(), data));
}
void Writer::put(int varid, const std::vector<std::size_t>& start, const std::vector<std::size_t>& count,
                 const signed char* data) {
  wrote(varid, first_record(start), nc_put_vara_schar(ncid_, varid, start.data(), count.data(), data));
}

int Writer::id(std::string_view var_name) const {
  int varid = 0;
  const std::string name(var_name);
  check(nc_inq_varid(ncid_, name.c_str(), &varid), "find variable " + name);
  return varid;
}

void Writer::sync() { check(nc_sync(ncid_), "sync"); }

void Writer::redefine() {
  const int redef = nc_redef(ncid_);
  if (redef != NC_EINDEFINE) check(redef, "define mode");
}

void Writer::commit(std::string_view status) {
  if (committed_) return;
  const int redef = nc_redef(ncid_);  // netCDF-4: attributes may change after end_define
  if (redef != NC_NOERR && redef != NC_EINDEFINE) check(redef, "define mode");
  att(att_status, status);
  check(nc_enddef(ncid_), "end define mode");
  // Close once: whatever nc_close returns, the id is gone (a second close is what crashed
  // the HDF5 exit handler on a full disk).
  const int closed = nc_close(ncid_);
  ncid_ = -1;
  if (closed != NC_NOERR) {
    close_failed_ = true;
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
    committed_ = true;  // nothing left to clean up
    throw RunError(
        fmt::format("{}: netCDF close failed (is the disk full?): {}", final_.string(), nc_strerror(closed)));
  }
  std::error_code ec;
  std::filesystem::rename(temp_, final_, ec);
  committed_ = true;
  if (ec) {
    const std::string why = ec.message();
    std::filesystem::remove(temp_, ec);
    throw RunError(fmt::format("{}: cannot rename the finished file into place: {}", final_.string(), why));
  }
}

// ---------------------------------------------------------------- Reader

Reader::Reader(std::filesystem::path path) : path_(std::move(path)) {
  if (!std::filesystem::exists(path_)) throw InputError(fmt::format("{}: no such file", path_.string()));
  const int status = nc_open(path_.c_str(), NC_NOWRITE, &ncid_);
  if (status != NC_NOERR)
    throw InputError(fmt::format("{}: not a readable netCDF file: {}", path_.string(), nc_strerror(status)));
}

Reader::~Reader() {
  if (ncid_ >= 0) nc_close(ncid_);
}

void Reader::check(int status, std::string_view what) const {
  if (status != NC_NOERR) throw InputError(fmt::format("{}: {}: {}", path_.string(), what, nc_strerror(status)));
}

int Reader::varid(std::string_view name) const {
  int id = 0;
  if (nc_inq_varid(ncid_, std::string(name).c_str(), &id) != NC_NOERR)
    throw InputError(fmt::format("{}: missing variable '{}'", path_.string(), name));
  return id;
}

bool Reader::has_var(std::string_view name) const {
  int id = 0;
  return nc_inq_varid(ncid_, std::string(name).c_str(), &id) == NC_NOERR;
}

bool Reader::has_dim(std::string_view name) const {
  int id = 0;
  return nc_inq_dimid(ncid_, std::string(name).c_str(), &id) == NC_NOERR;
}

std::size_t Reader::dim(std::string_view name) const {
  int id = 0;
  if (nc_inq_dimid(ncid_, std::string(name).c_str(), &id) != NC_NOERR)
    throw InputError(fmt::format("{}: missing dimension '{}'", path_.string(), name));
  std::size_t len = 0;
  check(nc_inq_dimlen(ncid_, id, &len), fmt::format("dimension {}", name));
  return len;
}

std::vector<std::string> Reader::var_dims(std::string_view name) const {
  const int id = varid(name);
  int ndims = 0;
  check(nc_inq_varndims(ncid_, id, &ndims), name);
  std::vector<int> ids(static_cast<std::size_t>(ndims));
  check(nc_inq_vardimid(ncid_, id, ids.data()), name);
  std::vector<std::string> out;
  for (int d : ids) {
    char buf[NC_MAX_NAME + 1];
    check(nc_inq_dimname(ncid_, d, buf), name);
    out.emplace_back(buf);
  }
  return out;
}

// A buffer of count[0] x count[1] x ... values filled by `get` (not called when empty).
template <class T, class Get>
static std::vector<T> read_values(const std::vector<std::size_t>& count, Get&& get) {
  std::size_t n = 1;
  for (auto c : count) n *= c;
  std::vector<T> out(n);
  if (n > 0) get(out.data());
  return out;
}

std::vector<double> Reader::get_double(std::string_view name) const {
  std::vector<std::size_t> count;
  for (const auto& d : var_dims(name)) count.push_back(dim(d));
  return read_values<double>(
      count, [&](double* out) { check(nc_get_var_double(ncid_, varid(name), out), fmt::format("read {}", name)); });
}

std::vector<double> Reader::get_double(std::string_view name, const std::vector<std::size_t>& start,
                                       const std::vector<std::size_t>& count) const {
  return read_values<double>(count, [&](double* out) {
    check(nc_get_vara_double(ncid_, varid(name), start.data(), count.data(), out), fmt::format("read {}", name));
  });
}

std::vector<float> Reader::get_float(std::string_view name, const std::vector<std::size_t>& start,
                                     const std::vector<std::size_t>& count) const {
  return read_values<float>(count, [&](float* out) {
    check(nc_get_vara_float(ncid_, varid(name), start.data(), count.data(), out), fmt::format("read {}", name));
  });
}

static std::string read_text_att(int ncid, int varid, std::string_view att_name) {
  const std::string name(att_name);
  std::size_t len = 0;
  if (nc_inq_attlen(ncid, varid, name.c_str(), &len) != NC_NOERR) return "";
  std::string s(len, '\0');
  nc_get_att_text(ncid, varid, name.c_str(), s.data());
  return s;
}

std::string Reader::att_text(std::string_view name) const { return read_text_att(ncid_, NC_GLOBAL, name); }

std::string Reader::att_text(std::string_view var, std::string_view name) const {
  return read_text_att(ncid_, varid(var), name);
}

bool Reader::has_att(std::string_view name) const {
  std::size_t len = 0;
  return nc_inq_attlen(ncid_, NC_GLOBAL, std::string(name).c_str(), &len) == NC_NOERR;
}

double Reader::att_double(std::string_view name) const {
  double v = 0.0;
  check(nc_get_att_double(ncid_, NC_GLOBAL, std::string(name).c_str(), &v), fmt::format("attribute {}", name));
  return v;
}

}  // namespace cf::nc
