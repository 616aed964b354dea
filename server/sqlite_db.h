// sqlite_db.h: a thin RAII layer over the SQLite C API (connection, prepared statement,
// BEGIN IMMEDIATE transaction). Errors throw DbError.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>

namespace magfilt::db {

class DbError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Stmt {
 public:
  Stmt(sqlite3* db, sqlite3_stmt* st) : db_(db), st_(st) {}
  ~Stmt() { sqlite3_finalize(st_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  // binds are 1-based like SQLite's.
  Stmt& bind(int i, int64_t v);
  Stmt& bind(int i, double v);
  Stmt& bind(int i, std::string_view v);
  // bytes as a BLOB, not copied: they must outlive the statement's run().
  Stmt& bind_blob(int i, std::string_view v);
  Stmt& bind_null(int i);
  // true while there is a row; false when done.
  bool step();
  // step() for statements without rows.
  void run();
  // clears bindings and rewinds (done by Db::prepare before handing a cached statement out).
  void reset();

  int64_t col_int(int i) const { return sqlite3_column_int64(st_, i); }
  double col_double(int i) const { return sqlite3_column_double(st_, i); }
  std::string col_text(int i) const;
  std::string col_blob(int i) const;
  bool col_null(int i) const { return sqlite3_column_type(st_, i) == SQLITE_NULL; }

 private:
  void check(int rc, const char* what);
  sqlite3* db_;
  sqlite3_stmt* st_;
};

class Db {
 public:
  // opens (creating) the file; ":memory:" works too. read_only: no writes through this
  // connection (a WAL reader beside the writer).
  explicit Db(const std::string& path, bool read_only = false);
  ~Db();
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  // runs one or more statements without parameters (PRAGMAs, schema).
  void exec(const std::string& sql);
  // a prepared statement from the per-connection cache, reset and ready to bind.
  Stmt& prepare(const std::string& sql);
  int64_t changes() const { return sqlite3_changes64(db_); }
  // rewinds every cached statement (so that none keeps a read snapshot open).
  void reset_all();
  sqlite3* raw() { return db_; }

 private:
  sqlite3* db_ = nullptr;
  std::unordered_map<std::string, std::unique_ptr<Stmt>> cache_;
};

// BEGIN IMMEDIATE ... COMMIT; rolls back unless commit() was called.
class Tx {
 public:
  explicit Tx(Db& db);
  ~Tx();
  void commit();

 private:
  Db& db_;
  bool done_ = false;
};

}  // namespace magfilt::db
