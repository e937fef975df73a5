#pragma once
// A small RAII layer over SQLite for the Vallen readers and writers: every
// failure becomes an InputError naming the file, so a corrupt database is bad
// input, never a crash.
#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace hvi::vallen::sql {

class Database {
 public:
  // Read-only unless `create` (then the file is created or truncated by the caller).
  Database(const std::filesystem::path& path, bool create = false);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  sqlite3* get() const { return db_; }
  const std::string& file() const { return file_; }
  void exec(const std::string& sql) const;
  bool has_table(const std::string& table) const;
  std::set<std::string> columns(const std::string& table) const;
  // InputError "file: table 't' has no column 'c'" for the first missing one.
  void require_columns(const std::string& table, const std::vector<std::string>& names) const;
  // Value of a key in a Key/Value table (ae_globalinfo, tr_globalinfo), as text.
  std::optional<std::string> global(const std::string& table, const std::string& key) const;

 private:
  sqlite3* db_ = nullptr;
  std::string file_;
};

class Statement {
 public:
  Statement(const Database& db, const std::string& sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  bool step();  // true: a row is ready
  void reset();
  void bind(int index, std::int64_t value);
  void bind(int index, double value);
  void bind(int index, const void* blob, std::size_t bytes);
  void bind(int index, const std::string& text);
  void bind_null(int index);
  bool is_null(int column) const;
  std::int64_t integer(int column) const;
  void expect_number(int column) const;
  double real(int column) const;
  std::string text(int column) const;
  const unsigned char* blob(int column, std::size_t& bytes) const;

 private:
  const Database& db_;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace hvi::vallen::sql
