#pragma once
// A strict reader for the small, headered, comma-separated tables of DESIGN.md.
// Cells are trimmed; blank lines are skipped; every data row must have as many
// cells as the header. Numbers must be finite.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hvi::io {

struct CsvRow {
  std::size_t line = 0;  // 1-based line number in the file
  std::vector<std::string> cells;
};

struct CsvTable {
  std::string file;
  std::vector<std::string> header;
  std::vector<CsvRow> rows;
};

// Throws InputError for a missing/empty file, an empty header cell, or a ragged row.
CsvTable read_csv(const std::filesystem::path& path);

// A finite number, or InputError "file:line: column 'name': expected a finite number, got 'x'".
double parse_number(const CsvTable& table, const CsvRow& row, std::size_t column);

// Checks that the header starts with `expected` (exactly these names, in order)
// and, unless allow_more, has nothing else.
void expect_header(const CsvTable& table, const std::vector<std::string>& expected,
                   bool allow_more = false);

}  // namespace hvi::io
