// copy_first_records (core/netcdf.hpp): a netCDF-4 file made again with only the first records
// of its unlimited dimension, its storage and attributes as they were.
#include <fmt/format.h>

#include <algorithm>
#include <system_error>
#include <vector>

#include "core/error.hpp"
#include "core/netcdf.hpp"

namespace cf::nc {

namespace {

namespace fs = std::filesystem;

// Both files open, the temporary removed unless the copy was renamed into place.
struct CopyFiles {
  int src = -1, dst = -1;
  fs::path temp;
  bool done = false;
  ~CopyFiles() {
    if (src >= 0) nc_close(src);
    if (dst >= 0) nc_close(dst);
    std::error_code ec;
    if (!done && !temp.empty()) fs::remove(temp, ec);
  }
};

// Variable v of src defined in dst with the same name, type, dimensions, storage (chunks,
// shuffle, deflate, BitRound quantization) and attributes.
int define_like(int src, int dst, int v) {
  char name[NC_MAX_NAME + 1];
  nc_type type = NC_NAT;
  int ndims = 0, natts = 0;
  int dims[NC_MAX_VAR_DIMS];
  if (const int e = nc_inq_var(src, v, name, &type, &ndims, dims, &natts); e != NC_NOERR) return e;
  int w = -1;
  if (const int e = nc_def_var(dst, name, type, ndims, dims, &w); e != NC_NOERR) return e;
  int storage = NC_CONTIGUOUS;
  std::vector<std::size_t> chunks(static_cast<std::size_t>(std::max(ndims, 1)));
  if (const int e = nc_inq_var_chunking(src, v, &storage, chunks.data()); e != NC_NOERR) return e;
  if (ndims > 0 && storage == NC_CHUNKED)
    if (const int e = nc_def_var_chunking(dst, w, NC_CHUNKED, chunks.data()); e != NC_NOERR) return e;
  int shuffle = 0, deflate = 0, level = 0;
  if (const int e = nc_inq_var_deflate(src, v, &shuffle, &deflate, &level); e != NC_NOERR) return e;
  if (deflate || shuffle)
    if (const int e = nc_def_var_deflate(dst, w, shuffle, deflate, level); e != NC_NOERR) return e;
  int quantize = NC_NOQUANTIZE, nsd = 0;
  if (nc_inq_var_quantize(src, v, &quantize, &nsd) == NC_NOERR && quantize != NC_NOQUANTIZE)
    if (const int e = nc_def_var_quantize(dst, w, quantize, nsd); e != NC_NOERR) return e;
  for (int a = 0; a < natts; ++a) {
    char att[NC_MAX_NAME + 1];
    if (const int e = nc_inq_attname(src, v, a, att); e != NC_NOERR) return e;
    if (std::string_view(att).starts_with("_Quantize")) continue;  // set by nc_def_var_quantize
    if (const int e = nc_copy_att(src, v, att, dst, w); e != NC_NOERR) return e;
  }
  return NC_NOERR;
}

// The data of variable v: along an unlimited first dimension the first `records`, one record
// at a time (a chunk of the writers' files); whole otherwise.
int copy_data(int src, int dst, int v, std::size_t records, std::vector<char>& buffer) {
  nc_type type = NC_NAT;
  int ndims = 0;
  int dims[NC_MAX_VAR_DIMS];
  std::size_t size = 0;
  if (const int e = nc_inq_var(src, v, nullptr, &type, &ndims, dims, nullptr); e != NC_NOERR) return e;
  if (const int e = nc_inq_type(src, type, nullptr, &size); e != NC_NOERR) return e;
  int unlimited = -1;
  if (const int e = nc_inq_unlimdim(src, &unlimited); e != NC_NOERR) return e;
  std::vector<std::size_t> start(static_cast<std::size_t>(ndims), 0), count(static_cast<std::size_t>(ndims), 0);
  for (int d = 0; d < ndims; ++d)
    if (const int e = nc_inq_dimlen(src, dims[d], &count[static_cast<std::size_t>(d)]); e != NC_NOERR) return e;
  const bool record = ndims > 0 && dims[0] == unlimited;
  std::size_t n = 1;
  if (record) {
    n = std::min(records, count[0]);
    count[0] = 1;
  }
  std::size_t bytes = size;
  for (std::size_t c : count) bytes *= c;
  if (bytes == 0) return NC_NOERR;
  buffer.resize(bytes);
  for (std::size_t r = 0; r < n; ++r) {
    if (record) start[0] = r;
    if (const int e = nc_get_vara(src, v, start.data(), count.data(), buffer.data()); e != NC_NOERR) return e;
    if (const int e = nc_put_vara(dst, v, start.data(), count.data(), buffer.data()); e != NC_NOERR) return e;
  }
  return NC_NOERR;
}

}  // namespace

void copy_first_records(const fs::path& from, const fs::path& to, std::size_t records,
                        const std::vector<std::pair<std::string, std::string>>& text_atts,
                        const std::vector<std::pair<std::string, double>>& number_atts) {
  CopyFiles f;
  auto check = [&](int status, std::string_view what) {
    if (status != NC_NOERR)
      throw RunError(fmt::format("{}: copying the first {} records of {}: netCDF {} failed: {}", to.string(), records,
                                 from.string(), what, nc_strerror(status)));
  };
  check(nc_open(from.c_str(), NC_NOWRITE, &f.src), "open");
  int format = 0;
  check(nc_inq_format(f.src, &format), "inquire format");
  if (format != NC_FORMAT_NETCDF4)
    throw RunError(fmt::format("{}: not a netCDF-4 file; cannot copy its first records", from.string()));
  f.temp = temporary_name(to);
  check(nc_create(f.temp.c_str(), NC_NETCDF4 | NC_CLOBBER, &f.dst), "create");
  int old_fill = 0;
  check(nc_set_fill(f.dst, NC_NOFILL, &old_fill), "set_fill");
  int ndims = 0, nvars = 0, natts = 0, unlimited = -1;
  check(nc_inq(f.src, &ndims, &nvars, &natts, &unlimited), "inquire");
  for (int d = 0; d < ndims; ++d) {  // in order, so that the dimension ids are the same
    char name[NC_MAX_NAME + 1];
    std::size_t len = 0;
    check(nc_inq_dim(f.src, d, name, &len), "inquire dimension");
    int id = -1;
    check(nc_def_dim(f.dst, name, d == unlimited ? NC_UNLIMITED : len, &id), "define dimension");
    if (id != d) throw RunError(fmt::format("{}: its dimensions are not numbered in order", from.string()));
  }
  for (int v = 0; v < nvars; ++v) check(define_like(f.src, f.dst, v), "define variable");
  for (int a = 0; a < natts; ++a) {
    char att[NC_MAX_NAME + 1];
    check(nc_inq_attname(f.src, NC_GLOBAL, a, att), "inquire attribute");
    check(nc_copy_att(f.src, NC_GLOBAL, att, f.dst, NC_GLOBAL), "copy attribute");
  }
  for (const auto& [name, text] : text_atts)
    check(nc_put_att_text(f.dst, NC_GLOBAL, name.c_str(), text.size(), text.data()), "write attribute");
  for (const auto& [name, value] : number_atts)
    check(nc_put_att_double(f.dst, NC_GLOBAL, name.c_str(), NC_DOUBLE, 1, &value), "write attribute");
  check(nc_enddef(f.dst), "enddef");
  std::vector<char> buffer;
  for (int v = 0; v < nvars; ++v) check(copy_data(f.src, f.dst, v, records, buffer), "copy data");
  check(nc_close(f.dst), "close");
  f.dst = -1;
  std::error_code ec;
  fs::rename(f.temp, to, ec);
  if (ec) throw RunError(fmt::format("{}: cannot rename the copy into place: {}", to.string(), ec.message()));
  f.done = true;
}

}  // namespace cf::nc
