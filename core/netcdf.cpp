#include "core/netcdf.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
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

void write_text_atomic(const std::filesystem::path& path, std::string_view text) {
  const auto temp = temporary_name(path);
  {
    std::ofstream out(temp, std::ios::binary);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(temp, ec);
      throw RunError(fmt::format("{}: cannot write", path.string()));
    }
  }
  std::filesystem::rename(temp, path);
}

// ---------------------------------------------------------------- Writer

namespace {
// Every record is written as whole chunks, so a small chunk cache per variable suffices; the
// library's default (16-64 MB per variable) held 300 MB for the 16 fields of an 18,000-particle
// dem.nc.
void small_chunk_cache() { nc_set_chunk_cache(4u << 20, 31, 0.75f); }
}  // namespace

Writer::Writer(std::filesystem::path final_path) : final_(std::move(final_path)) {
  if (final_.has_parent_path()) std::filesystem::create_directories(final_.parent_path());
  temp_ = temporary_name(final_);
  small_chunk_cache();
  check(nc_create(temp_.c_str(), NC_NETCDF4 | NC_CLOBBER, &ncid_), "create");
}

Writer::Writer(std::filesystem::path final_path, Append) : final_(std::move(final_path)) {
  if (!std::filesystem::exists(final_)) throw InputError(fmt::format("{}: no such file to continue", final_.string()));
  temp_ = temporary_name(final_);
  std::filesystem::copy_file(final_, temp_, std::filesystem::copy_options::overwrite_existing);
  small_chunk_cache();
  const int status = nc_open(temp_.c_str(), NC_WRITE, &ncid_);
  if (status != NC_NOERR) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
    throw InputError(fmt::format("{}: cannot continue the file: {}", final_.string(), nc_strerror(status)));
  }
}

Writer::~Writer() {
  if (committed_) return;
  if (ncid_ >= 0) nc_close(ncid_);
  std::error_code ec;
  std::filesystem::remove(temp_, ec);
}

void Writer::check(int status, std::string_view what) const {
  if (status != NC_NOERR)
    throw RunError(fmt::format("{}: netCDF {} failed: {}", final_.string(), what, nc_strerror(status)));
}

void Writer::dim(const std::string& name, std::size_t length) {
  int id = 0;
  check(nc_def_dim(ncid_, name.c_str(), length == 0 ? NC_UNLIMITED : length, &id), "define dimension " + name);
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
    if (spec.deflate) check(nc_def_var_deflate(ncid_, varid, 1, 1, 1), "deflate " + spec.name);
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

void Writer::att(const std::string& name, std::string_view text) { att(NC_GLOBAL, name, text); }

void Writer::att(int varid, const std::string& name, std::string_view text) {
  check(nc_put_att_text(ncid_, varid, name.c_str(), text.size(), text.data()), "attribute " + name);
}

void Writer::att(const std::string& name, double value) { att(NC_GLOBAL, name, value); }

void Writer::att(int varid, const std::string& name, double value) {
  check(nc_put_att_double(ncid_, varid, name.c_str(), NC_DOUBLE, 1, &value), "attribute " + name);
}

void Writer::att(int varid, const std::string& name, nc_type type, const std::vector<int>& values) {
  check(nc_put_att_int(ncid_, varid, name.c_str(), type, values.size(), values.data()), "attribute " + name);
}

void Writer::att(const std::string& name, long long value) {
  check(nc_put_att_longlong(ncid_, NC_GLOBAL, name.c_str(), NC_INT64, 1, &value), "attribute " + name);
}

void Writer::standard_attributes(const Case& c, std::string_view title) {
  att("Conventions", "CF-1.10");
  att("title", title);
  att("institution", "chuteflow");
  att("source", fmt::format("chuteflow {} (git {})", CHUTEFLOW_VERSION, CHUTEFLOW_GIT_REVISION));
  att("case_name", c.name);
  att("case_source", c.source);
  att("case", c.resolved_text());
  const std::time_t now = std::time(nullptr);
  char stamp[64];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  att("history", fmt::format("{} written by chuteflow {}", stamp, CHUTEFLOW_VERSION));
}

void Writer::end_define() { check(nc_enddef(ncid_), "end define mode"); }

void Writer::put(int varid, const double* data) { check(nc_put_var_double(ncid_, varid, data), "write"); }
void Writer::put(int varid, const float* data) { check(nc_put_var_float(ncid_, varid, data), "write"); }
void Writer::put(int varid, const int* data) { check(nc_put_var_int(ncid_, varid, data), "write"); }
void Writer::put(int varid, const signed char* data) { check(nc_put_var_schar(ncid_, varid, data), "write"); }
void Writer::put(int varid, const std::vector<std::size_t>& start, const std::vector<std::size_t>& count,
                 const double* data) {
  check(nc_put_vara_double(ncid_, varid, start.data(), count.data(), data), "write");
}
void Writer::put(int varid, const std::vector<std::size_t>& start, const std::vector<std::size_t>& count,
                 const float* data) {
  check(nc_put_vara_float(ncid_, varid, start.data(), count.data(), data), "write");
}
void Writer::put(int varid, const std::vector<std::size_t>& start, const std::vector<std::size_t>& count,
                 const int* data) {
  check(nc_put_vara_int(ncid_, varid, start.data(), count.data(), data), "write");
}
void Writer::put(int varid, const std::vector<std::size_t>& start, const std::vector<std::size_t>& count,
                 const signed char* data) {
  check(nc_put_vara_schar(ncid_, varid, start.data(), count.data(), data), "write");
}

int Writer::id(const std::string& var_name) const {
  int varid = 0;
  check(nc_inq_varid(ncid_, var_name.c_str(), &varid), "find variable " + var_name);
  return varid;
}

void Writer::sync() { check(nc_sync(ncid_), "sync"); }

void Writer::commit() {
  if (committed_) return;
  check(nc_close(ncid_), "close");
  ncid_ = -1;
  std::filesystem::rename(temp_, final_);
  committed_ = true;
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

int Reader::varid(const std::string& name) const {
  int id = 0;
  if (nc_inq_varid(ncid_, name.c_str(), &id) != NC_NOERR)
    throw InputError(fmt::format("{}: missing variable '{}'", path_.string(), name));
  return id;
}

bool Reader::has_var(const std::string& name) const {
  int id = 0;
  return nc_inq_varid(ncid_, name.c_str(), &id) == NC_NOERR;
}

bool Reader::has_dim(const std::string& name) const {
  int id = 0;
  return nc_inq_dimid(ncid_, name.c_str(), &id) == NC_NOERR;
}

std::size_t Reader::dim(const std::string& name) const {
  int id = 0;
  if (nc_inq_dimid(ncid_, name.c_str(), &id) != NC_NOERR)
    throw InputError(fmt::format("{}: missing dimension '{}'", path_.string(), name));
  std::size_t len = 0;
  check(nc_inq_dimlen(ncid_, id, &len), "dimension " + name);
  return len;
}

std::vector<std::string> Reader::var_dims(const std::string& name) const {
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

std::vector<double> Reader::get_double(const std::string& name) const {
  std::size_t n = 1;
  for (const auto& d : var_dims(name)) n *= dim(d);
  std::vector<double> out(n);
  if (n > 0) check(nc_get_var_double(ncid_, varid(name), out.data()), "read " + name);
  return out;
}

std::vector<double> Reader::get_double(const std::string& name, const std::vector<std::size_t>& start,
                                       const std::vector<std::size_t>& count) const {
  std::size_t n = 1;
  for (auto c : count) n *= c;
  std::vector<double> out(n);
  if (n > 0) check(nc_get_vara_double(ncid_, varid(name), start.data(), count.data(), out.data()), "read " + name);
  return out;
}

std::vector<float> Reader::get_float(const std::string& name, const std::vector<std::size_t>& start,
                                     const std::vector<std::size_t>& count) const {
  std::size_t n = 1;
  for (auto c : count) n *= c;
  std::vector<float> out(n);
  if (n > 0) check(nc_get_vara_float(ncid_, varid(name), start.data(), count.data(), out.data()), "read " + name);
  return out;
}

static std::string read_text_att(int ncid, int varid, const std::string& name) {
  std::size_t len = 0;
  if (nc_inq_attlen(ncid, varid, name.c_str(), &len) != NC_NOERR) return "";
  std::string s(len, '\0');
  nc_get_att_text(ncid, varid, name.c_str(), s.data());
  return s;
}

std::string Reader::att_text(const std::string& name) const { return read_text_att(ncid_, NC_GLOBAL, name); }

std::string Reader::att_text(const std::string& var, const std::string& name) const {
  return read_text_att(ncid_, varid(var), name);
}

bool Reader::has_att(const std::string& name) const {
  std::size_t len = 0;
  return nc_inq_attlen(ncid_, NC_GLOBAL, name.c_str(), &len) == NC_NOERR;
}

double Reader::att_double(const std::string& name) const {
  double v = 0.0;
  check(nc_get_att_double(ncid_, NC_GLOBAL, name.c_str(), &v), "attribute " + name);
  return v;
}

}  // namespace cf::nc
