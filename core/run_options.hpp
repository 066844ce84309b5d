#pragma once
// What every solver command gets from the CLI besides the case.
#include <atomic>
#include <filesystem>
#include <string>

#include "core/progress.hpp"

namespace cf {

struct RunOptions {
  std::filesystem::path out_dir = ".";
  Log log;
  bool resume = false;  // continue from DIR/checkpoint.nc
  bool force = false;   // redo finished parts
  // Set by a signal handler (SIGINT, SIGTERM): solvers write a checkpoint and return.
  const std::atomic<bool>* stop_requested = nullptr;
  bool should_stop() const { return stop_requested && stop_requested->load(std::memory_order_relaxed); }
};

// A derived quantity printed by `chuteflow check`.
struct DerivedLine {
  std::string section;  // "geometry", "dem", "sh", ...
  std::string name;
  std::string value;
};

}  // namespace cf
