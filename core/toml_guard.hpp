#pragma once
// Why: Debian 12's toml++ 3.3 asserts (or, built with NDEBUG, assumes) on two
// malformed inputs instead of reporting them: a table header '[' that the line
// does not continue, and bare keys holding U+FC00-U+FEFE. Whether the release
// build then rejects them is luck of code generation. So every deck is read
// here first and those two cases are InputErrors with their line, before
// toml++ sees the text.
//
// Contract: parse_toml(text, file) throws InputError(file:line, what) for the
// two cases above (found by a small lexer that knows strings, comments and
// array brackets) and for any toml::parse_error; otherwise it returns the
// table toml::parse gives. Text that never reaches either case is parsed
// exactly as by toml::parse.
#include <string>

#include <toml++/toml.h>

namespace hvi {

void check_toml_text(const std::string& text, const std::string& file);
toml::table parse_toml(const std::string& text, const std::string& file);
toml::table parse_toml_file(const std::string& file);

}  // namespace hvi
