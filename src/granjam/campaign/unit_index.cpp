// The SQLite index of a campaign (unit_index.hpp; docs/campaigns.md).
#include "granjam/campaign/unit_index.hpp"

#include <sqlite3.h>

#include <stdexcept>

#include <fmt/format.h>

namespace granjam::campaign {
namespace {

/// A prepared statement, finalized on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& path) : db_(db), path_(path) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK) fail("prepare");
  }
  ~Statement() { sqlite3_finalize(s_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement& bind(int k, const std::string& v) {
    sqlite3_bind_text(s_, k, v.c_str(), -1, SQLITE_TRANSIENT);
    return *this;
  }
  Statement& bind(int k, double v) {
    sqlite3_bind_double(s_, k, v);
    return *this;
  }
  Statement& bind_null(int k) {
    sqlite3_bind_null(s_, k);
    return *this;
  }
  /// One step: true while a row is available.
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) fail("step");
    return false;
  }
  std::string text(int c) const {
    const auto* t = sqlite3_column_text(s_, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  double real(int c) const { return sqlite3_column_double(s_, c); }
  int integer(int c) const { return sqlite3_column_int(s_, c); }
  bool null(int c) const { return sqlite3_column_type(s_, c) == SQLITE_NULL; }

 private:
  [[noreturn]] void fail(const char* what) const {
    throw std::runtime_error(fmt::format("campaign index '{}': {}: {}", path_, what, sqlite3_errmsg(db_)));
  }
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
  std::string path_;
};

UnitStatus parse_status(const std::string& s) {
  if (s == "running") return UnitStatus::running;
  if (s == "done") return UnitStatus::done;
  if (s == "failed") return UnitStatus::failed;
  return UnitStatus::pending;
}

}  // namespace

const char* status_name(UnitStatus s) {
  switch (s) {
    case UnitStatus::running: return "running";
    case UnitStatus::done: return "done";
    case UnitStatus::failed: return "failed";
    default: return "pending";
  }
}

UnitIndex::UnitIndex(const std::string& path) : path_(path) {
  if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw std::runtime_error(fmt::format("campaign index '{}': cannot open: {}", path, msg));
  }
  sqlite3_busy_timeout(db_, 10000);
  // Full synchronous writes with a rollback journal: a committed change survives a crash.
  exec("PRAGMA synchronous = FULL");
  exec("CREATE TABLE IF NOT EXISTS campaign (key TEXT PRIMARY KEY, value TEXT NOT NULL)");
  exec("CREATE TABLE IF NOT EXISTS units (position INTEGER PRIMARY KEY, name TEXT UNIQUE NOT NULL, "
       "parameters TEXT NOT NULL, status TEXT NOT NULL DEFAULT 'pending', message TEXT NOT NULL DEFAULT '', "
       "attempts INTEGER NOT NULL DEFAULT 0, completions INTEGER NOT NULL DEFAULT 0, z REAL, phi REAL, "
       "pressure REAL, kappa REAL, wall_seconds REAL NOT NULL DEFAULT 0, host TEXT NOT NULL DEFAULT '', "
       "updated TEXT NOT NULL DEFAULT (datetime('now')))");
}

UnitIndex::~UnitIndex() { sqlite3_close(db_); }

void UnitIndex::exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw std::runtime_error(fmt::format("campaign index '{}': {}", path_, msg));
  }
}

std::optional<std::string> UnitIndex::fingerprint() const {
  Statement s(db_, "SELECT value FROM campaign WHERE key = 'fingerprint'", path_);
  if (s.step()) return s.text(0);
  return std::nullopt;
}

void UnitIndex::register_units(const std::string& fingerprint,
                               const std::vector<std::pair<std::string, std::string>>& units) {
  exec("BEGIN IMMEDIATE");
  try {
    Statement f(db_, "INSERT OR REPLACE INTO campaign (key, value) VALUES ('fingerprint', ?)", path_);
    f.bind(1, fingerprint).step();
    for (const auto& [name, parameters] : units) {
      Statement u(db_, "INSERT OR IGNORE INTO units (name, parameters) VALUES (?, ?)", path_);
      u.bind(1, name).bind(2, parameters).step();
    }
    exec("COMMIT");
  } catch (...) {
    exec("ROLLBACK");
    throw;
  }
}

std::size_t UnitIndex::requeue_running() {
  exec("UPDATE units SET status = 'pending', updated = datetime('now') WHERE status = 'running'");
  return static_cast<std::size_t>(sqlite3_changes(db_));
}

std::size_t UnitIndex::requeue_failed() {
  exec("UPDATE units SET status = 'pending', message = '', updated = datetime('now') WHERE status = 'failed'");
  return static_cast<std::size_t>(sqlite3_changes(db_));
}

std::optional<std::string> UnitIndex::claim_next(const std::string& host) {
  exec("BEGIN IMMEDIATE");
  try {
    std::optional<std::string> name;
    {
      Statement s(db_, "SELECT name FROM units WHERE status = 'pending' ORDER BY position LIMIT 1", path_);
      if (s.step()) name = s.text(0);
    }
    if (name) {
      Statement u(db_, "UPDATE units SET status = 'running', attempts = attempts + 1, host = ?, "
                       "updated = datetime('now') WHERE name = ?", path_);
      u.bind(1, host).bind(2, *name).step();
    }
    exec("COMMIT");
    return name;
  } catch (...) {
    exec("ROLLBACK");
    throw;
  }
}

void UnitIndex::mark_done(const std::string& name, const UnitMetrics& m) {
  Statement u(db_, "UPDATE units SET status = 'done', message = '', completions = completions + 1, z = ?, phi = ?, "
                   "pressure = ?, kappa = ?, wall_seconds = ?, host = ?, updated = datetime('now') WHERE name = ?",
              path_);
  u.bind(1, m.z).bind(2, m.phi).bind(3, m.pressure);
  if (m.kappa)
    u.bind(4, *m.kappa);
  else
    u.bind_null(4);
  u.bind(5, m.wall_seconds).bind(6, m.host).bind(7, name).step();
}

void UnitIndex::mark_failed(const std::string& name, const std::string& message, double wall_seconds,
                            const std::string& host) {
  Statement u(db_, "UPDATE units SET status = 'failed', message = ?, wall_seconds = ?, host = ?, "
                   "updated = datetime('now') WHERE name = ?", path_);
  u.bind(1, message).bind(2, wall_seconds).bind(3, host).bind(4, name).step();
}

StatusCounts UnitIndex::counts() const {
  StatusCounts c;
  Statement s(db_, "SELECT status, COUNT(*), SUM(wall_seconds) FROM units GROUP BY status", path_);
  while (s.step()) {
    const UnitStatus st = parse_status(s.text(0));
    const auto n = static_cast<std::size_t>(s.integer(1));
    if (st == UnitStatus::pending) c.pending = n;
    if (st == UnitStatus::running) c.running = n;
    if (st == UnitStatus::failed) c.failed = n;
    if (st == UnitStatus::done) {
      c.done = n;
      c.done_wall_seconds = s.real(2);
    }
  }
  return c;
}

std::vector<UnitRecord> UnitIndex::units() const {
  std::vector<UnitRecord> out;
  Statement s(db_, "SELECT name, parameters, status, message, attempts, completions, z, phi, pressure, kappa, "
                   "wall_seconds, host FROM units ORDER BY position", path_);
  while (s.step()) {
    UnitRecord r;
    r.name = s.text(0);
    r.parameters = s.text(1);
    r.status = parse_status(s.text(2));
    r.message = s.text(3);
    r.attempts = s.integer(4);
    r.completions = s.integer(5);
    r.metrics.z = s.real(6);
    r.metrics.phi = s.real(7);
    r.metrics.pressure = s.real(8);
    if (!s.null(9)) r.metrics.kappa = s.real(9);
    r.metrics.wall_seconds = s.real(10);
    r.metrics.host = s.text(11);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace granjam::campaign
