#include "vallen/sqlite.hpp"

#include <fmt/format.h>

#include <fstream>

#include "core/error.hpp"

namespace hvi::vallen::sql {

namespace {

std::string message(sqlite3* db) {
  return db ? sqlite3_errmsg(db) : "out of memory";
}

}  // namespace

Database::Database(const std::filesystem::path& path, bool create) : file_(path.string()) {
  if (!create) {
    // sqlite3 opens anything and fails at the first query; say what the file is not.
    check_input_file(path);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(file_, "cannot open file");
    char magic[16] = {};
    in.read(magic, sizeof magic);
    if (in.gcount() != 16 || std::string(magic, 15) != "SQLite format 3")
      throw InputError(file_, "not an SQLite database (a Vallen .pridb/.tradb is SQLite 3)");
  }
  const int flags = create ? SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE : SQLITE_OPEN_READONLY;
  if (sqlite3_open_v2(file_.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string why = message(db_);
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(file_, "cannot open database: " + why);
  }
  // A crafted file may hold pathological structures; bound the work it can cause.
  sqlite3_limit(db_, SQLITE_LIMIT_LENGTH, 1 << 30);
}

Database::~Database() {
  sqlite3_close(db_);
}

void Database::exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string why = err ? err : message(db_);
    sqlite3_free(err);
    throw InputError(file_, why);
  }
}

bool Database::has_table(const std::string& table) const {
  Statement q(*this,
              "SELECT count(*) FROM sqlite_master WHERE type IN ('table','view') AND name = ?");
  q.bind(1, table);
  return q.step() && q.integer(0) > 0;
}

std::set<std::string> Database::columns(const std::string& table) const {
  std::set<std::string> out;
  Statement st(*this, "PRAGMA table_info(\"" + table + "\")");
  while (st.step()) out.insert(st.text(1));
  return out;
}

void Database::require_columns(const std::string& table,
                               const std::vector<std::string>& names) const {
  if (!has_table(table)) throw InputError(file_, "no table '" + table + "'");
  const auto have = columns(table);
  for (const auto& n : names)
    if (!have.count(n)) throw InputError(file_, "table '" + table + "' has no column '" + n + "'");
}

std::optional<std::string> Database::global(const std::string& table,
                                            const std::string& key) const {
  require_columns(table, {"Key", "Value"});
  Statement st(*this, "SELECT Value FROM \"" + table + "\" WHERE Key = ?");
  st.bind(1, key);
  if (!st.step() || st.is_null(0)) return std::nullopt;
  return st.text(0);
}

Statement::Statement(const Database& db, const std::string& sql) : db_(db) {
  if (sqlite3_prepare_v2(db.get(), sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) {
    const std::string why = message(db.get());
    sqlite3_finalize(stmt_);
    stmt_ = nullptr;
    throw InputError(db.file(), why);
  }
}

Statement::~Statement() {
  sqlite3_finalize(stmt_);
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  throw InputError(db_.file(), message(db_.get()));
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

void Statement::bind(int index, std::int64_t value) {
  sqlite3_bind_int64(stmt_, index, value);
}
void Statement::bind(int index, double value) {
  sqlite3_bind_double(stmt_, index, value);
}
void Statement::bind(int index, const void* blob, std::size_t bytes) {
  sqlite3_bind_blob64(stmt_, index, blob, bytes, SQLITE_TRANSIENT);
}
void Statement::bind(int index, const std::string& text) {
  sqlite3_bind_text64(stmt_, index, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8);
}
void Statement::bind_null(int index) {
  sqlite3_bind_null(stmt_, index);
}

bool Statement::is_null(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}
// SQLite converts text to 0 silently ('abc' as a time would be a hit at t = 0):
// a number column holding text or a blob is bad input. NULL stays 0, as the
// callers that allow it test is_null first.
void Statement::expect_number(int column) const {
  const int type = sqlite3_column_type(stmt_, column);
  if (type == SQLITE_INTEGER || type == SQLITE_FLOAT || type == SQLITE_NULL) return;
  const char* file = sqlite3_db_filename(sqlite3_db_handle(stmt_), "main");
  const char* name = sqlite3_column_name(stmt_, column);
  const char* table = sqlite3_column_table_name(stmt_, column);
  throw InputError(file ? file : "database",
                   fmt::format("column {} of {}: expected a number, got {}", name ? name : "?",
                               table ? table : "a query", type == SQLITE_TEXT ? "text" : "a blob"));
}
std::int64_t Statement::integer(int column) const {
  expect_number(column);
  return sqlite3_column_int64(stmt_, column);
}
double Statement::real(int column) const {
  expect_number(column);
  return sqlite3_column_double(stmt_, column);
}
std::string Statement::text(int column) const {
  const unsigned char* t = sqlite3_column_text(stmt_, column);
  const int n = sqlite3_column_bytes(stmt_, column);
  return t ? std::string(reinterpret_cast<const char*>(t), static_cast<std::size_t>(n)) : "";
}
const unsigned char* Statement::blob(int column, std::size_t& bytes) const {
  const void* p = sqlite3_column_blob(stmt_, column);
  bytes = static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column));
  return static_cast<const unsigned char*>(p);
}

}  // namespace hvi::vallen::sql
