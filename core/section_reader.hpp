#pragma once
// Typed, range-checked reading of one section of a case file. Every key read is recorded with
// the value used (defaults included) in the case's resolved table, so the resolved case is
// complete; `finish()` reports keys that no reader asked for. Errors name the file, the key,
// the value and what is allowed, and are InputError (exit 2).
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "core/toml_value.hpp"

namespace cf {

struct Case;

// Allowed interval of a number, with a description used in errors.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true;
  bool max_inclusive = true;
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), false, true}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
  static Range closed(double a, double b) { return {a, b, true, true}; }
  static Range open_closed(double a, double b) { return {a, b, false, true}; }
  static Range open(double a, double b) { return {a, b, false, false}; }
  bool contains(double x) const;
  std::string describe() const;
};

class SectionReader {
 public:
  // section: "" for the top level, else a table name such as "dem".
  SectionReader(Case& c, std::string section);

  bool has(std::string_view key) const;
  double get_double(std::string_view key, double fallback, Range range = {}, std::string_view unit = "");
  double require_double(std::string_view key, Range range = {}, std::string_view unit = "");
  long get_int(std::string_view key, long fallback, long min = std::numeric_limits<long>::min(),
               long max = std::numeric_limits<long>::max());
  bool get_bool(std::string_view key, bool fallback);
  std::string get_string(std::string_view key, std::string fallback);
  std::string get_choice(std::string_view key, std::string fallback, const std::vector<std::string>& allowed);
  std::vector<double> get_doubles(std::string_view key, std::vector<double> fallback, Range range = {});
  // A number or one of the given words (e.g. lift_speed = 0.5 or "instant").
  // Returns nullopt (and records the word) when the word is given.
  std::optional<double> get_double_or_word(std::string_view key, std::optional<double> fallback, std::string_view word,
                                           Range range = {});

  // Error for a constraint between keys: "file: key = value: message".
  [[noreturn]] void fail(std::string_view key, std::string_view message) const;
  // Report every key of the section that was not read.
  void finish();
  std::string where(std::string_view key) const;  // "file 'x.toml', key dem.time_step"

 private:
  const TomlValue* find(std::string_view key) const;
  void record(std::string_view key, TomlValue value);
  std::string value_text(std::string_view key) const;

  Case& case_;
  std::string section_;
  std::set<std::string, std::less<>> read_;
};

}  // namespace cf
