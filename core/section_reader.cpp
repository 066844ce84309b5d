#include "core/section_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/case.hpp"
#include "core/error.hpp"

namespace cf {

SectionReader::SectionReader(Case& c, std::string section) : case_(c), section_(std::move(section)) {
  if (!section_.empty()) {
    auto& raw = case_.raw.as_table();
    auto it = raw.find(section_);
    if (it != raw.end() && !it->second.is_table())
      throw InputError(fmt::format("{}: '{}' must be a table ([{}]), not a value", case_.source, section_, section_));
  }
}

SectionReader::SectionReader(Case& c, const KeyTable& table) : SectionReader(c, std::string(table.section)) {
  table_ = &table;
}

const KeySpec& SectionReader::spec(std::string_view key, KeyType type, bool with_fallback) const {
  if (!table_) throw std::logic_error(fmt::format("[{}] is read without its key table", section_));
  const KeySpec& k = table_->at(key);
  if (k.type != type)
    throw std::logic_error(fmt::format("case key {} is read as another type", full_key(section_, key)));
  if (with_fallback == k.default_doc.empty())
    throw std::logic_error(
        fmt::format("case key {}: a default that depends on other keys is declared by default_doc "
                    "and given by the reader, a fixed one by the table",
                    full_key(section_, key)));
  return k;
}

double SectionReader::real(std::string_view key) {
  const KeySpec& k = spec(key, KeyType::real, false);
  return get_double(key, k.number, k.range, k.unit);
}

double SectionReader::real(std::string_view key, double fallback) {
  const KeySpec& k = spec(key, KeyType::real, true);
  if (!has(key) && !k.range.contains(fallback)) derived_default_fails(k, fmt::format("{:g}", fallback));
  return get_double(key, fallback, k.range, k.unit);
}

void SectionReader::derived_default_fails(const KeySpec& k, const std::string& value) const {
  fail(k.name, fmt::format("not given; its default ({}) is {} here, outside {}: change the keys it follows from, or "
                           "give it",
                           k.default_doc, value, k.range.interval()));
}

namespace {
long bound(double x, long infinite) { return std::isfinite(x) ? static_cast<long>(x) : infinite; }
}  // namespace

long SectionReader::integer(std::string_view key) {
  const KeySpec& k = spec(key, KeyType::integer, false);
  return get_int(key, static_cast<long>(k.number), bound(k.range.min, std::numeric_limits<long>::min()),
                 bound(k.range.max, std::numeric_limits<long>::max()));
}

long SectionReader::integer(std::string_view key, long fallback) {
  const KeySpec& k = spec(key, KeyType::integer, true);
  if (!has(key) && !k.range.contains(static_cast<double>(fallback)))
    derived_default_fails(k, fmt::format("{}", fallback));
  return get_int(key, fallback, bound(k.range.min, std::numeric_limits<long>::min()),
                 bound(k.range.max, std::numeric_limits<long>::max()));
}

bool SectionReader::flag(std::string_view key) {
  return get_bool(key, spec(key, KeyType::boolean, false).number != 0.0);
}

std::string SectionReader::text(std::string_view key) {
  return get_string(key, std::string(spec(key, KeyType::string, false).text));
}

std::string SectionReader::choice(std::string_view key) {
  const std::vector<std::string> words = choice_words(spec(key, KeyType::choice, false));
  return get_choice(key, words.front(), words);
}

std::vector<double> SectionReader::reals(std::string_view key) {
  const KeySpec& k = spec(key, KeyType::reals, false);
  return get_doubles(key, std::vector<double>(k.numbers.begin(), k.numbers.end()), k.range);
}

std::optional<double> SectionReader::real_or_word(std::string_view key) {
  const KeySpec& k = spec(key, KeyType::real_or_word, false);
  return get_double_or_word(key, std::nullopt, k.text, k.range);
}

std::string SectionReader::where(std::string_view key) const {
  const std::string full = section_.empty() ? std::string(key) : section_ + "." + std::string(key);
  const bool from_set = std::find(case_.overridden.begin(), case_.overridden.end(), full) != case_.overridden.end();
  if (from_set) return fmt::format("--set {} (case {})", full, case_.source);
  return fmt::format("{}: key {}", case_.source, full);
}

const TomlValue* SectionReader::find(std::string_view key) const {
  const TomlTable* table = &case_.raw.as_table();
  if (!section_.empty()) {
    auto it = table->find(section_);
    if (it == table->end()) return nullptr;
    table = &it->second.as_table();
  }
  auto it = table->find(std::string(key));
  return it == table->end() ? nullptr : &it->second;
}

bool SectionReader::has(std::string_view key) const { return find(key) != nullptr; }

void SectionReader::record(std::string_view key, TomlValue value) {
  read_.insert(std::string(key));
  TomlTable* table = &case_.resolved.as_table();
  if (!section_.empty()) {
    auto& sub = (*table)[section_];
    if (!sub.is_table()) sub = TomlTable{};
    table = &sub.as_table();
  }
  (*table)[std::string(key)] = std::move(value);
}

std::string SectionReader::value_text(std::string_view key) const {
  const TomlValue* v = find(key);
  if (!v) return "(missing)";
  return toml_text(*v);  // one line, arrays and tables too
}

void SectionReader::fail(std::string_view key, std::string_view message) const {
  throw InputError(fmt::format("{} = {}: {}", where(key), value_text(key), message));
}

static const char* type_name(const TomlValue& v) {
  static constexpr std::pair<toml::value_t, const char*> names[] = {
      {toml::value_t::boolean, "a boolean"}, {toml::value_t::integer, "an integer"},
      {toml::value_t::floating, "a number"}, {toml::value_t::string, "a string"},
      {toml::value_t::array, "an array"},    {toml::value_t::table, "a table"}};
  for (const auto& [type, name] : names)
    if (type == v.type()) return name;
  return "a date or time";
}

double SectionReader::get_double(std::string_view key, double fallback, Range range, std::string_view unit) {
  const TomlValue* v = find(key);
  double x = fallback;
  if (v) {
    if (v->is_floating())
      x = v->as_floating();
    else if (v->is_integer())
      x = static_cast<double>(v->as_integer());
    else
      fail(key,
           fmt::format("expected {} ({}), got {}", range.describe(), unit.empty() ? "number" : unit, type_name(*v)));
    if (std::abs(x) == std::numeric_limits<double>::max())  // how the parser stores an overflow such as 1e999
      fail(key, fmt::format("beyond the range of a double (read as {:g}); must be {}{}", x, range.describe(),
                            unit.empty() ? "" : fmt::format(" ({})", unit)));
  }
  if (v && !range.contains(x))
    fail(key, fmt::format("must be {}{}", range.describe(), unit.empty() ? "" : fmt::format(" ({})", unit)));
  record(key, TomlValue(x));
  return x;
}

double SectionReader::require_double(std::string_view key, Range range, std::string_view unit) {
  if (!find(key))
    fail(key, fmt::format("required: {}{}", range.describe(), unit.empty() ? "" : fmt::format(" ({})", unit)));
  return get_double(key, 0.0, range, unit);
}

long SectionReader::get_int(std::string_view key, long fallback, long min, long max) {
  const TomlValue* v = find(key);
  long x = fallback;
  if (v) {
    if (!v->is_integer()) fail(key, fmt::format("expected an integer in [{}, {}], got {}", min, max, type_name(*v)));
    x = static_cast<long>(v->as_integer());
    // The parser clamps an integer beyond 64 bits (99999999999999999999) to the extremes.
    if (x == std::numeric_limits<long>::max() || x == std::numeric_limits<long>::min())
      fail(key, fmt::format("beyond the range of a 64-bit integer; must be an integer in [{}, {}]", min, max));
    if (x < min || x > max) fail(key, fmt::format("must be an integer in [{}, {}]", min, max));
  }
  record(key, TomlValue(static_cast<toml::integer>(x)));
  return x;
}

bool SectionReader::get_bool(std::string_view key, bool fallback) {
  const TomlValue* v = find(key);
  bool x = fallback;
  if (v) {
    if (!v->is_boolean()) fail(key, fmt::format("expected true or false, got {}", type_name(*v)));
    x = v->as_boolean();
  }
  record(key, TomlValue(x));
  return x;
}

std::string SectionReader::get_string(std::string_view key, std::string fallback) {
  const TomlValue* v = find(key);
  std::string x = std::move(fallback);
  if (v) {
    if (!v->is_string()) fail(key, fmt::format("expected a string, got {}", type_name(*v)));
    x = v->as_string().str;
  }
  record(key, TomlValue(x));
  return x;
}

std::string SectionReader::get_choice(std::string_view key, std::string fallback,
                                      const std::vector<std::string>& allowed) {
  const TomlValue* v = find(key);
  std::string x = std::move(fallback);
  auto list = [&] {
    std::string s;
    for (const auto& a : allowed) s += (s.empty() ? "\"" : ", \"") + a + "\"";
    return s;
  };
  if (v) {
    if (!v->is_string()) fail(key, fmt::format("expected one of {}, got {}", list(), type_name(*v)));
    x = v->as_string().str;
    if (std::find(allowed.begin(), allowed.end(), x) == allowed.end())
      fail(key, fmt::format("must be one of {}", list()));
  }
  record(key, TomlValue(x));
  return x;
}

std::vector<double> SectionReader::get_doubles(std::string_view key, std::vector<double> fallback, Range range) {
  const TomlValue* v = find(key);
  std::vector<double> x = std::move(fallback);
  if (v) {
    if (!v->is_array()) fail(key, fmt::format("expected an array of numbers, got {}", type_name(*v)));
    x.clear();
    for (const auto& e : v->as_array()) {
      if (e.is_floating())
        x.push_back(e.as_floating());
      else if (e.is_integer())
        x.push_back(static_cast<double>(e.as_integer()));
      else
        fail(key, fmt::format("expected an array of numbers, found {}", type_name(e)));
      if (!range.contains(x.back())) fail(key, fmt::format("every entry must be {}", range.describe()));
    }
  }
  TomlValue::array_type arr;
  for (double d : x) arr.emplace_back(d);
  record(key, TomlValue(arr));
  return x;
}

std::optional<double> SectionReader::get_double_or_word(std::string_view key, std::optional<double> fallback,
                                                        std::string_view word, Range range) {
  const TomlValue* v = find(key);
  if (v && v->is_string()) {
    if (v->as_string().str != word) fail(key, fmt::format("expected {} or \"{}\"", range.describe(), word));
    record(key, TomlValue(std::string(word)));
    return std::nullopt;
  }
  if (!v && !fallback) {
    record(key, TomlValue(std::string(word)));
    return std::nullopt;
  }
  return get_double(key, fallback.value_or(0.0), range);
}

void SectionReader::finish() {
  const TomlTable* table = &case_.raw.as_table();
  if (!section_.empty()) {
    auto it = table->find(section_);
    if (it == table->end()) return;
    table = &it->second.as_table();
  }
  for (const auto& [k, v] : *table) {
    if (read_.count(k)) continue;
    if (section_.empty() && v.is_table()) continue;  // sections are checked by their readers
    std::vector<std::string> known(read_.begin(), read_.end());
    std::string list;
    for (const auto& s : known) list += (list.empty() ? "" : ", ") + s;
    throw InputError(fmt::format("{}: unknown key{}; known keys here: {}", where(k),
                                 section_.empty() ? "" : fmt::format(" in [{}]", section_), list));
  }
}

}  // namespace cf
