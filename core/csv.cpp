#include "core/csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace hvi::io {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::vector<std::string> split(std::string_view line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    cells.emplace_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ",") + n;
  return s;
}

}  // namespace

CsvTable read_csv(const std::filesystem::path& path) {
  CsvTable table;
  table.file = path.string();
  check_input_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(table.file, "cannot open file");
  std::string line;
  std::size_t number = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1 && line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0)
      line.erase(0, 3);  // UTF-8 byte order mark from spreadsheet exports
    if (trim(line).empty()) continue;
    auto cells = split(line);
    if (!have_header) {
      for (std::size_t c = 0; c < cells.size(); ++c)
        if (cells[c].empty())
          throw InputError(table.file, number,
                           "empty name in header column " + std::to_string(c + 1));
      table.header = std::move(cells);
      have_header = true;
      continue;
    }
    if (cells.size() != table.header.size())
      throw InputError(table.file, number,
                       "expected " + std::to_string(table.header.size()) + " cells, got " +
                           std::to_string(cells.size()));
    table.rows.push_back({number, std::move(cells)});
  }
  if (!have_header) throw InputError(table.file, "empty file: expected a header line");
  return table;
}

double parse_number(const CsvTable& table, const CsvRow& row, std::size_t column) {
  const std::string& cell = row.cells.at(column);
  double value = 0.0;
  const char* begin = cell.data();
  const char* end = begin + cell.size();
  if (!cell.empty() && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (cell.empty() || ec != std::errc() || ptr != end || !std::isfinite(value))
    throw InputError(
        table.file, row.line,
        "column '" + table.header.at(column) + "': expected a finite number, got '" + cell + "'");
  return value;
}

void expect_header(const CsvTable& table, const std::vector<std::string>& expected,
                   bool allow_more) {
  bool ok = table.header.size() >= expected.size() &&
            (allow_more || table.header.size() == expected.size());
  for (std::size_t i = 0; ok && i < expected.size(); ++i) ok = table.header[i] == expected[i];
  if (!ok)
    throw InputError(table.file, 1,
                     "expected header '" + join(expected) + (allow_more ? ",..." : "") +
                         "', got '" + join(table.header) + "'");
}

}  // namespace hvi::io
