#pragma once
// Errors that map to the CLI's exit codes: InputError -> 2 (bad case, option or file),
// RunError -> 3 (a run failed: diverged, I/O error).
#include <stdexcept>
#include <string>

namespace cf {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RunError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr int exit_ok = 0;
inline constexpr int exit_bad_input = 2;
inline constexpr int exit_run_failed = 3;

}  // namespace cf
