// Helpers of the tests: a scratch folder, text and CSV files read back, and (in the command
// line's tests, which define PMBC_EXE) running the built `pmbc` in the scratch folder and
// reading back its exit code, standard output and standard error.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace pmbc::test {

//! A scratch folder, removed with everything in it at the end of the test. `work()` is
//! where pmbc runs (and where only the test's files should be); the captured output
//! lives beside it, so a test can list `work()` to see that nothing was left behind.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "pmbc_app_test_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    root_ = pattern;
    std::filesystem::create_directory(work());
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  [[nodiscard]] std::filesystem::path root() const { return root_; }
  [[nodiscard]] std::filesystem::path work() const { return root_ / "work"; }
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const {
    return work() / name;
  }

  //! Names of the entries of work(), sorted.
  [[nodiscard]] std::vector<std::string> WorkEntries() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(work())) {
      names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  std::filesystem::path root_;
};

//! What a run of pmbc gave.
struct RunResult {
  int exit_code = -1;  //!< the process exit status; -1 when it did not exit normally
  std::string out;     //!< standard output
  std::string err;     //!< standard error
};

inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

//! Success when `text` contains `part`; the failure message shows both.
inline ::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" does not contain \"" << part << "\"";
}

//! Lines of `text` without their '\n' (a last line without '\n' counts too).
inline std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

//! A CSV read back as text: its header and its rows of cells (no quoting: pmbc writes none
//! in the files the tests read).
struct CsvText {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  //! The index of the column `name`; a test failure (and 0) when there is none.
  [[nodiscard]] std::size_t Col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

//! The cells of one CSV line, split at every comma (an empty last cell counts).
inline std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(
        line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

//! The CSV file at `path`, header first; empty when the file is empty or missing.
inline CsvText ReadCsvText(const std::filesystem::path& path) {
  CsvText t;
  const std::vector<std::string> lines = SplitLines(ReadText(path));
  if (lines.empty()) return t;
  t.header = Cells(lines[0]);
  for (std::size_t i = 1; i < lines.size(); ++i) t.rows.push_back(Cells(lines[i]));
  return t;
}

#ifdef PMBC_EXE
//! Runs the shell command line `command` in dir.work(), its standard output and error
//! captured; `command` is pasted as it is (quote it yourself).
inline RunResult RunInWork(const ScratchDir& dir, const std::string& command) {
  const auto out_path = dir.root() / "stdout.txt";
  const auto err_path = dir.root() / "stderr.txt";
  const std::string line = "cd '" + dir.work().string() + "' && " + command + " >'" +
                           out_path.string() + "' 2>'" + err_path.string() + "'";
  const int status = std::system(line.c_str());
  RunResult r;
  r.exit_code = (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
  r.out = ReadText(out_path);
  r.err = ReadText(err_path);
  return r;
}

//! Runs `pmbc <args>` in dir.work() through the shell; `args` is pasted into the command
//! line as it is (quote it yourself).
inline RunResult RunPmbc(const ScratchDir& dir, const std::string& args) {
  return RunInWork(dir, "'" PMBC_EXE "' " + args);
}
#endif  // PMBC_EXE

}  // namespace pmbc::test
