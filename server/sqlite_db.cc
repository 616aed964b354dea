// sqlite_db.cc: connection, cached prepared statements, immediate transactions.
#include "server/sqlite_db.h"

namespace magfilt::db {

void Stmt::check(int rc, const char* what) {
  if (rc != SQLITE_OK) {
    throw DbError(std::string("sqlite ") + what + ": " + sqlite3_errmsg(db_));
  }
}

Stmt& Stmt::bind(int i, int64_t v) {
  check(sqlite3_bind_int64(st_, i, v), "bind");
  return *this;
}

Stmt& Stmt::bind(int i, double v) {
  check(sqlite3_bind_double(st_, i, v), "bind");
  return *this;
}

Stmt& Stmt::bind(int i, std::string_view v) {
  check(sqlite3_bind_text(st_, i, v.data(), int(v.size()), SQLITE_TRANSIENT), "bind");
  return *this;
}

Stmt& Stmt::bind_blob(int i, std::string_view v) {
  // SQLITE_STATIC: the caller keeps the bytes until the statement has run
  check(sqlite3_bind_blob64(st_, i, v.data(), sqlite3_uint64(v.size()), SQLITE_STATIC), "bind");
  return *this;
}

Stmt& Stmt::bind_null(int i) {
  check(sqlite3_bind_null(st_, i), "bind");
  return *this;
}

bool Stmt::step() {
  int rc = sqlite3_step(st_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  std::string msg = sqlite3_errmsg(db_);
  sqlite3_reset(st_);
  throw DbError("sqlite step: " + msg);
}

void Stmt::run() {
  while (step()) {
  }
  sqlite3_reset(st_);
}

void Stmt::reset() {
  sqlite3_reset(st_);
  sqlite3_clear_bindings(st_);
}

std::string Stmt::col_text(int i) const {
  auto* p = reinterpret_cast<const char*>(sqlite3_column_text(st_, i));
  return p ? std::string(p, size_t(sqlite3_column_bytes(st_, i))) : std::string();
}

std::string Stmt::col_blob(int i) const {
  auto* p = static_cast<const char*>(sqlite3_column_blob(st_, i));
  return p ? std::string(p, size_t(sqlite3_column_bytes(st_, i))) : std::string();
}

Db::Db(const std::string& path, bool read_only) {
  int flags = read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  int rc = sqlite3_open_v2(path.c_str(), &db_, flags | SQLITE_OPEN_FULLMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw DbError("cannot open " + path + ": " + msg);
  }
  sqlite3_extended_result_codes(db_, 1);
}

Db::~Db() {
  cache_.clear();
  if (db_) sqlite3_close(db_);
}

void Db::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    std::string msg = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    throw DbError("sqlite exec: " + msg + " in: " + sql.substr(0, 80));
  }
}

void Db::reset_all() {
  for (auto& [sql, st] : cache_) st->reset();
}

Stmt& Db::prepare(const std::string& sql) {
  auto it = cache_.find(sql);
  if (it == cache_.end()) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v3(db_, sql.c_str(), int(sql.size()), SQLITE_PREPARE_PERSISTENT, &st,
                           nullptr) != SQLITE_OK) {
      throw DbError(std::string("sqlite prepare: ") + sqlite3_errmsg(db_) + " in: " + sql);
    }
    it = cache_.emplace(sql, std::make_unique<Stmt>(db_, st)).first;
  }
  it->second->reset();
  return *it->second;
}

Tx::Tx(Db& db) : db_(db) { db_.exec("BEGIN IMMEDIATE"); }

Tx::~Tx() {
  if (!done_) {
    try {
      db_.exec("ROLLBACK");
    } catch (...) {
    }
  }
}

void Tx::commit() {
  db_.exec("COMMIT");
  done_ = true;
}

}  // namespace magfilt::db
