#pragma once
// One writer per run directory (issue 25): DIR/.chuteflow.lock holds the owner's pid, command
// and case hash. A second run into DIR fails at once with an InputError naming the owner; a
// lock whose pid is no longer alive is taken over; a child of the owner (the solvers, compare
// and report that `paired` starts) shares its parent's lock. The owner also removes the
// temporaries that killed processes left in DIR.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace cf::app {

inline constexpr std::string_view lock_name = ".chuteflow.lock";

class RunLock {
 public:
  RunLock(const std::filesystem::path& dir, std::string_view command, std::string_view case_name,
          std::string_view case_text);
  ~RunLock();  // removes the lock if this process took it
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;
  bool owner() const { return owner_; }

 private:
  std::filesystem::path file_;
  bool owner_ = false;
};

bool process_alive(long pid);
// DIR/.chuteflow.lock names a live process: a run is writing into DIR now.
bool run_in_progress(const std::filesystem::path& dir);
// The pid in a temporary's name (.NAME.tmp-PID-N of nc::temporary_name, NAME.tmpPID of the
// report scripts), 0 if the name is not a temporary's.
long temporary_owner(const std::string& filename);
// Remove the temporaries in DIR and its subdirectories one level down whose pid is not alive;
// returns the paths removed.
std::vector<std::filesystem::path> remove_stale_temporaries(const std::filesystem::path& dir);
// FNV-1a 64 of the text, 16 hex digits (the case hash in the lock).
std::string text_hash(std::string_view text);

}  // namespace cf::app
