#include "app/run_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string_view>

#include "core/error.hpp"

namespace cf::app {

namespace fs = std::filesystem;

bool process_alive(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

std::string text_hash(std::string_view text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

long to_long(std::string_view s) {
  long v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() ? v : 0;
}

// The pid in a temporary's name: ".NAME.tmp-PID-N" (netCDF writers) or "NAME.tmpPID" (the
// report's); 0 for any other name. (No std::regex: GCC 12 warns inside it under -O2.)
long temporary_owner(const std::string& name) {
  const std::string_view n = name;
  constexpr auto npos = std::string_view::npos;
  if (const auto p = n.rfind(".tmp-"); n.size() > 1 && n[0] == '.' && p != npos && p >= 2) {
    const std::string_view rest = n.substr(p + 5);
    const auto dash = rest.find('-');
    if (dash != npos && all_digits(rest.substr(0, dash)) && all_digits(rest.substr(dash + 1)))
      return to_long(rest.substr(0, dash));
  }
  if (const auto q = n.rfind(".tmp"); q != npos && q >= 1 && all_digits(n.substr(q + 4)))
    return to_long(n.substr(q + 4));
  return 0;
}

std::vector<fs::path> remove_stale_temporaries(const fs::path& dir) {
  std::vector<fs::path> removed;
  std::error_code ec;
  auto sweep = [&](const fs::path& d) {
    for (const auto& e : fs::directory_iterator(d, ec)) {
      const long pid = temporary_owner(e.path().filename().string());
      std::error_code rc;
      if (pid > 0 && !process_alive(pid) && e.is_regular_file(rc) && fs::remove(e.path(), rc))
        removed.push_back(e.path());
    }
  };
  sweep(dir);
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    std::error_code rc;
    if (e.is_directory(rc) && !e.is_symlink(rc)) sweep(e.path());
  }
  return removed;
}

namespace {

struct Holder {
  long pid = 0;
  std::string text;  // the lock file, for the message
};

Holder read_holder(const fs::path& file) {
  Holder h;
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  h.text = ss.str();
  if (const auto k = h.text.find("pid = "); k != std::string::npos) {
    std::size_t e = k + 6;
    while (e < h.text.size() && h.text[e] >= '0' && h.text[e] <= '9') ++e;
    h.pid = to_long(std::string_view(h.text).substr(k + 6, e - k - 6));
  }
  return h;
}

// The lock's lines joined with "; ".
std::string one_line(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return fmt::format("{}", fmt::join(lines, "; "));
}

}  // namespace

bool run_in_progress(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / lock_name, ec) && process_alive(read_holder(dir / lock_name).pid);
}

RunLock::RunLock(const fs::path& dir, std::string_view command, std::string_view case_name, std::string_view case_text)
    : file_(dir / lock_name) {
  const std::time_t now = std::time(nullptr);
  char stamp[64];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  const std::string text = fmt::format(
      "pid = {}\ncommand = \"{}\"\ncase = \"{}\"\ncase_hash = \"{}\"\nstarted = \"{}\"\n",
      static_cast<long>(::getpid()), command, case_name, case_text.empty() ? "-" : text_hash(case_text), stamp);
  // Written under a temporary name and linked to the lock's: the lock appears with its content.
  const fs::path temp = dir / fmt::format(".chuteflow.lock.tmp-{}-0", static_cast<long>(::getpid()));
  {
    std::ofstream out(temp, std::ios::binary);
    out << text;
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(temp, ec);
      throw InputError(fmt::format("--out {}: cannot write the lock file {} (not writable, or the disk is full)",
                                   dir.string(), file_.string()));
    }
  }
  for (int attempt = 0; attempt < 3 && !owner_; ++attempt) {
    if (::link(temp.c_str(), file_.c_str()) == 0) {
      owner_ = true;
      break;
    }
    const int err = errno;
    if (err != EEXIST) {
      std::error_code ec;
      fs::remove(temp, ec);
      throw InputError(fmt::format("--out {}: cannot create the lock file: {}", dir.string(), std::strerror(err)));
    }
    const Holder h = read_holder(file_);
    if (h.pid == static_cast<long>(::getpid()) || (h.pid == static_cast<long>(::getppid()) && process_alive(h.pid))) {
      break;  // this process or its parent holds it: shared
    }
    if (process_alive(h.pid)) {
      std::error_code ec;
      fs::remove(temp, ec);
      throw InputError(fmt::format(
          "--out {}: the run directory is in use by another chuteflow run ({}); wait for it to end or stop it "
          "(kill {}), or choose another --out",
          dir.string(), one_line(h.text), h.pid));
    }
    // Stale (its pid is gone, or the file is unreadable): take it over.
    std::error_code ec;
    fs::remove(file_, ec);
  }
  std::error_code ec;
  fs::remove(temp, ec);
  if (owner_) remove_stale_temporaries(dir);
}

RunLock::~RunLock() {
  if (!owner_) return;
  if (read_holder(file_).pid != static_cast<long>(::getpid())) return;  // taken over meanwhile
  std::error_code ec;
  fs::remove(file_, ec);
}

}  // namespace cf::app
