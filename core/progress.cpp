#include "core/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cf {

Log Log::detect(Verbosity v) { return Log{v, ::isatty(::fileno(stderr)) != 0}; }

void Log::write(std::string_view line) const {
  if (terminal) std::fputs("\r\033[K", stderr);  // clear a progress line
  std::fwrite(line.data(), 1, line.size(), stderr);
  std::fputc('\n', stderr);
  std::fflush(stderr);
}

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--";
  if (s < 60) return fmt::format("{:.0f}s", s);
  if (s < 3600) return fmt::format("{:.0f}m{:02.0f}s", std::floor(s / 60), std::fmod(s, 60));
  return fmt::format("{:.0f}h{:02.0f}m", std::floor(s / 3600), std::floor(std::fmod(s, 3600) / 60));
}

Progress::Progress(const Log& log, std::string label, double start, double end, std::string rate_unit)
    : log_(log), label_(std::move(label)), unit_(std::move(rate_unit)), start_(start), end_(end) {
  t0_ = last_ = std::chrono::steady_clock::now();
}

void Progress::update(double t, double work) {
  if (log_.verbosity == Verbosity::quiet) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (log_.terminal ? 0.25 : 10.0)) return;
  last_ = now;
  draw(t, work, false);
}

void Progress::finish(double t, double work) {
  if (log_.verbosity == Verbosity::quiet) return;
  draw(t, work, true);
}

void Progress::draw(double t, double work, bool final) {
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  const double frac = end_ > start_ ? std::clamp((t - start_) / (end_ - start_), 0.0, 1.0) : 1.0;
  const double eta = frac > 0 ? wall * (1.0 - frac) / frac : NAN;
  const double rate = wall > 0 ? work / wall : 0.0;
  const std::string line =
      fmt::format("[{}] {:5.1f} %  t = {:.3f} s of {:.3f} s  {}  {:.3g} {}", label_, 100 * frac, t, end_,
                  final ? "wall " + format_duration(wall) : "ETA " + format_duration(eta), rate, unit_);
  if (log_.terminal && !final) {
    std::fputs(("\r\033[K" + line).c_str(), stderr);
    std::fflush(stderr);
  } else {
    log_.write(line);
  }
}

}  // namespace cf
