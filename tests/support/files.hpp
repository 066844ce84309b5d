#pragma once
// Shared by the module tests: fresh scratch directories under the system's temporary
// directory, and whole text files read back.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

namespace cf::test {

// An empty directory <tmp>/chuteflow_<name>_<pid> (anything left there by an earlier process of
// the same pid is removed); the pid keeps the tests that ctest runs in parallel apart.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / ("chuteflow_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// A fresh_dir removed with everything in it when the test ends.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& name) : path(fresh_dir(name)) {}
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  operator const std::filesystem::path&() const { return path; }
  std::filesystem::path operator/(const std::string& f) const { return path / f; }
  std::string string() const { return path.string(); }
};

// The whole file as text ("" if it cannot be read).
inline std::string read_text(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace cf::test
