#pragma once
// A thin RAII layer over the netCDF-C API (netcdf-cxx4 is unmaintained). A Writer creates a
// netCDF-4 file under a temporary name in the target directory and renames it to its final
// name only on commit() (or checkpoint(), which then goes on writing); a Writer destroyed
// without commit removes its temporary, so no output is ever left half-written under its final
// name. Errors carry the file name.
#include <netcdf.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cf {
struct Case;
}

namespace cf::nc {

// One variable of a file's contract (core/netcdf_dem.hpp, netcdf_sh.hpp, netcdf_compare.hpp):
// its name, type, dimensions, units and long name, written once and used by the writer and
// the reader alike.
struct Var {
  std::string_view name;
  nc_type type = NC_DOUBLE;
  std::array<std::string_view, 3> dims{};  // slowest first; unused trailing entries empty
  std::string_view units;                  // "1" for dimensionless quantities
  std::string_view long_name;
  std::string_view standard_name = {};  // CF standard name where one exists
};

struct VarSpec {
  std::string name;
  nc_type type = NC_DOUBLE;
  std::vector<std::string> dims;  // slowest first; an unlimited `time` must come first
  std::string units;              // "" = none (dimensionless quantities get "1")
  std::string long_name;
  std::string standard_name;        // CF standard name where one exists
  std::vector<std::size_t> chunks;  // empty: one record of the unlimited dimension, whole otherwise
  bool deflate = true;
  bool fill = false;  // declare _FillValue (NaN for floats) for masked fields
  // Floats: keep this many significant bits of the mantissa (netCDF BitRound quantization,
  // relative error at most 2^-(bits+1)), so that the deflate has less noise to store; 0: all.
  int significant_bits = 0;
  int deflate_level = 1;  // 1 (fast) to 9 (small), when `deflate`

  VarSpec() = default;
  VarSpec(std::string name_, nc_type type_, std::vector<std::string> dims_, std::string units_, std::string long_name_,
          std::string standard_name_ = "", std::vector<std::size_t> chunks_ = {}, bool deflate_ = true,
          bool fill_ = false)
      : name(std::move(name_)),
        type(type_),
        dims(std::move(dims_)),
        units(std::move(units_)),
        long_name(std::move(long_name_)),
        standard_name(std::move(standard_name_)),
        chunks(std::move(chunks_)),
        deflate(deflate_),
        fill(fill_) {}
  // A contract variable with the writer's storage choices.
  explicit VarSpec(const Var& v, std::vector<std::size_t> chunks_ = {}, bool deflate_ = true, bool fill_ = false);
};

// Global attribute of every output file: the resolved case text of the run (standard_attributes).
inline constexpr std::string_view att_case = "case";
// Global attribute `title` of each output (standard_attributes): what the file holds, by which
// `chuteflow report` refuses a file under another's name.
inline constexpr std::string_view att_title = "title", title_dem = "chuteflow DEM simulation",
                                  title_sh = "chuteflow Savage-Hutter simulation",
                                  title_compare =
                                      "chuteflow comparison: DEM coarse-grained onto the Savage-Hutter grid",
                                  title_geometry = "chuteflow chute geometry";
// Global attribute `status` of every output file: "running" while the run still writes it
// (it may be committed at checkpoints), "complete" or "interrupted" once it has stopped.
inline constexpr std::string_view att_status = "status", status_running = "running", status_complete = "complete",
                                  status_interrupted = "interrupted";

// Global attributes of dem.nc and sh.nc written when the run ends: the time of its last step,
// s, and why it ended there (output.stop_at_rest, core/rest.hpp): at rest, at
// output.end_time, or interrupted. compare holds a run that ended at rest at its last record.
inline constexpr std::string_view att_stop_time = "stop_time", att_stop_reason = "stop_reason",
                                  stop_at_rest = "at_rest", stop_end_time = "end_time",
                                  stop_interrupted = "interrupted";

// Global attribute of sh.nc and of the DEM's state files: the wall time the run spent, s.
inline constexpr std::string_view att_wall_time = "wall_time";

// Tag of the Writer that continues an existing file.
struct Append {};

class Writer {
 public:
  explicit Writer(std::filesystem::path final_path);
  // Continue the existing file final_path (e.g. a resumed run): it is copied to the temporary
  // name and opened there for writing; commit() replaces it.
  Writer(std::filesystem::path final_path, Append);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  void dim(std::string_view name, std::size_t length);  // 0: unlimited
  int var(const VarSpec& spec);
  void att(std::string_view name, std::string_view text);  // global
  void att(std::string_view name, double value);
  void att(std::string_view name, long long value);
  void att(int varid, std::string_view name, std::string_view text);
  void att(int varid, std::string_view name, double value);
  // Integer list stored as `type` (e.g. NC_BYTE flag_masks matching a byte variable, CF).
  void att(int varid, std::string_view name, nc_type type, const std::vector<int>& values);
  // Conventions, source (version and git revision), case (the resolved case text), and
  // history; call before end_define().
  void standard_attributes(const Case& c, std::string_view title);
  void end_define();

  // Whole variable, or a hyperslab.
  void put(int varid, const double* data);
  void put(int varid, const float* data);
  void put(int varid, const int* data);
  void put(int varid, const signed char* data);
  void put(int varid, const std::vector<std::size_t>& start, const std::vector<std::size_t>& count, const double* data);
  void put(int varid, const std::vector<std::size_t>& start, const std::vector<std::size_t>& count, const float* data);
  void put(int varid, const std::vector<std::size_t>& start, const std::vector<std::size_t>& count, const int* data);
  void put(int varid, const std::vector<std::size_t>& start, const std::vector<std::size_t>& count,
           const signed char* data);
  int id(std::string_view var_name) const;
  void sync();
  // Back to define mode after end_define (netCDF-4 leaves it at the next put or commit), to set
  // attributes at the end of a run.
  void redefine();
  // Set the global attribute `status`, close and rename to the final name. After commit the
  // Writer is inert; a failed close removes the temporary and throws RunError.
  void commit(std::string_view status = status_complete);
  // Commit as above and go on writing (a run's checkpoint; core/netcdf_continue.cpp): the
  // previous committed file, hard-linked aside before the rename instead of being replaced, is
  // brought up to date from the new one (the records and non-record variables written since,
  // the attributes that differ) and written from then on, so a checkpoint copies one interval's
  // records, not the file. The first checkpoint, and any where that file cannot be used (not
  // the one this Writer committed, held open by a reader, no hard links, dimensions or
  // variables defined since), copy the new file whole instead. After a failure (RunError) the
  // final name holds the last file committed and the Writer is inert, as after commit.
  void checkpoint(std::string_view status = status_running);
  // What the last checkpoint copied into the file it goes on with: records along the unlimited
  // dimension, uncompressed bytes of data (or the file size when it copied the file whole).
  struct Copied {
    std::size_t records = 0;
    std::uintmax_t bytes = 0;
    bool whole_file = false;
  };
  const Copied& last_checkpoint() const { return copied_; }
  const std::filesystem::path& path() const { return final_; }

  // The identity of a file on disk: device, inode, size and modification time.
  struct FileId {
    std::uintmax_t dev = 0, ino = 0, size = 0;
    long long mtime_ns = 0;
    bool valid = false;
    bool operator==(const FileId&) const = default;
  };

 private:
  void check(int status, std::string_view what) const;
  // Marks variable varid written from record (along its first dimension) `from` on.
  void touch(int varid, std::size_t from);
  // A put's netCDF status checked, and what it wrote marked (touch).
  void wrote(int varid, std::size_t from, int status);
  bool continue_in(const std::filesystem::path& previous);
  // The final file copied to a new temporary and opened there; "" or what failed (the Writer
  // is then inert).
  std::string copy_and_open();
  // Open in its temporary, nothing written since the checkpoint; `copied` what it took.
  void start_interval(const Copied& copied);
  std::filesystem::path final_, temp_;
  int ncid_ = -1;
  bool committed_ = false;
  // The final file as this Writer last committed it (or copied it), whose content the
  // temporary had at that moment; the first record of each variable written since (npos:
  // none), the variables with attributes written since, and whether dimensions or variables
  // were defined since.
  FileId committed_id_;
  std::vector<std::size_t> written_from_;
  std::vector<int> att_vars_;
  bool defined_ = true;
  Copied copied_;
};

// Read access; every failure is an InputError naming the file and the variable.
class Reader {
 public:
  explicit Reader(std::filesystem::path path);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  bool has_var(std::string_view name) const;
  bool has_dim(std::string_view name) const;
  std::size_t dim(std::string_view name) const;
  std::vector<std::string> var_dims(std::string_view name) const;
  std::vector<double> get_double(std::string_view name) const;  // whole variable
  std::vector<double> get_double(std::string_view name, const std::vector<std::size_t>& start,
                                 const std::vector<std::size_t>& count) const;
  std::vector<float> get_float(std::string_view name, const std::vector<std::size_t>& start,
                               const std::vector<std::size_t>& count) const;
  std::string att_text(std::string_view name) const;  // global; "" if absent
  std::string att_text(std::string_view var, std::string_view name) const;
  double att_double(std::string_view name) const;  // global; throws if absent
  bool has_att(std::string_view name) const;
  // The `status` attribute; "" for a file written before it existed.
  std::string status() const { return att_text(att_status); }
  const std::filesystem::path& path() const { return path_; }

 private:
  int varid(std::string_view name) const;
  void check(int status, std::string_view what) const;
  std::filesystem::path path_;
  int ncid_ = -1;
};

// Write a text file atomically (temporary in the same directory, then rename).
void write_text_atomic(const std::filesystem::path& path, std::string_view text);
// A temporary name next to `path` that no other process uses: .NAME.tmp-PID-N.
std::filesystem::path temporary_name(const std::filesystem::path& path);
// True after a netCDF file failed to close (e.g. a full disk): the HDF5 library may then hold
// state that its exit handler cannot release, so the process should leave with _exit
// (exit_now) after flushing its messages.
bool close_failed();
void note_close_failed();  // a writer's close failed
// A copy of the netCDF-4 file `from` as `to` (written under a temporary name, then renamed)
// with only the first `records` records of its unlimited dimension: the same dimensions,
// variables, storage (chunks, deflate, quantization) and attributes, the given global
// attributes set over the copied ones. RunError naming both files on failure.
void copy_first_records(const std::filesystem::path& from, const std::filesystem::path& to, std::size_t records,
                        const std::vector<std::pair<std::string, std::string>>& text_atts = {},
                        const std::vector<std::pair<std::string, double>>& number_atts = {});
// Sets the chunk cache of the files opened from then on to a few MB per variable (Writer).
void small_chunk_cache();
[[noreturn]] void exit_now(int code);

}  // namespace cf::nc
