#include "core/keys.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace cf {

bool Range::contains(double x) const {
  if (!std::isfinite(x)) return false;
  const bool lo = min_inclusive ? x >= min : x > min;
  const bool hi = max_inclusive ? x <= max : x < max;
  return lo && hi;
}

std::string Range::interval() const {
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (has_min && has_max)
    return fmt::format("{}{}, {}{}", min_inclusive ? "[" : "(", min, max, max_inclusive ? "]" : ")");
  if (has_min) return fmt::format("{} {}", min_inclusive ? ">=" : ">", min);
  if (has_max) return fmt::format("{} {}", max_inclusive ? "<=" : "<", max);
  return "finite";
}

std::string Range::describe() const {
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (!has_min && !has_max) return "a finite number";
  return fmt::format("a number {}{}", has_min && has_max ? "in " : "", interval());
}

const KeySpec* KeyTable::find(std::string_view name) const {
  const auto it = std::find_if(keys.begin(), keys.end(), [&](const KeySpec& k) { return k.name == name; });
  return it == keys.end() ? nullptr : &*it;
}

const KeySpec& KeyTable::at(std::string_view name) const {
  const KeySpec* k = find(name);
  if (!k) throw std::logic_error(fmt::format("case key {} is read but not declared", full_key(section, name)));
  return *k;
}

std::vector<std::string> choice_words(const KeySpec& k) { return {k.choices.begin(), k.choices.end()}; }

std::string full_key(std::string_view section, std::string_view key) {
  return section.empty() ? std::string(key) : fmt::format("{}.{}", section, key);
}

std::vector<std::string> names_without_effect(std::initializer_list<const KeyTable*> tables) {
  std::vector<std::string> out;
  for (const KeyTable* t : tables)
    for (const KeySpec& k : t->keys)
      if (!k.changes_results) out.emplace_back(k.name);
  return out;
}

std::vector<std::string> full_names_without_effect(std::span<const KeyTable* const> tables) {
  std::vector<std::string> out;
  for (const KeyTable* t : tables)
    for (const KeySpec& k : t->keys)
      if (!k.changes_results) out.push_back(full_key(t->section, k.name));
  return out;
}

namespace {

std::string quoted_words(const KeySpec& k) {
  std::string s;
  for (const auto& w : choice_words(k)) s += fmt::format("{}\"{}\"", s.empty() ? "" : ", ", w);
  return s;
}

std::string integer_interval(const Range& r) {
  const bool has_max = std::isfinite(r.max);
  if (!has_max) return fmt::format(">= {:.0f}", r.min);
  return fmt::format("{:.0f} .. {:.0f}", r.min, r.max);
}

const char* type_word(KeyType t) {
  static constexpr std::pair<KeyType, const char*> words[] = {{KeyType::real, "number"},
                                                              {KeyType::integer, "integer"},
                                                              {KeyType::boolean, "bool"},
                                                              {KeyType::string, "string"},
                                                              {KeyType::choice, "choice"},
                                                              {KeyType::reals, "numbers"},
                                                              {KeyType::real_or_word, "number or word"}};
  for (const auto& [type, word] : words)
    if (type == t) return word;
  return "";
}

std::string default_cell(const KeySpec& k) {
  if (!k.default_doc.empty()) return std::string(k.default_doc);
  switch (k.type) {
    case KeyType::real:
    case KeyType::integer:
      return fmt::format("{}", k.number);
    case KeyType::boolean:
      return k.number != 0.0 ? "true" : "false";
    case KeyType::string:
    case KeyType::real_or_word:
      return fmt::format("\"{}\"", k.text);
    case KeyType::choice:
      return fmt::format("\"{}\"", choice_words(k).front());
    case KeyType::reals: {
      std::string s;
      for (double x : k.numbers) s += fmt::format("{}{}", s.empty() ? "" : ", ", x);
      return "[" + s + "]";
    }
  }
  return "";
}

std::string allowed_cell(const KeySpec& k) {
  std::string s;
  switch (k.type) {
    case KeyType::real:
      s = k.range.interval();
      break;
    case KeyType::integer:
      s = integer_interval(k.range);
      break;
    case KeyType::boolean:
      s = "true, false";
      break;
    case KeyType::string:
      break;
    case KeyType::choice:
      s = quoted_words(k);
      break;
    case KeyType::reals:
      s = "each " + k.range.interval();
      break;
    case KeyType::real_or_word:
      s = fmt::format("{} or \"{}\"", k.range.interval(), k.text);
      break;
  }
  if (!k.allowed_doc.empty()) s += s.empty() ? std::string(k.allowed_doc) : fmt::format("; {}", k.allowed_doc);
  return s;
}

// A Markdown cell: '|' escaped.
std::string cell(std::string_view s) {
  std::string out;
  for (char ch : s) {
    if (ch == '|') out += '\\';
    out += ch;
  }
  return out;
}

const KeyTable* table_named(std::span<const KeyTable* const> tables, std::string_view marker) {
  for (const KeyTable* t : tables)
    if ((t->section.empty() ? std::string_view("top") : t->section) == marker) return t;
  return nullptr;
}

constexpr std::string_view open_mark = "<!-- keys ", close_mark = "<!-- /keys -->";

}  // namespace

std::string markdown_table(const KeyTable& t) {
  std::string out =
      "| key | type | default | unit | allowed | changes results | meaning |\n|---|---|---|---|---|---|---|\n";
  for (const KeySpec& k : t.keys)
    out += fmt::format("| `{}` | {} | {} | {} | {} | {} | {} |\n", k.name, type_word(k.type), cell(default_cell(k)),
                       cell(k.unit), cell(allowed_cell(k)), k.changes_results ? "yes" : "no", cell(k.meaning));
  return out;
}

std::string regenerate_key_blocks(std::string_view text, std::span<const KeyTable* const> tables) {
  std::string out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t open = text.find(open_mark, pos);
    if (open == std::string_view::npos) break;
    const std::size_t name_end = text.find(" -->", open);
    const std::size_t line_end = text.find('\n', open);
    if (name_end == std::string_view::npos || line_end == std::string_view::npos || name_end > line_end)
      throw std::runtime_error("a '<!-- keys SECTION -->' line is malformed");
    const std::string_view name = text.substr(open + open_mark.size(), name_end - open - open_mark.size());
    const KeyTable* t = table_named(tables, name);
    if (!t) throw std::runtime_error(fmt::format("'<!-- keys {} -->': no such section", name));
    const std::size_t close = text.find(close_mark, line_end);
    if (close == std::string_view::npos)
      throw std::runtime_error(fmt::format("'<!-- keys {} -->' is not closed by '{}'", name, close_mark));
    out += text.substr(pos, line_end + 1 - pos);
    out += markdown_table(*t);
    pos = close;
  }
  out += text.substr(pos);
  return out;
}

std::vector<std::string> sections_without_block(std::string_view text, std::span<const KeyTable* const> tables) {
  std::vector<std::string> out;
  for (const KeyTable* t : tables) {
    const std::string mark =
        fmt::format("{}{} -->", open_mark, t->section.empty() ? std::string_view("top") : t->section);
    if (text.find(mark) == std::string_view::npos) out.emplace_back(t->section.empty() ? "top" : t->section);
  }
  return out;
}

std::string annotated_case(const TomlValue& resolved, std::span<const KeyTable* const> tables) {
  std::string out;
  auto line = [&](const KeyTable* t, const std::string& key, const TomlValue& v) {
    const KeySpec* k = t ? t->find(key) : nullptr;
    std::ostringstream value;  // on one line, 15 significant digits as in resolved_text()
    value << toml::format(v, std::numeric_limits<std::size_t>::max(), 15);
    std::string text = value.str();
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    std::string l = fmt::format("{} = {}", key, text);
    if (k) {
      std::string note = std::string(k->meaning);
      if (!k->unit.empty()) note = fmt::format("{}; {}", k->unit, note);
      if (!k->changes_results) note += " (does not change results)";
      l = fmt::format("{:<40} # {}", l, note);
    }
    out += l + "\n";
  };
  if (!resolved.is_table()) return out;
  const auto& top = resolved.as_table();
  const KeyTable* top_table = table_named(tables, "top");
  for (const auto& [k, v] : top)
    if (!v.is_table()) line(top_table, k, v);
  for (const auto& [section, v] : top) {
    if (!v.is_table()) continue;
    out += fmt::format("\n[{}]\n", section);
    const KeyTable* t = table_named(tables, section);
    for (const auto& [k, x] : v.as_table()) line(t, k, x);
  }
  return out;
}

}  // namespace cf
