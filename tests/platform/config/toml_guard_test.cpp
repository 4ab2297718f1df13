// The guard in front of toml++ (platform/config/toml_guard.hpp): Debian's toml++ 3.3.0 reaches
// TOML_UNREACHABLE when it asks whether U+00A1..U+0499, U+2C3E..U+3037 or U+FB06..U+FEFE is
// whitespace. The minimal triggers are one character: the two bytes C3 A9 ("é", U+00E9) or the
// three bytes EF B2 BF (U+FCBF) on their own; those code points are refused everywhere at their
// line before toml++ sees them, other non-ASCII outside strings and comments, while other
// non-ASCII in strings and comments (legal TOML) still loads.
#include <gtest/gtest.h>

#include "platform/config/config_loader.hpp"
#include "platform/config/toml_guard.hpp"
#include "platform/config/toml_section.hpp"

namespace aca::config {
namespace {

bool accepted(std::string_view text, std::int64_t* line = nullptr, std::string* why = nullptr) {
  std::int64_t l = 0;
  std::string m;
  const bool ok = check_toml_text(text, l, m);
  if (line != nullptr) *line = l;
  if (why != nullptr) *why = m;
  return ok;
}

TEST(TomlGuard, RefusesTheMinimalTriggersEverywhereAtTheirLine) {
  std::int64_t line = 0;
  std::string why;
  EXPECT_FALSE(accepted("\xEF\xB2\xBF", &line, &why));
  EXPECT_EQ(line, 1);
  EXPECT_EQ(why, "character U+FCBF is not supported (toml++ 3.3; a \\u escape is)");
  EXPECT_FALSE(accepted("\xC3\xA9", &line, &why));
  EXPECT_EQ(why, "character U+00E9 is not supported (toml++ 3.3; a \\u escape is)");
  EXPECT_FALSE(accepted("[loop]\nperiod_ms = 4\n\xEF\xB2\xBF = 1\n", &line));
  EXPECT_EQ(line, 3);
  // Inside a string too: toml++'s scanner reads on past a quote where TOML would stop (fuzzing).
  EXPECT_FALSE(
      accepted("ps = 0\"clowe\xC3\xA9"
               "a_m"));
  EXPECT_FALSE(accepted("name = \"Jos\xC3\xA9\"\n"));
  EXPECT_FALSE(accepted("# \xE3\x80\x81\n"));  // U+3001, block 11
  EXPECT_TRUE(accepted("# \xE3\x80\x80\n"));   // U+3000, which it answers first
}

TEST(TomlGuard, TheTriggerNeverReachesTomlpp) {
  const LoadResult r = load_config_text("\xEF\xB2\xBF", "trigger.toml");
  EXPECT_FALSE(r.config.has_value());
  EXPECT_EQ(r.error,
            "trigger.toml:1: (syntax): character U+FCBF is not supported (toml++ 3.3; a \\u "
            "escape is)");
}

TEST(TomlGuard, RefusesInvalidUtf8AndControlCharacters) {
  std::string why;
  EXPECT_FALSE(accepted("# \xC3\x28\n", nullptr, &why));  // a lead byte without continuation
  EXPECT_EQ(why, "invalid UTF-8 (byte 0xC3)");
  EXPECT_FALSE(accepted("a = \"\xED\xA0\x80\"", nullptr, &why));      // a surrogate
  EXPECT_FALSE(accepted("a = \"\xC0\xAF\"", nullptr, &why));          // overlong
  EXPECT_FALSE(accepted("a = \"\xF4\x90\x80\x80\"", nullptr, &why));  // beyond U+10FFFF
  EXPECT_FALSE(accepted(std::string_view("a = 1\0", 6), nullptr, &why));
  EXPECT_EQ(why, "control character U+0000");
  EXPECT_FALSE(accepted("a = \"\x7f\"", nullptr, &why));
}

TEST(TomlGuard, OtherNonAsciiOnlyInStringsAndComments) {
  std::string why;
  EXPECT_FALSE(accepted("\xE2\x82\xAC = 1\n", nullptr, &why));
  EXPECT_EQ(why, "non-ASCII character U+20AC outside a string or comment");
  EXPECT_TRUE(accepted("name = \"5 \xE2\x82\xAC\" # \xE4\xB8\xAD\n"));  // euro sign, CJK
  EXPECT_TRUE(accepted("name = '\xE2\x82\xAC'\n"));
  EXPECT_TRUE(accepted("name = \"\"\"a\n\xE2\x82\xAC\n\"\"\"\n"));
  EXPECT_TRUE(accepted("name = '''a\n\xE2\x82\xAC'''\n"));
  EXPECT_TRUE(accepted("name = \"a\\\"\xE2\x82\xAC\"\n"));  // an escaped quote does not end it
  EXPECT_TRUE(accepted("name = \"Jos\\u00E9\"\n"));         // the escape of a refused one
  EXPECT_TRUE(accepted("\xEF\xBB\xBFname = 1\n"));          // a byte order mark
  EXPECT_TRUE(accepted("a = 1\r\n\tb = 2\n"));
  // ... and past a string's end it is code again.
  EXPECT_FALSE(accepted("name = \"a\" \xE2\x82\xAC\n"));
  EXPECT_FALSE(accepted("name = \"\"\"a\"\"\"\" \xE2\x82\xAC\n"));
  ErrorSink errors("ok.toml");
  const toml::table t = parse_text("name = \"Jos\\u00E9 \xE2\x82\xAC\"\n", "ok.toml", errors);
  EXPECT_TRUE(errors.ok()) << errors.message();
  EXPECT_EQ(t["name"].value_or(std::string()), "Jos\xC3\xA9 \xE2\x82\xAC");
}

TEST(TomlGuard, SyntaxErrorsStayOneLine) {
  // toml++ quotes what it saw, here a newline.
  const LoadResult r = load_config_text("[loop]\nperiod_ms = n\n", "nl.toml");
  ASSERT_FALSE(r.config.has_value());
  EXPECT_EQ(r.error.find('\n'), std::string::npos) << r.error;
}

TEST(ConfigFile, DirectoryIsAnError) {
  const LoadResult dir = load_config(testing::TempDir());
  EXPECT_FALSE(dir.config.has_value());
  EXPECT_NE(dir.error.find(":0: (file): is a directory"), std::string::npos) << dir.error;
}

}  // namespace
}  // namespace aca::config
