#pragma once
// Shared by the module tests: run the built `chuteflow` with arguments and collect its exit
// code and output (stdout and stderr together).
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace cf::test {

struct CliResult {
  int code;
  std::string out;
};

// Any shell command (stdout and stderr together); the exit code, or 128 + the signal that
// ended the shell.
inline CliResult run_shell(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  for (std::size_t n; (n = fread(buf.data(), 1, buf.size(), p)) > 0;) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

inline CliResult run_cli(const std::string& args) { return run_shell(std::string(CHUTEFLOW_EXE) + " " + args); }

}  // namespace cf::test
