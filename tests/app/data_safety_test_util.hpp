// The data-safety table's harness: a case runs one pmbc command line on the files its setup
// made, and checks the exit code, the first words of standard error and that no file in the
// scratch folder was created, changed or left behind (temporaries included).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>
#include <ostream>
#include <string>

#include "test_util/test_util.hpp"

namespace pmbc::test {

//! One row of a data-safety table.
struct SafetyCase {
  std::string name;                              //!< what is tried, for the failure message
  std::function<void(const ScratchDir&)> setup;  //!< makes the files the case needs (or empty)
  std::string args;                              //!< pmbc's arguments, pasted into a shell line
  int exit_code = 2;                             //!< the exit code expected
  std::string message;                           //!< how standard error's first line begins
  //! A whole shell line instead of `pmbc ARGS`, with PMBC standing for the binary (e.g.
  //! "PMBC report r.sqlite >/dev/full"); run in a subshell so its redirections hold.
  std::string shell = {};
};

//! gtest's printer of a case (its name and command, not its bytes).
inline void PrintTo(const SafetyCase& c, std::ostream* os) {
  *os << c.name << ": " << (c.shell.empty() ? "pmbc " + c.args : c.shell);
}

//! The case's name as a gtest parameter name: letters and digits, the rest as '_'.
inline std::string SafetyCaseName(const SafetyCase& c) {
  std::string name;
  for (const char ch : c.name) {
    const bool alnum =
        (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9');
    if (alnum) {
      name += ch;
    } else if (!name.empty() && name.back() != '_') {
      name += '_';
    }
  }
  while (!name.empty() && name.back() == '_') name.pop_back();
  return name;
}

//! Every entry under `root` (recursively) with its content ("<dir>", "<other>" for a FIFO
//! or a device, the bytes of a regular file), keyed by path relative to root.
inline std::map<std::string, std::string> Snapshot(const std::filesystem::path& root) {
  namespace fs = std::filesystem;
  std::map<std::string, std::string> entries;
  for (auto it =
           fs::recursive_directory_iterator(root, fs::directory_options::skip_permission_denied);
       it != fs::recursive_directory_iterator();
       ++it) {
    const fs::path rel = fs::relative(it->path(), root);
    const fs::file_status st = it->symlink_status();
    if (fs::is_directory(st)) {
      entries[rel.string()] = "<dir>";
    } else if (fs::is_symlink(st)) {
      entries[rel.string()] = "<link " + fs::read_symlink(it->path()).string() + ">";
    } else if (fs::is_regular_file(st)) {
      entries[rel.string()] = ReadText(it->path());
    } else {
      entries[rel.string()] = "<other>";
    }
  }
  return entries;
}

#ifdef PMBC_EXE
//! Runs `c` in a fresh scratch folder and checks it (gtest failures name the case).
inline void RunSafetyCase(const SafetyCase& c) {
  SCOPED_TRACE(c.name + ": " + (c.shell.empty() ? "pmbc " + c.args : c.shell));
  ScratchDir dir;
  if (c.setup) c.setup(dir);
  const auto before = Snapshot(dir.work());
  RunResult r;
  if (c.shell.empty()) {
    r = RunPmbc(dir, c.args);
  } else {
    std::string line = c.shell;
    for (std::size_t at = line.find("PMBC"); at != std::string::npos; at = line.find("PMBC", at)) {
      line.replace(at, 4, "'" PMBC_EXE "'");
      at += sizeof(PMBC_EXE) + 1;
    }
    r = RunInWork(dir, "(" + line + ")");
  }
  EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
  // The message: the first line of standard error that is not progress ("pmbc batch: 40/400
  // cases ...", "pmbc reproduce: ..."), i.e. the first that begins "pmbc: " or "pmbc plot: ".
  std::string first_line;
  for (const std::string& line : SplitLines(r.err)) {
    if (line.rfind("pmbc: ", 0) == 0 || line.rfind("pmbc plot: ", 0) == 0) {
      first_line = line;
      break;
    }
  }
  EXPECT_EQ(first_line.rfind(c.message, 0), 0u)
      << "standard error's message is \"" << first_line << "\", expected it to begin with \""
      << c.message << "\"; standard error:\n"
      << r.err;
  const auto after = Snapshot(dir.work());
  for (const auto& [path, content] : after) {
    const auto was = before.find(path);
    if (was == before.end()) {
      ADD_FAILURE() << "left behind: " << path;
    } else if (was->second != content) {
      ADD_FAILURE() << "changed: " << path;
    }
  }
  for (const auto& [path, content] : before) {
    if (after.find(path) == after.end()) ADD_FAILURE() << "removed: " << path;
  }
}
#endif  // PMBC_EXE

}  // namespace pmbc::test
