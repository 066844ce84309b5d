// Hostile input (issue 25): a few hundred mutations of the real case files and of `--set`
// values, each run through `chuteflow check`, must exit 0 (valid) or 2 (bad input, with an
// "error:" message), never crash, hang or print a trace. The mutations are drawn from a fixed
// seed, so a failure is reproducible; the case that failed is kept in the test's output.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "app/full_case.hpp"
#include "tests/support/files.hpp"

namespace fs = std::filesystem;

namespace {

// Fewer runs under the sanitizers (each check runs several times slower there).
#if defined(__SANITIZE_ADDRESS__)
constexpr int runs = 80;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr int runs = 80;
#else
constexpr int runs = 200;
#endif
#else
constexpr int runs = 200;
#endif

using cf::test::read_text;

// Single-quoted for /bin/sh.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

const std::vector<std::string> extreme_values = {"1e308",
                                                 "-1e308",
                                                 "1e999",
                                                 "-1e999",
                                                 "1e-300",
                                                 "5e-324",
                                                 "0",
                                                 "-0.0",
                                                 "-1",
                                                 "nan",
                                                 "inf",
                                                 "-inf",
                                                 "99999999999999999999",
                                                 "9223372036854775807",
                                                 "-9223372036854775808",
                                                 "0x7fffffffffffffff",
                                                 "1e30",
                                                 "1_000_000",
                                                 "3.0e+20"};
const std::vector<std::string> swapped_values = {"true",     "\"text\"",    "[1, 2]",      "{a = 1}", "1979-05-27",
                                                 "07:32:00", "[]",          "{}",          "\"\"",    "[[1], [2]]",
                                                 "'lit'",    "\"\\u0000\"", "\"\xff\xfe\""};

std::string nested(std::mt19937& rng) {
  const int depth[] = {8, 63, 65, 200, 4000, 10000};
  const int d = depth[rng() % 6];
  const bool table = rng() % 2;
  std::string s;
  for (int i = 0; i < d; ++i) s += table ? "{a = " : "[";
  s += "1";
  for (int i = 0; i < d; ++i) s += table ? "}" : "]";
  return s;
}

std::string pick(std::mt19937& rng, const std::vector<std::string>& v) { return v[rng() % v.size()]; }

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream is(text);
  for (std::string l; std::getline(is, l);) out.push_back(l);
  return out;
}

std::string join(const std::vector<std::string>& lines, const std::string& eol = "\n") {
  std::string s;
  for (const auto& l : lines) s += l + eol;
  return s;
}

// Replace the value of one `key = value` line.
std::string replace_value(const std::string& text, std::mt19937& rng, const std::string& value) {
  std::vector<std::string> lines = lines_of(text);
  std::vector<std::size_t> kv;
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].find('=') != std::string::npos && lines[i][0] != '#') kv.push_back(i);
  if (kv.empty()) return text;
  std::string& l = lines[kv[rng() % kv.size()]];
  l = l.substr(0, l.find('=') + 1) + " " + value;
  return join(lines);
}

std::string mutate(const std::string& text, std::mt19937& rng) {
  std::vector<std::string> lines = lines_of(text);
  switch (rng() % 9) {
    case 0:  // truncation
      return text.substr(0, rng() % (text.size() + 1));
    case 1:  // type swap
      return replace_value(text, rng, pick(rng, swapped_values));
    case 2:  // extreme numbers
      return replace_value(text, rng, pick(rng, extreme_values));
    case 3:  // nesting
      return rng() % 2 ? replace_value(text, rng, nested(rng)) : text + "\n[dem]\nx = " + nested(rng) + "\n";
    case 4: {  // encodings: BOM, CRLF, UTF-16, invalid UTF-8, NUL, control bytes
      switch (rng() % 5) {
        case 0:
          return "\xef\xbb\xbf" + text;
        case 1:
          return join(lines, "\r\n");
        case 2: {
          std::string u16 = "\xff\xfe";
          for (char c : text) u16 += std::string(1, c) + '\0';
          return u16;
        }
        case 3: {
          std::string s = text;
          s.insert(rng() % (s.size() + 1), rng() % 2 ? std::string("\xc3\x28") : std::string(1, '\0'));
          return s;
        }
        default: {
          std::string s = text;
          for (int i = 0; i < 5; ++i) s[rng() % s.size()] = static_cast<char>(rng() % 256);
          return s;
        }
      }
    }
    case 5:  // a duplicated line (a duplicate key or section)
      if (!lines.empty())
        lines.insert(lines.begin() + static_cast<long>(rng() % lines.size()), lines[rng() % lines.size()]);
      return join(lines);
    case 6:  // a dropped line
      if (!lines.empty()) lines.erase(lines.begin() + static_cast<long>(rng() % lines.size()));
      return join(lines);
    case 7:  // an unknown or misplaced section
      return text + (rng() % 2 ? "\n[nosuch]\na = 1\n" : "\n[dem.sub]\na = 1\n");
    default:  // a key name mangled
      return replace_value(text, rng, "1") + "\nchute = 3\n";
  }
}

struct Result {
  int code = -1;
  std::string err;
};

// Runs `chuteflow check` with the arguments, at most 30 s (a hang exits 124).
Result run_check(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd =
      "timeout 30 " + std::string(CHUTEFLOW_EXE) + " check -q " + args + " > /dev/null 2> " + quoted(err.string());
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.err = read_text(err);
  return r;
}

void expect_clean(const Result& r, const std::string& what) {
  EXPECT_TRUE(r.code == 0 || r.code == 2) << what << "\nexit " << r.code << "\n" << r.err;
  if (r.code == 2) {
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << what << "\n" << r.err;
  }
  EXPECT_EQ(r.err.find("terminate called"), std::string::npos) << what << "\n" << r.err;
  EXPECT_EQ(r.err.find("Sanitizer"), std::string::npos) << what << "\n" << r.err;
}

}  // namespace

TEST(Fuzz, MutatedCaseFilesExitZeroOrTwo) {
  std::vector<std::string> cases;
  for (const auto& e : fs::directory_iterator(CHUTEFLOW_SOURCE_DIR "/cases"))
    if (e.path().extension() == ".toml") cases.push_back(read_text(e.path()));
  ASSERT_FALSE(cases.empty());
  const fs::path dir = cf::test::fresh_dir("fuzz");
  std::mt19937 rng(25);  // issue 25
  int valid = 0, refused = 0;
  for (int i = 0; i < runs; ++i) {
    std::string text = pick(rng, cases);
    const int n = 1 + static_cast<int>(rng() % 3);
    for (int k = 0; k < n; ++k) text = mutate(text, rng);
    const fs::path f = dir / "case.toml";
    std::ofstream(f, std::ios::binary) << text;
    const Result r = run_check(quoted(f.string()), dir);
    expect_clean(r, "mutation " + std::to_string(i) + ":\n" + text.substr(0, 2000));
    (r.code == 0 ? valid : refused) += 1;
    if (HasFailure()) break;
  }
  fs::remove_all(dir);
  // The mutations reach both outcomes (a generator that only breaks the syntax tests little).
  EXPECT_GT(valid, runs / 20);
  EXPECT_GT(refused, runs / 4);
}

TEST(Fuzz, MutatedSetValuesExitZeroOrTwo) {
  // Every declared key with a hostile value: extreme numbers, swapped types, nesting, newlines.
  std::vector<std::string> keys;
  for (const cf::KeyTable* t : cf::app::key_tables())
    for (const cf::KeySpec& k : t->keys) keys.push_back(cf::full_key(t->section, k.name));
  const fs::path dir = cf::test::fresh_dir("fuzz_set");
  std::mt19937 rng(2025);
  for (int i = 0; i < runs / 2; ++i) {
    std::string value;
    switch (rng() % 4) {
      case 0:
        value = pick(rng, extreme_values);
        break;
      case 1:
        value = pick(rng, swapped_values);
        break;
      case 2:
        value = nested(rng);
        break;
      default:
        value = pick(rng, extreme_values) + (rng() % 2 ? "\n" : "\nx = 1");
    }
    std::string key = pick(rng, keys);
    if (rng() % 8 == 0) key += ".sub";
    const std::string arg = "--set " + quoted(key + "=" + value);
    expect_clean(run_check(arg, dir), arg);
    if (HasFailure()) break;
  }
  fs::remove_all(dir);
}
