#include "batch/results_db.hpp"

#include <sqlite3.h>

#include <charconv>
#include <cmath>
#include <filesystem>

#include "io/input_error.hpp"
#include "scenario/measures.hpp"

namespace pmbc::batch {
namespace {

constexpr int kApplicationId = 0x706d6263;  // "pmbc"
// 2: the results' revision column. A version 1 db is read as it is and given the column
// when a result is stored (AddRevisionColumn).
constexpr int kSchemaVersion = 2;
constexpr int kOldestSchemaVersion = 1;

std::string Shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// A prepared statement, finalized on destruction.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& path) : db_(db), path_(path) {
    if (sqlite3_prepare_v2(db, sql.c_str(), static_cast<int>(sql.size()), &stmt_, nullptr) !=
        SQLITE_OK) {
      Fail("prepare");
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  void Bind(int i, const std::string& text) {
    Check(
        sqlite3_bind_text(stmt_, i, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT));
  }
  void BindOrNull(int i, const std::string& text) {
    if (text.empty())
      BindNull(i);
    else
      Bind(i, text);
  }
  void Bind(int i, std::int64_t v) { Check(sqlite3_bind_int64(stmt_, i, v)); }
  void Bind(int i, double v) { Check(sqlite3_bind_double(stmt_, i, v)); }
  void BindNull(int i) { Check(sqlite3_bind_null(stmt_, i)); }

  //! True while there is a row.
  bool Step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    Fail("step");
  }
  std::string Text(int i) const {
    const unsigned char* t = sqlite3_column_text(stmt_, i);
    return t ? std::string(reinterpret_cast<const char*>(t),
                           static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i)))
             : std::string();
  }
  std::int64_t Int(int i) const { return sqlite3_column_int64(stmt_, i); }
  double Real(int i) const { return sqlite3_column_double(stmt_, i); }
  bool IsNull(int i) const { return sqlite3_column_type(stmt_, i) == SQLITE_NULL; }
  int Type(int i) const { return sqlite3_column_type(stmt_, i); }
  int Columns() const { return sqlite3_column_count(stmt_); }
  std::string Name(int i) const { return sqlite3_column_name(stmt_, i); }

 private:
  void Check(int rc) {
    if (rc != SQLITE_OK) Fail("bind");
  }
  [[noreturn]] void Fail(const char* what) {
    if (sqlite3_errcode(db_) == SQLITE_NOTADB) {
      throw io::InputError(path_ + ": not an SQLite db; give another file");
    }
    throw std::runtime_error("results db '" + path_ + "': " + what + ": " + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  std::string path_;
  sqlite3_stmt* stmt_ = nullptr;
};

std::string MeasureColumnsSql() {
  std::string s;
  for (const scenario::Measure& m : scenario::Measures())
    s += ",\n  " + m.name + (m.integer ? " INTEGER" : " REAL");
  return s;
}

}  // namespace

ResultsDb::ResultsDb(const std::string& path) : ResultsDb(path, false) {}

ResultsDb::ResultsDb(const std::string& path, bool read_only) : path_(path) {
  if (path != ":memory:" && std::filesystem::is_directory(path)) {
    throw io::InputError(path +
                         ": is a folder, not a file; give the path of a results .sqlite file");
  }
  // An existing db is opened read-write all the same (without creating it), so that SQLite
  // can recover the write-ahead log a killed batch left; it falls back to read-only.
  const int flags =
      read_only ? SQLITE_OPEN_READWRITE : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  int rc = sqlite3_open_v2(path.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK && read_only) {
    sqlite3_close(db_);
    db_ = nullptr;
    rc = sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr);
  }
  if (rc != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw io::InputError("cannot open results db '" + path + "': " + msg +
                         (read_only ? "" : "; the folder must exist and be writable"));
  }
  sqlite3_busy_timeout(db_, 10000);
  try {
    int app_id = 0, version = 0, tables = 0;
    {
      Statement s(db_, "PRAGMA application_id", path_);
      if (s.Step()) app_id = static_cast<int>(s.Int(0));
    }
    {
      Statement s(db_, "PRAGMA user_version", path_);
      if (s.Step()) version = static_cast<int>(s.Int(0));
    }
    {
      Statement s(db_, "SELECT count(*) FROM sqlite_master WHERE type = 'table'", path_);
      if (s.Step()) tables = static_cast<int>(s.Int(0));
    }
    if (tables > 0 && app_id != kApplicationId) {
      throw io::InputError(path +
                           ": an SQLite db, but not one of pmbc's results dbs; give another --db");
    }
    if (tables > 0 && (version < kOldestSchemaVersion || version > kSchemaVersion)) {
      throw io::InputError(path + ": a pmbc results db of schema version " +
                           std::to_string(version) + ", this pmbc writes version " +
                           std::to_string(kSchemaVersion) + "; give a new --db");
    }
    has_revision_ = tables == 0 || version >= 2;
    if (read_only) {
      if (tables == 0) throw io::InputError(path + ": not a pmbc results db (it has no tables)");
      return;
    }
    // WAL: a committed transaction survives the process being killed at any instant.
    Exec("PRAGMA journal_mode = WAL");
    Exec("PRAGMA synchronous = NORMAL");
    if (tables == 0) {
      Exec("BEGIN IMMEDIATE");
      Exec("PRAGMA application_id = " + std::to_string(kApplicationId));
      Exec("PRAGMA user_version = " + std::to_string(kSchemaVersion));
      Exec(
          "CREATE TABLE IF NOT EXISTS study (\n"
          "  id INTEGER PRIMARY KEY CHECK (id = 1),\n"
          "  name TEXT NOT NULL,\n"
          "  study_hash TEXT NOT NULL,\n"
          "  pmbc_version TEXT NOT NULL,\n"
          "  case_count INTEGER NOT NULL,\n"
          "  design TEXT NOT NULL,\n"
          "  study_file TEXT NOT NULL,\n"
          "  study_text TEXT NOT NULL)");
      Exec(
          "CREATE TABLE IF NOT EXISTS results (\n"
          "  case_id TEXT PRIMARY KEY,\n"
          "  case_index INTEGER NOT NULL UNIQUE,\n"
          "  case_label TEXT,\n"
          "  coordinates TEXT NOT NULL,\n"
          "  seed_index INTEGER NOT NULL,\n"
          "  seed INTEGER NOT NULL,\n"
          "  rng TEXT NOT NULL,\n"
          "  status TEXT NOT NULL CHECK (status IN ('ok', 'failed')),\n"
          "  error TEXT,\n"
          "  pmbc_version TEXT NOT NULL" +
          MeasureColumnsSql() +
          ",\n"
          "  settings TEXT NOT NULL,\n"
          "  summary TEXT,\n"
          "  revision TEXT)");  // last, where ALTER TABLE puts it in a version 1 db
      Exec(
          "CREATE TABLE IF NOT EXISTS timings (\n"
          "  case_id TEXT PRIMARY KEY REFERENCES results (case_id),\n"
          "  wall_s REAL NOT NULL,\n"
          "  cpu_s REAL NOT NULL,\n"
          "  plant_s REAL NOT NULL,\n"
          "  worker INTEGER NOT NULL,\n"
          "  jobs INTEGER NOT NULL)");
      Exec("COMMIT");
    }
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

ResultsDb::~ResultsDb() {
  if (db_) sqlite3_close(db_);
}

std::unique_ptr<ResultsDb> ResultsDb::OpenExisting(const std::string& path) {
  if (!std::filesystem::exists(path)) {
    throw io::InputError("cannot open results db '" + path +
                         "': no such file; run pmbc batch STUDY.toml --db " + path + " first");
  }
  return std::unique_ptr<ResultsDb>(new ResultsDb(path, true));
}

void ResultsDb::Exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    if (sqlite3_errcode(db_) == SQLITE_NOTADB) {
      throw io::InputError(path_ + ": not an SQLite db; give another --db");
    }
    throw std::runtime_error("results db '" + path_ + "': " + msg);
  }
}

std::optional<StudyRecord> ResultsDb::ReadStudy() {
  Statement s(db_,
              "SELECT name, study_hash, pmbc_version, case_count, design, study_file, study_text "
              "FROM study "
              "WHERE id = 1",
              path_);
  if (!s.Step()) return std::nullopt;
  StudyRecord r;
  r.name = s.Text(0);
  r.hash = s.Text(1);
  r.pmbc_version = s.Text(2);
  r.case_count = s.Int(3);
  r.design = s.Text(4);
  r.study_file = s.Text(5);
  r.study_text = s.Text(6);
  return r;
}

void ResultsDb::WriteStudy(const StudyRecord& r) {
  Statement s(db_,
              "INSERT INTO study (id, name, study_hash, pmbc_version, case_count, design, "
              "study_file, study_text) "
              "VALUES (1, ?, ?, ?, ?, ?, ?, ?)",
              path_);
  s.Bind(1, r.name);
  s.Bind(2, r.hash);
  s.Bind(3, r.pmbc_version);
  s.Bind(4, r.case_count);
  s.Bind(5, r.design);
  s.Bind(6, r.study_file);
  s.Bind(7, r.study_text);
  s.Step();
}

std::set<std::string> ResultsDb::CaseIds() {
  std::set<std::string> ids;
  Statement s(db_, "SELECT case_id FROM results", path_);
  while (s.Step()) ids.insert(s.Text(0));
  return ids;
}

void ResultsDb::Insert(const ResultRow& r, const TimingRow& t) {
  const std::vector<scenario::Measure>& ms = scenario::Measures();
  std::string cols =
      "case_id, case_index, case_label, coordinates, seed_index, seed, rng, status, error, "
      "pmbc_version";
  std::string marks = "?, ?, ?, ?, ?, ?, ?, ?, ?, ?";
  for (const scenario::Measure& m : ms) {
    cols += ", " + m.name;
    marks += ", ?";
  }
  cols += ", settings, summary, revision";
  marks += ", ?, ?, ?";
  AddRevisionColumn();
  Exec("BEGIN IMMEDIATE");
  try {
    Statement s(db_, "INSERT OR IGNORE INTO results (" + cols + ") VALUES (" + marks + ")", path_);
    int i = 1;
    s.Bind(i++, r.case_id);
    s.Bind(i++, r.case_index);
    s.BindOrNull(i++, r.case_label);
    s.Bind(i++, r.coordinates);
    s.Bind(i++, r.seed_index);
    s.Bind(i++, r.seed);
    s.Bind(i++, r.rng);
    s.Bind(i++, std::string(r.ok ? "ok" : "failed"));
    s.BindOrNull(i++, r.error);
    s.Bind(i++, r.pmbc_version);
    for (std::size_t k = 0; k < ms.size(); ++k) {
      const std::optional<double> v = k < r.measures.size() ? r.measures[k] : std::nullopt;
      if (!v || !std::isfinite(*v)) {
        s.BindNull(i++);
      } else if (ms[k].integer) {
        s.Bind(i++, static_cast<std::int64_t>(*v));
      } else {
        s.Bind(i++, *v);
      }
    }
    s.Bind(i++, r.settings);
    s.BindOrNull(i++, r.summary);
    s.BindOrNull(i++, r.revision);
    s.Step();
    if (sqlite3_changes(db_) == 1) {
      Statement ts(db_,
                   "INSERT OR REPLACE INTO timings (case_id, wall_s, cpu_s, plant_s, worker, jobs) "
                   "VALUES (?, ?, ?, ?, ?, ?)",
                   path_);
      ts.Bind(1, t.case_id);
      ts.Bind(2, t.wall_s);
      ts.Bind(3, t.cpu_s);
      ts.Bind(4, t.plant_s);
      ts.Bind(5, static_cast<std::int64_t>(t.worker));
      ts.Bind(6, static_cast<std::int64_t>(t.jobs));
      ts.Step();
    }
    Exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

int ResultsDb::DeleteFailed() {
  Exec("BEGIN IMMEDIATE");
  try {
    Exec(
        "DELETE FROM timings WHERE case_id IN (SELECT case_id FROM results WHERE status = "
        "'failed')");
    Exec("DELETE FROM results WHERE status = 'failed'");
    const int n = sqlite3_changes(db_);
    Exec("COMMIT");
    return n;
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::vector<ResultRow> ResultsDb::ReadResults() {
  const std::vector<scenario::Measure>& ms = scenario::Measures();
  std::string cols =
      "case_id, case_index, case_label, coordinates, seed_index, seed, rng, status, error, "
      "pmbc_version";
  for (const scenario::Measure& m : ms) cols += ", " + m.name;
  cols += ", settings, summary, " + std::string(RevisionColumn());
  Statement s(db_, "SELECT " + cols + " FROM results ORDER BY case_index", path_);
  std::vector<ResultRow> rows;
  while (s.Step()) {
    ResultRow r;
    int i = 0;
    r.case_id = s.Text(i++);
    r.case_index = s.Int(i++);
    r.case_label = s.Text(i++);
    r.coordinates = s.Text(i++);
    r.seed_index = s.Int(i++);
    r.seed = s.Int(i++);
    r.rng = s.Text(i++);
    r.ok = s.Text(i++) == "ok";
    r.error = s.Text(i++);
    r.pmbc_version = s.Text(i++);
    for (std::size_t k = 0; k < ms.size(); ++k, ++i) {
      if (s.IsNull(i))
        r.measures.push_back(std::nullopt);
      else
        r.measures.push_back(s.Real(i));
    }
    r.settings = s.Text(i++);
    r.summary = s.Text(i++);
    r.revision = s.Text(i++);
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string ResultsDb::DumpResults() {
  Statement s(db_, "SELECT * FROM results ORDER BY case_id", path_);
  std::string out;
  while (s.Step()) {
    for (int i = 0; i < s.Columns(); ++i) {
      out += s.Name(i) + "=";
      switch (s.Type(i)) {
        case SQLITE_NULL:
          out += "NULL";
          break;
        case SQLITE_INTEGER:
          out += "i:" + std::to_string(s.Int(i));
          break;
        case SQLITE_FLOAT:
          out += "r:" + Shortest(s.Real(i));
          break;
        default: {
          const std::string t = s.Text(i);
          out += 't';
          out += std::to_string(t.size());
          out += ':';
          out += t;
        }
      }
      out += '\n';
    }
    out += "--\n";
  }
  return out;
}

std::map<std::string, std::int64_t> ResultsDb::RevisionCounts() {
  const std::string col = RevisionColumn();
  Statement s(
      db_, "SELECT " + col + " AS rev, count(*) FROM results GROUP BY rev ORDER BY rev", path_);
  std::map<std::string, std::int64_t> counts;
  while (s.Step()) counts[s.Text(0)] += s.Int(1);
  return counts;
}

void ResultsDb::AddRevisionColumn() {
  if (has_revision_) return;
  Exec("BEGIN IMMEDIATE");
  try {
    bool present = false;  // another batch on the same db may have added it since the open
    {
      Statement s(
          db_, "SELECT count(*) FROM pragma_table_info('results') WHERE name = 'revision'", path_);
      present = s.Step() && s.Int(0) > 0;
    }
    if (!present) Exec("ALTER TABLE results ADD COLUMN revision TEXT");
    Exec("PRAGMA user_version = " + std::to_string(kSchemaVersion));
    Exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  has_revision_ = true;
}

std::vector<TimingRow> ResultsDb::ReadTimings() {
  Statement s(db_,
              "SELECT case_id, wall_s, cpu_s, plant_s, worker, jobs FROM timings ORDER BY case_id",
              path_);
  std::vector<TimingRow> rows;
  while (s.Step()) {
    TimingRow t;
    t.case_id = s.Text(0);
    t.wall_s = s.Real(1);
    t.cpu_s = s.Real(2);
    t.plant_s = s.Real(3);
    t.worker = static_cast<int>(s.Int(4));
    t.jobs = static_cast<int>(s.Int(5));
    rows.push_back(t);
  }
  return rows;
}

}  // namespace pmbc::batch
