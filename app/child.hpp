#pragma once
// Child processes of the same executable (`chuteflow dem ...` alongside `chuteflow sh ...`):
// posix_spawn, optional redirection of stdout and stderr to a log file, and a wait that
// forwards a stop request (SIGINT/SIGTERM caught by main) to every running child as SIGTERM,
// so each solver writes its checkpoint and returns.
#include <sys/types.h>

#include <atomic>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace cf::app {

inline constexpr int exit_interrupted = 130;  // 128 + SIGINT, the shell's convention

struct Child {
  std::string label;  // "dem", "sh", ...
  pid_t pid = -1;
  bool done = false;
  int exit_code = -1;  // 0.. from exit(); 128 + signal when killed by a signal
  double wall_seconds = 0.0;
  std::filesystem::path log;  // "" = inherits the parent's stdout/stderr
  double started = 0.0;       // steady clock, s
};

// The running executable (/proc/self/exe), for re-invoking a subcommand.
std::filesystem::path self_exe();

// Start `argv[0] argv[1..]`; argv[0] is the program path. Output to `log` when not empty
// (appended). Throws RunError when the program cannot be started.
Child spawn(std::string label, const std::vector<std::string>& argv, const std::filesystem::path& log = {});

// Reap children that have finished (non-blocking). Returns how many finished now.
int poll_children(std::span<Child> children);

// Wait until all finished; on *stop becoming true, send SIGTERM to those running (once), and
// SIGKILL to any still running `grace_seconds` later (a solver busy in a phase that does not
// check for a stop; its outputs stay whole: they are renamed into place only when complete).
// Returns true when a stop was requested during the wait.
bool wait_all(std::span<Child> children, const std::atomic<bool>* stop, double grace_seconds = 30.0);

// Send SIGTERM to every child still running.
void terminate_children(std::span<Child> children);

// The last `lines` lines of a log file ("" if unreadable).
std::string log_tail(const std::filesystem::path& log, int lines = 8);

double steady_seconds();

}  // namespace cf::app
