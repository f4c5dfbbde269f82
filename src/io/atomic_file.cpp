#include "io/atomic_file.hpp"

#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "io/input_error.hpp"

namespace pmbc::io {

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code special_ec;
  if (fs::exists(target, special_ec) && !fs::is_regular_file(target, special_ec)) {
    // /dev/null, a FIFO, a terminal: write in place; renaming over it would replace a device.
    std::ofstream out(target, std::ios::binary);
    if (!out) throw InputError("cannot write '" + path + "'");
    write(out);
    out.flush();
    if (!out) throw InputError("writing '" + path + "' failed");
    return;
  }
  fs::path tmp = target;
  tmp += ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw InputError("cannot write '" + path +
                       "': the folder does not exist or is not writable; choose another path");
    }
    try {
      write(out);
      out.flush();
      if (!out) throw InputError("writing '" + path + "' failed (disk full?)");
    } catch (...) {
      out.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw;
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError("cannot write '" + path + "': " + ec.message());
  }
}

std::string FormatDouble(double value) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, r.ptr);
}

}  // namespace pmbc::io
