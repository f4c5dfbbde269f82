// Output files written whole or not at all: write to a temporary beside the target,
// then rename it over the target.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>

namespace pmbc::io {

//! Writes `path` by calling `write` on a stream to a temporary file in the same folder,
//! then renames it to `path`. If `write` throws or the stream fails, the temporary is
//! removed, `path` is left as it was, and the error is rethrown (an InputError when the
//! file cannot be created, a WriteError when writing it failed). For several files that
//! must be written together, use OutputFiles (io/output_files.hpp).
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

//! Shortest decimal text that reads back as the same double ("round-trip" form).
std::string FormatDouble(double value);

}  // namespace pmbc::io
