// The toml++ guard (core/toml_guard.hpp): the two inputs Debian's toml++ 3.3
// asserts on are InputErrors with their line, and valid TOML that merely looks
// like them (a '[' opening a nested array on its own line, the characters
// inside strings or comments) parses as toml++ parses it.
#include "core/toml_guard.hpp"

#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"

namespace {

std::string refusal(const std::string& text) {
  try {
    hvi::check_toml_text(text, "d.toml");
  } catch (const hvi::InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kU_FC40 = "\xef\xb1\x80";  // ARABIC LIGATURE (presentation form)

TEST(TomlGuard, TheTwoAssertingInputsAreRefusedWithTheirLine) {
  EXPECT_EQ(refusal("name = \"x\"\n[\n"), "d.toml:2: a table header '[' with no name on its line");
  EXPECT_EQ(refusal("a = 1\n  [[ # comment\n"),
            "d.toml:2: a table header '[' with no name on its line");
  EXPECT_NE(refusal("a = 1\n" + kU_FC40 + " = 2\n").find("d.toml:2: character U+FC40"),
            std::string::npos);
  EXPECT_NE(refusal("[t" + kU_FC40 + "]\n").find("d.toml:1: character U+FC40"), std::string::npos);
  EXPECT_NE(refusal(std::string("a = \"\"\"\nline\n\"\"\"\nb") + "\xef\xbb\xbe" + " = 1\n")
                .find("d.toml:4"),
            std::string::npos);  // U+FEFE, after a multi-line string
}

TEST(TomlGuard, ValidTomlThatLooksLikeThemIsParsed) {
  const std::string nested = "a = [\n  [\n    1\n  ]\n]\n[t]\nb = 2 # [\n";
  EXPECT_EQ(refusal(nested), "");
  const toml::table t = hvi::parse_toml(nested, "d.toml");
  EXPECT_EQ(t["a"][0][0].value<int64_t>(), 1);
  EXPECT_EQ(t["t"]["b"].value<int64_t>(), 2);
  const std::string strings = "s = \"" + kU_FC40 + "\"\nm = '''\n[\n'''\n# " + kU_FC40 + "\n";
  EXPECT_EQ(refusal(strings), "");
  EXPECT_EQ(hvi::parse_toml(strings, "d.toml")["s"].value<std::string>(), kU_FC40);
}

TEST(TomlGuard, ParseErrorsAreInputErrorsWithTheirLine) {
  try {
    hvi::parse_toml("a = 1\nb = = 2\n", "d.toml");
    ADD_FAILURE() << "no error";
  } catch (const hvi::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("d.toml:2: ", 0), 0u) << e.what();
  }
}

}  // namespace
