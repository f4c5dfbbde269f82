// The data-safety table's harness: a case runs one pmbc command line on the files its setup
// made, and checks the exit code, the first words of standard error and that no file in the
// scratch folder was created, changed or left behind (temporaries included).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>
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
};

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
  SCOPED_TRACE(c.name + ": pmbc " + c.args);
  ScratchDir dir;
  if (c.setup) c.setup(dir);
  const auto before = Snapshot(dir.work());
  const RunResult r = RunPmbc(dir, c.args);
  EXPECT_EQ(r.exit_code, c.exit_code) << r.err;
  const std::string first_line = r.err.substr(0, r.err.find('\n'));
  EXPECT_EQ(first_line.rfind(c.message, 0), 0u)
      << "standard error's first line is \"" << first_line << "\", expected it to begin with \""
      << c.message << "\"";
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
