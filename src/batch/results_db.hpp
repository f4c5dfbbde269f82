// The results store of `pmbc batch`: an SQLite file with three tables (docs/batch.md):
//   study    one row: the study's name, hash, design and text, and the pmbc version;
//   results  one row per case, only deterministic values: the case's coordinates, seed,
//            status, every measure of the summary, every setting and the summary JSON,
//            and the code revision that computed it (io::Revision());
//   timings  one row per case: wall, CPU and simulated plant time (not reproducible).
// Each result is written in one transaction (results and timings rows together), so a
// batch killed at any instant leaves only whole rows. Schema version 2; a db of version 1
// (before the revision column) opens too, its rows read with an unrecorded revision (""),
// and gets the column (NULL in the old rows) when a result is next stored in it.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

struct sqlite3;

namespace pmbc::batch {

//! The study row.
struct StudyRecord {
  std::string name;
  std::string hash;  //!< Study::hash
  std::string pmbc_version;
  std::int64_t case_count = 0;
  std::string design;      //!< Study::Design() as JSON text
  std::string study_file;  //!< the path given when the db was made
  std::string study_text;  //!< the study file's text then
};

//! One results row.
struct ResultRow {
  std::string case_id;
  std::int64_t case_index = 0;
  std::string case_label;   //!< "" (stored NULL) without listed cases
  std::string coordinates;  //!< JSON object {coordinate: label}
  std::int64_t seed_index = 0;
  std::int64_t seed = 0;
  std::string rng;
  bool ok = true;     //!< status 'ok' or 'failed'
  std::string error;  //!< why it failed ("" when ok)
  std::string pmbc_version;
  std::vector<std::optional<double>> measures;  //!< in scenario::Measures() order; nullopt = NULL
  std::string settings;                         //!< JSON: every setting of the run
  std::string summary;                          //!< the summary JSON ("" = NULL when failed)
  std::string revision;  //!< the code revision that computed it ("" = not recorded: NULL)
};

//! One timings row.
struct TimingRow {
  std::string case_id;
  double wall_s = 0.0;   //!< wall-clock time of the case [s]
  double cpu_s = 0.0;    //!< CPU time of the thread that ran it [s]
  double plant_s = 0.0;  //!< simulated plant time: passes x 0.2 s [s]
  int worker = 0;        //!< which thread ran it [-]
  int jobs = 0;          //!< threads of the batch [-]
};

//! An open results db. Not thread-safe: use it from one thread.
class ResultsDb {
 public:
  //! Opens (creating when absent) the db at `path` (":memory:" for none) and its tables.
  //! Throws InputError when the file is not an SQLite db or not a pmbc results db.
  explicit ResultsDb(const std::string& path);
  ~ResultsDb();
  ResultsDb(const ResultsDb&) = delete;
  ResultsDb& operator=(const ResultsDb&) = delete;

  //! Opens an existing db read-only; throws InputError when there is none.
  static std::unique_ptr<ResultsDb> OpenExisting(const std::string& path);

  [[nodiscard]] std::optional<StudyRecord> ReadStudy();
  void WriteStudy(const StudyRecord& s);
  //! The ids of every stored case.
  [[nodiscard]] std::set<std::string> CaseIds();
  //! Stores one result and its timing in one transaction. A case already stored (another
  //! batch got there first) is left as it is.
  void Insert(const ResultRow& r, const TimingRow& t);
  //! Deletes the failed cases (and their timings); returns how many.
  int DeleteFailed();
  //! Every results row, ordered by case_index.
  [[nodiscard]] std::vector<ResultRow> ReadResults();
  //! The results table as text, ordered by case_id, every column with its storage type
  //! and exact value (REAL as shortest round-trip text): equal dumps mean equal tables.
  [[nodiscard]] std::string DumpResults();
  //! How many results rows each code revision computed ("" for rows without one, stored
  //! before the db had the column), ordered by revision.
  [[nodiscard]] std::map<std::string, std::int64_t> RevisionCounts();
  //! Adds the revision column to a db of schema version 1 (NULL in its rows) and makes it
  //! version 2; nothing for a db that has it. Insert calls it.
  void AddRevisionColumn();
  //! The timings rows (case_id, wall_s, cpu_s, plant_s), ordered by case_id.
  [[nodiscard]] std::vector<TimingRow> ReadTimings();

  const std::string& path() const { return path_; }

 private:
  ResultsDb(const std::string& path, bool read_only);
  void Exec(const std::string& sql);
  //! "revision" when the results table has the column, else "NULL" (a version 1 db).
  const char* RevisionColumn() const { return has_revision_ ? "revision" : "NULL"; }
  std::string path_;
  sqlite3* db_ = nullptr;
  bool has_revision_ = true;
};

}  // namespace pmbc::batch
