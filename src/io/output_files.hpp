// The output files of one command, written all or nothing: each is streamed to a temporary
// file beside its target (TARGET.tmp.PID) while the work runs, and all are renamed over
// their targets only when the work has succeeded (Commit). An error, an exception or a
// signal (io/interrupt.hpp) before Commit removes every temporary and leaves the targets as
// they were. A device or FIFO (/dev/null, /dev/stdout) is written in place.
#pragma once

#include <fstream>
#include <list>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>

#include "io/paths.hpp"

namespace pmbc::io {

//! Writing an output failed (disk full, I/O error): the work failed, exit code 1.
class WriteError : public std::runtime_error {
 public:
  explicit WriteError(const std::string& message) : std::runtime_error(message) {}
};

class OutputFiles {
 public:
  OutputFiles() = default;
  //! Removes every temporary file not committed.
  ~OutputFiles();
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  //! Opens the temporary file of `output` (or the device itself) and returns its buffered
  //! stream, valid until Commit or destruction. Throws InputError naming the flag and path
  //! when it cannot be created (run CheckPaths first: then it can).
  std::ostream& Open(const NamedPath& output);

  //! Throws WriteError naming the first output whose stream has failed (a full disk found
  //! while the work goes on, so that it stops early); the temporaries are removed by Discard
  //! or the destructor.
  void CheckStreams() const;

  //! Flushes and closes every stream, then renames every temporary over its target. Throws
  //! WriteError (every temporary removed, no target changed) when a stream failed, and
  //! Interrupted (the same) when a signal is pending. If a rename fails after others
  //! succeeded (a folder made read-only during the work), the renamed files stay renamed.
  void Commit();

  //! Removes every temporary now, leaving the targets as they were.
  void Discard();

 private:
  struct File {
    NamedPath target;
    std::string temporary;  // empty for a device, written in place
    std::unique_ptr<char[]> buffer;
    std::ofstream stream;
  };
  std::list<File> files_;
};

//! Writes `output` whole or not at all by calling `write` on its stream (an OutputFiles of
//! one file). Throws what `write` throws, InputError when the file cannot be created and
//! WriteError when writing failed; the target is then unchanged.
template <typename Write>
void WriteOutput(const NamedPath& output, Write&& write) {
  OutputFiles files;
  write(files.Open(output));
  files.Commit();
}

}  // namespace pmbc::io
