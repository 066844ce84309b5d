#pragma once
// A thin RAII layer over the netCDF-C API (netcdf-cxx4 is unmaintained). A Writer creates a
// netCDF-4 file under a temporary name in the target directory and renames it to its final
// name only on commit(); a Writer destroyed without commit removes the temporary, so no
// output is ever left half-written under its final name. Errors carry the file name.
#include <netcdf.h>

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cf {
struct Case;
}

namespace cf::nc {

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
};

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

  void dim(const std::string& name, std::size_t length);  // 0: unlimited
  int var(const VarSpec& spec);
  void att(const std::string& name, std::string_view text);  // global
  void att(const std::string& name, double value);
  void att(const std::string& name, long long value);
  void att(int varid, const std::string& name, std::string_view text);
  void att(int varid, const std::string& name, double value);
  // Integer list stored as `type` (e.g. NC_BYTE flag_masks matching a byte variable, CF).
  void att(int varid, const std::string& name, nc_type type, const std::vector<int>& values);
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
  int id(const std::string& var_name) const;
  void sync();
  // Close and rename to the final name. After commit the Writer is inert.
  void commit();
  const std::filesystem::path& path() const { return final_; }

 private:
  void check(int status, std::string_view what) const;
  std::filesystem::path final_, temp_;
  int ncid_ = -1;
  bool committed_ = false;
};

// Read access; every failure is an InputError naming the file and the variable.
class Reader {
 public:
  explicit Reader(std::filesystem::path path);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  bool has_var(const std::string& name) const;
  bool has_dim(const std::string& name) const;
  std::size_t dim(const std::string& name) const;
  std::vector<std::string> var_dims(const std::string& name) const;
  std::vector<double> get_double(const std::string& name) const;  // whole variable
  std::vector<double> get_double(const std::string& name, const std::vector<std::size_t>& start,
                                 const std::vector<std::size_t>& count) const;
  std::vector<float> get_float(const std::string& name, const std::vector<std::size_t>& start,
                               const std::vector<std::size_t>& count) const;
  std::string att_text(const std::string& name) const;  // global; "" if absent
  std::string att_text(const std::string& var, const std::string& name) const;
  double att_double(const std::string& name) const;  // global; throws if absent
  bool has_att(const std::string& name) const;
  const std::filesystem::path& path() const { return path_; }

 private:
  int varid(const std::string& name) const;
  void check(int status, std::string_view what) const;
  std::filesystem::path path_;
  int ncid_ = -1;
};

// Write a text file atomically (temporary in the same directory, then rename).
void write_text_atomic(const std::filesystem::path& path, std::string_view text);
// A temporary name next to `path` that no other process uses.
std::filesystem::path temporary_name(const std::filesystem::path& path);

}  // namespace cf::nc
