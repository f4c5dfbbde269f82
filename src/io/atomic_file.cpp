#include "io/atomic_file.hpp"

#include <charconv>

#include "io/output_files.hpp"

namespace pmbc::io {

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  WriteOutput(NamedPath{"", path}, write);
}

std::string FormatDouble(double value) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, r.ptr);
}

}  // namespace pmbc::io
