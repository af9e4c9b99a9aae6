// The index of a campaign directory: one SQLite database (DIR/index.sqlite; Debian's libsqlite3)
// with a row per unit — parameters, status, summary metrics, wall time, host — and the campaign's
// fingerprint. Every change is one transaction, so a killed process leaves the index as it was
// before or after the change, never between. docs/campaigns.md.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

struct sqlite3;

namespace granjam::campaign {

enum class UnitStatus { pending, running, done, failed };
const char* status_name(UnitStatus s);

/// Summary metrics of a done unit (from its packing file).
struct UnitMetrics {
  double z = 0, phi = 0, pressure = 0;
  std::optional<double> kappa;
  double wall_seconds = 0;
  std::string host;
};

struct UnitRecord {
  std::string name;
  std::string parameters;  ///< "key=value key=value"
  UnitStatus status = UnitStatus::pending;
  std::string message;     ///< failure message
  int attempts = 0;        ///< times the unit was started (a resumed unit counts again)
  int completions = 0;     ///< times it was marked done (1 for a campaign run once)
  UnitMetrics metrics;
};

struct StatusCounts {
  std::size_t pending = 0, running = 0, done = 0, failed = 0;
  double done_wall_seconds = 0;  ///< sum over done units
  std::size_t total() const { return pending + running + done + failed; }
};

class UnitIndex {
 public:
  /// Opens DIR/index.sqlite (creating it and DIR's tables when absent).
  explicit UnitIndex(const std::string& path);
  ~UnitIndex();
  UnitIndex(const UnitIndex&) = delete;
  UnitIndex& operator=(const UnitIndex&) = delete;

  /// The stored fingerprint, or nullopt for a new index.
  std::optional<std::string> fingerprint() const;
  /// Stores the fingerprint and adds every unit not yet present as pending (one transaction).
  void register_units(const std::string& fingerprint, const std::vector<std::pair<std::string, std::string>>& units);
  /// Units left `running` by a killed run become pending again (their checkpoints resume them).
  std::size_t requeue_running();
  /// Failed units become pending again (--retry-failed).
  std::size_t requeue_failed();
  /// The first pending unit in campaign order, marked running (attempts + 1), or nullopt.
  std::optional<std::string> claim_next(const std::string& host);
  void mark_done(const std::string& name, const UnitMetrics& m);
  void mark_failed(const std::string& name, const std::string& message, double wall_seconds, const std::string& host);
  StatusCounts counts() const;
  std::vector<UnitRecord> units() const;

 private:
  void exec(const std::string& sql) const;
  sqlite3* db_ = nullptr;
  std::string path_;
};

}  // namespace granjam::campaign
