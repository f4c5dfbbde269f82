#include "io/paths.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "io/input_error.hpp"

namespace pmbc::io {
namespace {

namespace fs = std::filesystem;

std::string Named(const NamedPath& p) {
  return (p.flag.empty() ? std::string() : p.flag + " ") + "'" + p.path + "'";
}

//! The folder a file path lives in ("." for a bare name).
fs::path FolderOf(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

//! stat(2) following symlinks; false (errno set) when it fails.
bool StatOf(const std::string& path, struct stat& st) { return ::stat(path.c_str(), &st) == 0; }

bool IsDevice(const struct stat& st) { return !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode); }

//! The path made absolute with its existing part's symlinks and `..` resolved.
std::string Resolved(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) p = fs::absolute(path).lexically_normal();
  return p.string();
}

bool UnderDevOrProc(const fs::path& p) {
  const std::string s = p.lexically_normal().string();
  return s.rfind("/dev/", 0) == 0 || s.rfind("/proc/", 0) == 0;
}

}  // namespace

bool WrittenInPlace(const std::string& path) {
  struct stat st {};
  if (StatOf(path, st) && IsDevice(st)) return true;
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  if (ec) return false;
  for (int hop = 0; hop < 40; ++hop) {  // the symlink chain, as the kernel follows it
    if (UnderDevOrProc(p)) return true;
    if (!fs::is_symlink(p, ec)) return false;
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) return false;
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  return false;
}

void CheckInputFile(const NamedPath& input) {
  if (input.path.empty()) return;
  struct stat st {};
  if (!StatOf(input.path, st)) {
    throw InputError(Named(input) + ": cannot open for reading: " + std::strerror(errno));
  }
  if (S_ISDIR(st.st_mode)) {
    throw InputError(Named(input) + " is a folder; give a file");
  }
  if (!S_ISREG(st.st_mode)) {
    throw InputError(Named(input) +
                     " is not a regular file (a FIFO, a device or a socket); give a file");
  }
  if (::access(input.path.c_str(), R_OK) != 0) {
    throw InputError(Named(input) + ": cannot open for reading: " + std::strerror(errno));
  }
}

void CheckOutputFile(const NamedPath& output) {
  if (output.path.empty()) return;
  struct stat st {};
  if (StatOf(output.path, st)) {
    if (S_ISDIR(st.st_mode)) {
      throw InputError(Named(output) + " is a folder; give a file name (e.g. " +
                       (fs::path(output.path) / "out.csv").string() + ")");
    }
    if (WrittenInPlace(output.path)) return;  // /dev/null, /dev/stdout, a FIFO: in place
    if (::access(output.path.c_str(), W_OK) != 0) {
      throw InputError(Named(output) + " exists and is read-only; choose another path");
    }
  }
  const fs::path folder = FolderOf(output.path);
  struct stat fst {};
  if (!StatOf(folder.string(), fst)) {
    throw InputError(Named(output) + ": the folder '" + folder.string() +
                     "' does not exist; create it or choose another path");
  }
  if (!S_ISDIR(fst.st_mode)) {
    throw InputError(Named(output) + ": '" + folder.string() + "' is not a folder");
  }
  if (::access(folder.c_str(), W_OK | X_OK) != 0) {
    throw InputError(Named(output) + ": the folder '" + folder.string() +
                     "' is not writable; choose another path");
  }
}

void CheckOutputFolder(const NamedPath& folder) {
  if (folder.path.empty()) return;
  struct stat st {};
  std::string where = folder.path;
  if (!StatOf(where, st)) {
    where = FolderOf(fs::path(folder.path).lexically_normal().string()).string();
    if (!StatOf(where, st) || !S_ISDIR(st.st_mode)) {
      throw InputError(Named(folder) + ": neither it nor its parent '" + where +
                       "' is a folder; create it or choose another path");
    }
  } else if (!S_ISDIR(st.st_mode)) {
    throw InputError(Named(folder) + " is not a folder; give a folder");
  }
  if (::access(where.c_str(), W_OK | X_OK) != 0) {
    throw InputError(Named(folder) + ": '" + where + "' is not writable; choose another path");
  }
}

bool SameFile(const std::string& a, const std::string& b) {
  struct stat sa {};
  struct stat sb {};
  const bool ea = StatOf(a, sa);
  const bool eb = StatOf(b, sb);
  if (ea && eb) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  if (ea != eb) return false;  // one exists, the other does not
  return Resolved(a) == Resolved(b);
}

void CheckPaths(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs) {
  for (const NamedPath& in : inputs) CheckInputFile(in);
  for (const NamedPath& out : outputs) CheckOutputFile(out);
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const NamedPath& out = outputs[i];
    if (out.path.empty() || WrittenInPlace(out.path)) continue;
    for (const NamedPath& in : inputs) {
      if (!in.path.empty() && SameFile(out.path, in.path)) {
        throw InputError(Named(out) + " is the same file as the input " + Named(in) +
                         "; writing it would overwrite the input: choose another path");
      }
    }
    for (std::size_t k = 0; k < i; ++k) {
      const NamedPath& other = outputs[k];
      if (!other.path.empty() && SameFile(out.path, other.path)) {
        throw InputError(Named(out) + " is the same file as " + Named(other) +
                         "; each output needs its own path");
      }
    }
  }
}

}  // namespace pmbc::io
