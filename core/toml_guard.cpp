#include "core/toml_guard.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace hvi {

namespace {

// The code point starting at text[i] (a malformed byte counts as itself) and
// its length in bytes.
std::pair<char32_t, std::size_t> decode(const std::string& text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b = byte(i);
  const std::size_t n = b < 0x80           ? 1
                        : (b >> 5) == 0x6  ? 2
                        : (b >> 4) == 0xe  ? 3
                        : (b >> 3) == 0x1e ? 4
                                           : 1;
  if (n == 1 || i + n > text.size()) return {b, 1};
  char32_t cp = b & (0x7f >> n);
  for (std::size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xc0) != 0x80) return {b, 1};
    cp = cp << 6 | (byte(i + k) & 0x3f);
  }
  return {cp, n};
}

}  // namespace

void check_toml_text(const std::string& text, const std::string& file) {
  int depth = 0;  // open '[' of array values
  std::size_t line = 1;
  bool line_start = true;  // nothing but blanks yet on this line
  std::size_t header_line = 0;
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (c == '\n') {
      ++line, ++i, line_start = true;
      continue;
    }
    if (c == '#') {  // comment: to the end of the line
      while (i < text.size() && text[i] != '\n') ++i;
      continue;
    }
    if (c == '"' || c == '\'') {  // strings, one-line or multi-line, skipped whole
      const bool multi = text.compare(i, 3, std::string(3, c)) == 0;
      const std::string close = multi ? std::string(3, c) : std::string(1, c);
      std::size_t k = i + close.size();
      while (k < text.size()) {
        if (c == '"' && text[k] == '\\') {
          k += 2;
          continue;
        }
        if (!multi && text[k] == '\n') break;  // unterminated: toml++ reports it
        if (text.compare(k, close.size(), close) == 0) break;
        if (text[k] == '\n') ++line;
        ++k;
      }
      i = std::min(text.size(), k + close.size());
      line_start = false;
      continue;
    }
    if (c == '[') {
      if (line_start && depth == 0) {  // a table header: it must go on on this line
        std::size_t k = i;
        while (k < text.size() && text[k] == '[') ++k;
        while (k < text.size() && (text[k] == ' ' || text[k] == '\t')) ++k;
        if (k >= text.size() || text[k] == '\n' || text[k] == '\r' || text[k] == '#')
          throw InputError(file, line, "a table header '[' with no name on its line");
        header_line = line;  // its brackets are not an array's
      }
      if (header_line != line) ++depth;
    } else if (c == ']' && depth > 0 && header_line != line) {
      --depth;
    }
    const auto [cp, n] = decode(text, i);
    if (cp >= 0xFC00 && cp <= 0xFEFE)
      throw InputError(file, line,
                       fmt::format("character U+{:04X} outside a string (a bare key or value "
                                   "may not hold it)",
                                   static_cast<unsigned>(cp)));
    if (c != ' ' && c != '\t' && c != '\r') line_start = false;
    i += n;
  }
}

toml::table parse_toml(const std::string& text, const std::string& file) {
  check_toml_text(text, file);
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw InputError(file, e.source().begin.line, std::string(e.description()));
  }
}

toml::table parse_toml_file(const std::string& file) {
  check_input_file(file);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_toml(ss.str(), file);
}

}  // namespace hvi
