// The Writer going on with an existing file: the Append constructor (a resumed run copies the
// committed file once) and checkpoint(), which commits and goes on in the previous committed
// file, brought up to date from the new one, instead of copying the new one whole (docs/dem.md
// "Restart"). The committed file itself is never opened for writing: a reader may hold it.
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/netcdf.hpp"

namespace cf::nc {

namespace {

namespace fs = std::filesystem;
constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

Writer::FileId file_id(const fs::path& p) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0) return {};
  return {static_cast<std::uintmax_t>(st.st_dev), static_cast<std::uintmax_t>(st.st_ino),
          static_cast<std::uintmax_t>(st.st_size),
          static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec, true};
}

// True when no other process holds a lock on the file. HDF5 readers (ncdump, xarray,
// `chuteflow status`) hold one while they have it open, so a file opened while it was the
// committed one is not written under them.
bool unlocked(const fs::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  ::close(fd);  // and the lock with it
  return free;
}

bool atomic(nc_type t) { return t >= NC_BYTE && t <= NC_MAX_ATOMIC_TYPE && t != NC_STRING; }

// Attribute `name` of variable varid (or NC_GLOBAL) the same in both files: type, length and
// bytes. Strings and user-defined types count as different (they are copied).
bool same_att(int src, int dst, int varid, const char* name) {
  nc_type ts = NC_NAT, td = NC_NAT;
  std::size_t ls = 0, ld = 0, size = 0;
  if (nc_inq_att(src, varid, name, &ts, &ls) != NC_NOERR || nc_inq_att(dst, varid, name, &td, &ld) != NC_NOERR)
    return false;
  if (ts != td || ls != ld || !atomic(ts) || nc_inq_type(src, ts, nullptr, &size) != NC_NOERR) return false;
  std::vector<char> a(ls * size), b(ls * size);
  return nc_get_att(src, varid, name, a.data()) == NC_NOERR && nc_get_att(dst, varid, name, b.data()) == NC_NOERR &&
         a == b;
}

// The names of the attributes of varid, in the file's order (creation order in netCDF-4), but
// the special ones (_FillValue, _Quantize...: fixed when the variable is defined).
int att_names(int ncid, int varid, std::vector<std::string>& names) {
  int n = 0;
  if (const int e = nc_inq_varnatts(ncid, varid, &n); e != NC_NOERR) return e;
  char name[NC_MAX_NAME + 1];
  for (int k = 0; k < n; ++k) {
    if (const int e = nc_inq_attname(ncid, varid, k, name); e != NC_NOERR) return e;
    if (name[0] != '_') names.emplace_back(name);
  }
  return NC_NOERR;
}

// The attributes of varid in dst made those of src, in the same order: from the first that
// differs (in name or value) on, dst's are deleted and src's copied in their order, so the
// creation order, which the library keeps and the next writes depend on, is src's (netCDF-4
// enters define mode by itself for that). A netCDF status; `changed` set if anything changed.
int sync_atts(int src, int dst, int varid, bool& changed) {
  std::vector<std::string> ns, nd;
  if (const int e = att_names(src, varid, ns); e != NC_NOERR) return e;
  if (const int e = att_names(dst, varid, nd); e != NC_NOERR) return e;
  std::size_t k = 0;
  while (k < ns.size() && k < nd.size() && ns[k] == nd[k] && same_att(src, dst, varid, ns[k].c_str())) ++k;
  if (k < ns.size() || k < nd.size()) changed = true;
  for (std::size_t i = nd.size(); i-- > k;)
    if (const int e = nc_del_att(dst, varid, nd[i].c_str()); e != NC_NOERR) return e;
  for (std::size_t i = k; i < ns.size(); ++i)
    if (const int e = nc_copy_att(src, varid, ns[i].c_str(), dst, varid); e != NC_NOERR) return e;
  return NC_NOERR;
}

// Copies into dst (the file src was when written_from was reset) what has been written since:
// variable v from record written_from[v] on along its unlimited first dimension, or whole if it
// has none. A netCDF status (an unlimited
// dimension elsewhere or a non-atomic type: NC_EINVAL, the caller copies the file instead).
int copy_written(int src, int dst, const std::vector<std::size_t>& written_from, Writer::Copied& copied) {
  int nvars = 0, nvars_dst = 0, nunlim = 0;
  if (nc_inq_nvars(src, &nvars) != NC_NOERR || nc_inq_nvars(dst, &nvars_dst) != NC_NOERR || nvars != nvars_dst)
    return NC_EINVAL;
  if (const int e = nc_inq_unlimdims(src, &nunlim, nullptr); e != NC_NOERR) return e;
  std::vector<int> unlimited(static_cast<std::size_t>(nunlim));
  if (const int e = nc_inq_unlimdims(src, &nunlim, unlimited.data()); e != NC_NOERR) return e;
  auto is_unlimited = [&](int d) { return std::find(unlimited.begin(), unlimited.end(), d) != unlimited.end(); };
  std::vector<char> buffer;
  for (int v = 0; v < nvars && static_cast<std::size_t>(v) < written_from.size(); ++v) {
    const std::size_t first = written_from[static_cast<std::size_t>(v)];
    if (first == npos) continue;
    nc_type type = NC_NAT;
    int ndims = 0;
    std::size_t size = 0;
    if (nc_inq_vartype(src, v, &type) != NC_NOERR || !atomic(type) ||
        nc_inq_type(src, type, nullptr, &size) != NC_NOERR)
      return NC_EINVAL;
    if (const int e = nc_inq_varndims(src, v, &ndims); e != NC_NOERR) return e;
    std::vector<int> dims(static_cast<std::size_t>(ndims));
    if (const int e = nc_inq_vardimid(src, v, dims.data()); e != NC_NOERR) return e;
    std::vector<std::size_t> start(dims.size(), 0), count(dims.size(), 0);
    for (std::size_t d = 0; d < dims.size(); ++d) {
      if (d > 0 && is_unlimited(dims[d])) return NC_EINVAL;
      if (const int e = nc_inq_dimlen(src, dims[d], &count[d]); e != NC_NOERR) return e;
    }
    const bool record = !dims.empty() && is_unlimited(dims[0]);
    std::size_t from = 0, to = 1;
    if (record) {  // the records before `first` are the same in both (or unwritten in both)
      from = first;
      to = count[0];
      count[0] = 1;
    }
    std::size_t bytes = size;
    for (std::size_t c : count) bytes *= c;
    if (bytes == 0) continue;
    buffer.resize(bytes);
    for (std::size_t r = from; r < to; ++r) {
      if (record) start[0] = r;
      const int got = dims.empty() ? nc_get_var(src, v, buffer.data())
                                   : nc_get_vara(src, v, start.data(), count.data(), buffer.data());
      if (got != NC_NOERR) return got;
      const int put = dims.empty() ? nc_put_var(dst, v, buffer.data())
                                   : nc_put_vara(dst, v, start.data(), count.data(), buffer.data());
      if (put != NC_NOERR) return put;
      copied.bytes += bytes;
    }
    if (record && to > from) copied.records = std::max(copied.records, to - from);
  }
  return NC_NOERR;
}

// dst brought to the content of src: the data written since, then the global attributes and
// those of the variables in att_vars (the ones written since: reading every variable's
// attributes, which the library does only on demand, cost more than the rest together).
int bring_up_to_date(int src, int dst, const std::vector<std::size_t>& written_from, std::vector<int> att_vars,
                     Writer::Copied& copied) {
  if (const int e = copy_written(src, dst, written_from, copied); e != NC_NOERR) return e;
  bool changed = false;
  if (const int e = sync_atts(src, dst, NC_GLOBAL, changed); e != NC_NOERR) return e;
  std::sort(att_vars.begin(), att_vars.end());
  att_vars.erase(std::unique(att_vars.begin(), att_vars.end()), att_vars.end());
  for (int v : att_vars)
    if (const int e = sync_atts(src, dst, v, changed); e != NC_NOERR) return e;
  return changed ? nc_enddef(dst) : NC_NOERR;
}

}  // namespace

Writer::Writer(std::filesystem::path final_path, Append) : final_(std::move(final_path)) {
  if (!fs::exists(final_)) throw InputError(fmt::format("{}: no such file to continue", final_.string()));
  if (const std::string e = copy_and_open(); !e.empty())
    throw InputError(
        fmt::format("{}: cannot continue the file: {} (a damaged file cannot be continued: start the "
                    "run over, with `chuteflow paired --force` or `chuteflow dem` without --resume)",
                    final_.string(), e));
}

void Writer::touch(int varid, std::size_t from) {
  if (varid < 0) return;
  const auto k = static_cast<std::size_t>(varid);
  if (written_from_.size() <= k) written_from_.resize(k + 1, npos);
  written_from_[k] = std::min(written_from_[k], from);
}

std::string Writer::copy_and_open() {
  committed_id_ = file_id(final_);
  temp_ = temporary_name(final_);
  std::error_code ec;
  fs::copy_file(final_, temp_, fs::copy_options::overwrite_existing, ec);
  int status = NC_NOERR;
  if (!ec) {
    small_chunk_cache();
    status = nc_open(temp_.c_str(), NC_WRITE, &ncid_);
  }
  if (ec || status != NC_NOERR) {
    ncid_ = -1;
    committed_ = true;  // nothing left to clean up
    std::error_code rc;
    fs::remove(temp_, rc);
    return ec ? ec.message() : nc_strerror(status);
  }
  start_interval({0, committed_id_.size, true});
  return "";
}

void Writer::start_interval(const Copied& copied) {
  committed_ = false;
  written_from_.clear();
  att_vars_.clear();
  defined_ = false;
  copied_ = copied;
}

bool Writer::continue_in(const std::filesystem::path& previous) {
  if (!unlocked(previous)) return false;
  small_chunk_cache();
  int dst = -1, src = -1;
  if (nc_open(previous.c_str(), NC_WRITE, &dst) != NC_NOERR) return false;
  Copied copied;
  // The new records are read once, in order: without a chunk cache (the writer's few MB per
  // variable held 38 MB more at a checkpoint of the default case).
  nc_set_chunk_cache(0, 0, 0.0f);
  int status = nc_open(final_.c_str(), NC_NOWRITE, &src);
  small_chunk_cache();
  if (status == NC_NOERR) {
    status = bring_up_to_date(src, dst, written_from_, att_vars_, copied);
    nc_close(src);
  }
  if (status != NC_NOERR) {
    if (nc_close(dst) != NC_NOERR) note_close_failed();
    return false;
  }
  temp_ = previous;
  ncid_ = dst;
  start_interval(copied);
  return true;
}

void Writer::checkpoint(std::string_view status) {
  if (committed_) throw RunError(fmt::format("{}: checkpoint of a file already committed", final_.string()));
  std::error_code ec;
  // The committed file, if it is still the one this Writer committed (so the temporary began as
  // its copy), keeps a second name through the rename.
  fs::path previous;
  if (!defined_ && committed_id_.valid && file_id(final_) == committed_id_) {
    previous = temporary_name(final_);
    fs::remove(previous, ec);  // a stray of a dead process with this pid
    if (::link(final_.c_str(), previous.c_str()) != 0) previous.clear();
  }
  try {
    commit(status);
  } catch (...) {
    if (!previous.empty()) fs::remove(previous, ec);
    throw;
  }
  const FileId now = file_id(final_);
  if (!previous.empty()) {
    if (continue_in(previous)) {
      committed_id_ = now;
      return;
    }
    fs::remove(previous, ec);
  }
  if (const std::string e = copy_and_open(); !e.empty())
    throw RunError(fmt::format("{}: cannot go on writing after the checkpoint: {}", final_.string(), e));
}

}  // namespace cf::nc
