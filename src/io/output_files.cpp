#include "io/output_files.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "io/input_error.hpp"
#include "io/interrupt.hpp"

namespace pmbc::io {
namespace {

constexpr std::size_t kBufferBytes = 1 << 16;

std::string Named(const NamedPath& p) {
  return (p.flag.empty() ? std::string() : p.flag + " ") + "'" + p.path + "'";
}

}  // namespace

OutputFiles::~OutputFiles() { Discard(); }

std::ostream& OutputFiles::Open(const NamedPath& output) {
  File& f = files_.emplace_back();
  f.target = output;
  if (!WrittenInPlace(output.path)) {
    f.temporary = output.path + ".tmp." + std::to_string(::getpid());
  }
  f.buffer = std::make_unique<char[]>(kBufferBytes);
  f.stream.rdbuf()->pubsetbuf(f.buffer.get(), kBufferBytes);
  const std::string& open_path = f.temporary.empty() ? output.path : f.temporary;
  f.stream.open(open_path, std::ios::binary | std::ios::trunc);
  if (!f.stream) {
    const int err = errno;
    const std::string why = std::strerror(err);
    files_.pop_back();
    if (err == EINTR) ThrowIfInterrupted();  // a signal while opening a FIFO
    throw InputError("cannot write " + Named(output) + ": " + why +
                     "; check that its folder exists and is writable");
  }
  return f.stream;
}

void OutputFiles::CheckStreams() const {
  for (const File& f : files_) {
    if (!f.stream) {
      throw WriteError("writing " + Named(f.target) + " failed (disk full or an I/O error)");
    }
  }
}

void OutputFiles::Commit() {
  if (PendingSignal() != 0) {
    Discard();
    ThrowIfInterrupted();
  }
  for (File& f : files_) {
    f.stream.flush();
    if (!f.stream) {
      const NamedPath target = f.target;
      Discard();
      throw WriteError("writing " + Named(target) + " failed (disk full or an I/O error)");
    }
    f.stream.close();
    if (f.stream.fail()) {
      const NamedPath target = f.target;
      Discard();
      throw WriteError("writing " + Named(target) + " failed (disk full or an I/O error)");
    }
  }
  for (File& f : files_) {
    if (f.temporary.empty()) continue;
    std::error_code ec;
    std::filesystem::rename(f.temporary, f.target.path, ec);
    if (ec) {
      const NamedPath target = f.target;
      const std::string why = ec.message();
      Discard();
      throw WriteError("cannot write " + Named(target) + ": " + why);
    }
    f.temporary.clear();
  }
  files_.clear();
}

void OutputFiles::Discard() {
  for (File& f : files_) {
    if (f.stream.is_open()) f.stream.close();
    if (!f.temporary.empty()) {
      std::error_code ec;
      std::filesystem::remove(f.temporary, ec);
    }
  }
  files_.clear();
}

}  // namespace pmbc::io
