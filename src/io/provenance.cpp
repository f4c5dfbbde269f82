#include "io/provenance.hpp"

#include <algorithm>
#include <stdexcept>

#include "io/version.hpp"

namespace pmbc::io {

bool IsProvenanceKey(std::string_view key) {
  return std::find(kProvenanceKeys.begin(), kProvenanceKeys.end(), key) != kProvenanceKeys.end();
}

std::string_view ProvenanceValue(std::string_view key) {
  if (key == "pmbc_version") return kVersion;
  if (key == "revision") return Revision();
  if (key == "build_type") return BuildType();
  if (key == "compiler") return Compiler();
  throw std::invalid_argument("'" + std::string(key) + "' is not a provenance key");
}

std::string VersionText(std::string_view program) {
  std::string s(program);
  s.append(" ").append(kVersion);
  for (std::string_view key : kProvenanceKeys) {
    if (key == "pmbc_version") continue;  // the first line
    // append, not "\n" + key: GCC 12 warns of a false -Wrestrict on the latter
    s.append("\n").append(key).append(": ").append(ProvenanceValue(key));
  }
  return s;
}

}  // namespace pmbc::io
