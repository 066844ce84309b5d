#include "app/child.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <thread>

#include "core/error.hpp"

extern char** environ;

namespace cf::app {

double steady_seconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

std::filesystem::path self_exe() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path("/proc/self/exe") : p;
}

Child spawn(std::string label, const std::vector<std::string>& argv, const std::filesystem::path& log) {
  // Children share two cores (the DEM and the SH side by side, or several sweep runs):
  // OpenMP threads that sleep at barriers instead of spinning keep them from starving each
  // other. An explicit setting in the environment wins.
  ::setenv("OMP_WAIT_POLICY", "passive", 0);
  Child c;
  c.label = std::move(label);
  c.log = log;
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (!log.empty()) {
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  }
  // The child starts with default signal dispositions (main's handlers are reinstalled by it).
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t def;
  sigemptyset(&def);
  sigaddset(&def, SIGINT);
  sigaddset(&def, SIGTERM);
  posix_spawnattr_setsigdefault(&attr, &def);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);
  const int rc = posix_spawn(&c.pid, argv[0].c_str(), &fa, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw RunError(fmt::format("cannot start {}: {}", argv[0], std::strerror(rc)));
  c.started = steady_seconds();
  return c;
}

namespace {

void reaped(Child& c, int status) {
  c.done = true;
  c.wall_seconds = steady_seconds() - c.started;
  if (WIFEXITED(status))
    c.exit_code = WEXITSTATUS(status);
  else if (WIFSIGNALED(status))
    c.exit_code = 128 + WTERMSIG(status);
}

}  // namespace

int poll_children(std::span<Child> children) {
  int n = 0;
  for (auto& c : children) {
    if (c.done || c.pid <= 0) continue;
    int status = 0;
    const pid_t r = waitpid(c.pid, &status, WNOHANG);
    if (r == c.pid) {
      reaped(c, status);
      ++n;
    } else if (r < 0 && errno == ECHILD) {
      c.done = true;
      c.exit_code = 128;
      ++n;
    }
  }
  return n;
}

void terminate_children(std::span<Child> children) {
  for (auto& c : children)
    if (!c.done && c.pid > 0) kill(c.pid, SIGTERM);
}

bool wait_all(std::span<Child> children, const std::atomic<bool>* stop, double grace_seconds) {
  bool forwarded = false, killed = false;
  double forwarded_at = 0.0;
  for (;;) {
    poll_children(children);
    bool running = false;
    for (const auto& c : children) running = running || !c.done;
    if (!running) return forwarded;
    if (!forwarded && stop && stop->load()) {
      terminate_children(children);
      forwarded = true;
      forwarded_at = steady_seconds();
    }
    if (forwarded && !killed && steady_seconds() - forwarded_at > grace_seconds) {
      for (auto& c : children)
        if (!c.done && c.pid > 0) {
          fmt::print(stderr, "warning: {} did not stop within {:.0f} s of SIGTERM; killing it\n", c.label,
                     grace_seconds);
          kill(c.pid, SIGKILL);
        }
      killed = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

std::string log_tail(const std::filesystem::path& log, int lines) {
  std::ifstream in(log);
  if (!in) return "";
  std::deque<std::string> last;
  std::string line;
  while (std::getline(in, line)) {
    // A progress line drawn with carriage returns: keep its last state.
    const auto cr = line.rfind('\r');
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (line.empty()) continue;
    last.push_back(line);
    if (static_cast<int>(last.size()) > lines) last.pop_front();
  }
  std::string out;
  for (const auto& l : last) out += "  " + l + "\n";
  return out;
}

}  // namespace cf::app
