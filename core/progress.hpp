#pragma once
// Logging and progress reporting. A Log is a plain value passed to the code that reports;
// messages go to stderr. Progress draws one updating line on a terminal (percent, simulated
// time, ETA, rate) and prints plain periodic lines otherwise; quiet silences both.
#include <fmt/format.h>

#include <chrono>
#include <string>
#include <utility>

namespace cf {

enum class Verbosity { quiet, normal, verbose };

struct Log {
  Verbosity verbosity = Verbosity::normal;
  bool terminal = false;  // stderr is a terminal

  static Log detect(Verbosity v);
  void write(std::string_view line) const;
  template <class... A>
  void info(fmt::format_string<A...> f, A&&... a) const {
    if (verbosity != Verbosity::quiet) write(fmt::format(f, std::forward<A>(a)...));
  }
  template <class... A>
  void debug(fmt::format_string<A...> f, A&&... a) const {
    if (verbosity == Verbosity::verbose) write(fmt::format(f, std::forward<A>(a)...));
  }
  template <class... A>
  void warn(fmt::format_string<A...> f, A&&... a) const {
    write("warning: " + fmt::format(f, std::forward<A>(a)...));  // warnings survive -q
  }
};

class Progress {
 public:
  // label: "dem", "sh"; end: simulated end time in s; rate_unit: e.g. "particle-steps/s".
  Progress(const Log& log, std::string label, double start, double end, std::string rate_unit);
  // t: simulated time reached; work: cumulative work units (for the rate).
  void update(double t, double work);
  void finish(double t, double work);

 private:
  void draw(double t, double work, bool final);
  const Log& log_;
  std::string label_, unit_;
  double start_, end_;
  std::chrono::steady_clock::time_point t0_, last_;
  double last_percent_ = -1.0;
};

std::string format_duration(double seconds);

}  // namespace cf
