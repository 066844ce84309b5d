// Each case key declared once (core/keys.hpp): the docs, the readers, `check -v`, the reuse
// stamps and the DEM's state keys all come from the key tables.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "app/full_case.hpp"
#include "app/stamp.hpp"
#include "core/case.hpp"
#include "core/keys.hpp"
#include "core/section_reader.hpp"
#include "dem/release.hpp"
#include "tests/support/files.hpp"

using namespace cf;

namespace {

using cf::test::read_text;

const KeyTable* table_of(std::string_view section) {
  for (const KeyTable* t : app::key_tables())
    if (t->section == section) return t;
  return nullptr;
}

// Every key of a resolved case (what the readers read) is declared in its section's table.
void expect_every_key_declared(const TomlValue& resolved, const std::string& where) {
  for (const auto& [k, v] : resolved.as_table()) {
    if (!v.is_table()) {
      EXPECT_NE(table_of("")->find(k), nullptr) << where << ": top-level key " << k << " is read but not declared";
      continue;
    }
    const KeyTable* t = table_of(k);
    ASSERT_NE(t, nullptr) << where << ": section [" << k << "] has no key table";
    for (const auto& [name, x] : v.as_table())
      EXPECT_NE(t->find(name), nullptr) << where << ": " << k << "." << name << " is read but not declared";
  }
}

}  // namespace

TEST(Keys, CaseFilesDocIsGenerated) {
  const std::string path = CHUTEFLOW_SOURCE_DIR "/docs/case-files.md";
  const std::string doc = read_text(path);
  ASSERT_FALSE(doc.empty()) << path;
  EXPECT_TRUE(sections_without_block(doc, app::key_tables()).empty())
      << "a section of the key tables is not in " << path;
  // Every documented key is declared and every declared key documented, with today's default,
  // range and meaning: the blocks are exactly what the tables give.
  EXPECT_EQ(regenerate_key_blocks(doc, app::key_tables()), doc)
      << path << " is out of date: build/release/chuteflow keys docs/case-files.md > /tmp/cf.md && mv /tmp/cf.md "
      << path;
}

TEST(Keys, KeysCommandRegeneratesTheDoc) {
  const std::string path = CHUTEFLOW_SOURCE_DIR "/docs/case-files.md";
  FILE* p = popen((std::string(CHUTEFLOW_EXE) + " keys " + path).c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  EXPECT_EQ(pclose(p), 0);
  EXPECT_EQ(out, read_text(path));
}

TEST(Keys, EveryKeyReadIsDeclared) {
  expect_every_key_declared(app::load_case("", {}).base.resolved, "default case");
  for (const auto& e : std::filesystem::directory_iterator(CHUTEFLOW_SOURCE_DIR "/cases"))
    if (e.path().extension() == ".toml")
      expect_every_key_declared(app::load_case(e.path().string(), {}).base.resolved, e.path().string());
  // The other branches of the readers: a plane chute, a lifted cap, particles from a file.
  expect_every_key_declared(
      app::load_case("", {"chute.shape=\"plane\"", "release.lift_speed=0.5", "dem.ball_normal_stiffness=2400"})
          .base.resolved,
      "plane case");
}

TEST(Keys, EveryDeclaredKeyIsReadWithItsDefault) {
  // A case with no key given: every declared key but those of the other shape is resolved, and a
  // fixed default is the table's.
  const Case c = app::complete_case(read_case_text("[dam]\n", "empty.toml")).base;
  const std::set<std::string> other_shape = {"chute.length"};
  for (const KeyTable* t : app::key_tables()) {
    const TomlValue* section = t->section.empty() ? &c.resolved : nullptr;
    if (!section) {
      const auto it = c.resolved.as_table().find(std::string(t->section));
      ASSERT_NE(it, c.resolved.as_table().end()) << t->section;
      section = &it->second;
    }
    for (const KeySpec& k : t->keys) {
      const std::string full = full_key(t->section, k.name);
      const auto it = section->as_table().find(std::string(k.name));
      if (other_shape.count(full)) {
        EXPECT_EQ(it, section->as_table().end()) << full;
        continue;
      }
      ASSERT_NE(it, section->as_table().end()) << full << " is declared but not read";
      if (!k.default_doc.empty()) continue;
      const TomlValue& v = it->second;
      if (k.type == KeyType::real) {
        EXPECT_EQ(v.as_floating(), k.number) << full;
      }
      if (k.type == KeyType::integer) {
        EXPECT_EQ(static_cast<double>(v.as_integer()), k.number) << full;
      }
      if (k.type == KeyType::boolean) {
        EXPECT_EQ(v.as_boolean(), k.number != 0.0) << full;
      }
      if (k.type == KeyType::choice) {
        EXPECT_EQ(v.as_string().str, choice_words(k).front()) << full;
      }
    }
  }
}

TEST(Keys, CheckVerboseIsTheResolvedCaseAnnotated) {
  const app::FullCase fc = app::load_case("", {"dem.retarding_time=0.02"});
  const std::string text = annotated_case(fc.base.resolved, app::key_tables());
  EXPECT_NE(text.find("# N/m; contact stiffness k_n"), std::string::npos) << text;
  EXPECT_NE(text.find("OpenMP threads, 0 = all cores (does not change results)"), std::string::npos);
  // The comments aside, it is the resolved case: it reads back to the same case.
  const app::FullCase again = app::complete_case(read_case_text(text, "annotated"));
  EXPECT_EQ(again.base.resolved_text(), fc.base.resolved_text());
}

TEST(Keys, StampsAndStateKeysIgnoreExactlyTheKeysThatDoNotChangeResults) {
  const std::vector<std::string> ignored = app::stamp_rule(app::Output::dem).ignored_keys;
  const std::vector<std::string> expected = full_names_without_effect(app::key_tables());
  EXPECT_EQ(ignored, expected);
  // dem.max_speed only stops a run that went wrong: the stamp, the settled cap and the
  // checkpoint all ignore it (before the table the stamp did not).
  const Case a = app::load_case("", {}).base, b = app::load_case("", {"dem.max_speed=80"}).base;
  EXPECT_TRUE(
      app::stamp_matches(app::parse_stamp(a.resolved_text()), b.resolved, b.raw, app::stamp_rule(app::Output::dem)));
  EXPECT_EQ(dem::settled_key(a), dem::settled_key(b));
  // A key that changes results is seen by all of them.
  const Case k = app::load_case("", {"dem.normal_stiffness=1300"}).base;
  EXPECT_FALSE(
      app::stamp_matches(app::parse_stamp(a.resolved_text()), k.resolved, k.raw, app::stamp_rule(app::Output::dem)));
  EXPECT_NE(dem::settled_key(a), dem::settled_key(k));
}

TEST(Keys, ReaderRefusesAnUndeclaredKey) {
  Case c = read_case_text("", "t.toml");
  SectionReader r(c, *table_of("dem"));
  EXPECT_THROW(r.real("no_such_key"), std::logic_error);
  EXPECT_THROW(r.integer("normal_stiffness"), std::logic_error);  // declared as a number
  EXPECT_THROW(r.real("shear_stiffness"), std::logic_error);      // its default depends on k_n
}
