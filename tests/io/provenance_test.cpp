// The build's provenance (io/provenance.hpp): the revision, build type and compiler are
// recorded, `--version`'s text names them, and the one C++ list of provenance keys is the
// list scripts/compare-outputs.sh ignores.
#include "io/provenance.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/version.hpp"

namespace pmbc::io {
namespace {

std::string ReadSource(const std::string& rel) {
  std::ifstream in(std::string(PMBC_SOURCE_DIR) + "/" + rel);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

TEST(Provenance, RevisionIsOneWordOfGitDescribeOrUnknown) {
  const std::string r(Revision());
  // `git describe --always --dirty`: a tag with -N-gHASH, or an abbreviated hash; -dirty.
  // (Checked without std::regex: GCC 12 warns inside <regex> under ASan, an error in CI.)
  const bool one_word =
      !r.empty() &&
      r.find_first_not_of("-+._/ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789") ==
          std::string::npos;
  EXPECT_TRUE(r == "unknown" || one_word) << r;
  EXPECT_FALSE(r.empty());
  EXPECT_FALSE(BuildType().empty());
  EXPECT_FALSE(Compiler().empty());
  EXPECT_EQ(Compiler().find('\n'), std::string_view::npos);
}

TEST(Provenance, VersionTextNamesTheVersionRevisionBuildTypeAndCompiler) {
  const std::string text = VersionText("pmbc");
  EXPECT_EQ(text,
            "pmbc " + std::string(kVersion) + "\nrevision: " + std::string(Revision()) +
                "\nbuild_type: " + std::string(BuildType()) +
                "\ncompiler: " + std::string(Compiler()));
}

TEST(Provenance, EveryKeyHasAValueAndOthersAreRefused) {
  EXPECT_EQ(kProvenanceKeys.front(), "pmbc_version");
  for (std::string_view key : kProvenanceKeys) {
    EXPECT_TRUE(IsProvenanceKey(key)) << key;
    EXPECT_FALSE(ProvenanceValue(key).empty()) << key;
  }
  EXPECT_EQ(ProvenanceValue("revision"), Revision());
  EXPECT_EQ(ProvenanceValue("pmbc_version"), kVersion);
  EXPECT_FALSE(IsProvenanceKey("iae"));
  EXPECT_THROW((void)ProvenanceValue("iae"), std::invalid_argument);
}

// The script keeps its own copy of the list (it runs without pmbc): the two must agree.
TEST(Provenance, CompareOutputsScriptListsTheSameKeys) {
  const std::string script = ReadSource("scripts/compare-outputs.sh");
  const std::string start = "\nPROVENANCE_KEYS=(";
  const std::size_t at = script.find(start);
  ASSERT_NE(at, std::string::npos) << "no PROVENANCE_KEYS=(...) line in scripts/compare-outputs.sh";
  const std::size_t open = at + start.size();
  const std::size_t close = script.find(')', open);
  ASSERT_NE(close, std::string::npos);
  std::istringstream words(script.substr(open, close - open));
  std::vector<std::string> listed;
  for (std::string w; words >> w;) listed.push_back(w);
  const std::vector<std::string> expected(kProvenanceKeys.begin(), kProvenanceKeys.end());
  EXPECT_EQ(listed, expected);
}

}  // namespace
}  // namespace pmbc::io
