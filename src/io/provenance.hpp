// Which build wrote an output: pmbc's version (io/version.hpp), the code revision, the build
// type and the compiler. The revision is `git describe --always --dirty` of the source tree,
// taken at build time (cmake/revision.cmake writes the generated build_info.cpp, which only
// recompiles when the revision changes); "unknown" outside a git checkout. Outputs record
// these under the keys kProvenanceKeys, and every comparison of outputs ignores exactly
// those keys (scripts/compare-outputs.sh, `pmbc batch --compare`). [docs/cli.md]
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace pmbc::io {

//! The code revision pmbc was built from: `git describe --always --dirty` at build time,
//! e.g. "0e28a2a" or "v0.1.0-3-g0e28a2a-dirty"; "unknown" when built outside a git checkout.
[[nodiscard]] std::string_view Revision();

//! The build type: CMAKE_BUILD_TYPE or the configuration of a multi-config generator
//! ("Release", "Debug", ...; "none" when unset).
[[nodiscard]] std::string_view BuildType();

//! The compiler: CMake's compiler id and version, e.g. "GNU 12.2.0".
[[nodiscard]] std::string_view Compiler();

//! The provenance fields, in the order outputs write them: which build wrote a file, not
//! what it computed. The one list: scripts/compare-outputs.sh repeats it (a test checks).
inline constexpr std::array<std::string_view, 4> kProvenanceKeys = {
    "pmbc_version", "revision", "build_type", "compiler"};

//! True when `key` is one of kProvenanceKeys.
[[nodiscard]] bool IsProvenanceKey(std::string_view key);

//! The value of provenance field `key` for this build (the version for "pmbc_version").
//! Throws std::invalid_argument when `key` is not one of kProvenanceKeys.
[[nodiscard]] std::string_view ProvenanceValue(std::string_view key);

//! The text of `PROGRAM --version`: "PROGRAM VERSION" and one line "KEY: VALUE" for each of
//! revision, build_type and compiler, without a final newline.
[[nodiscard]] std::string VersionText(std::string_view program);

}  // namespace pmbc::io
