// The row a batch case sends between processes (pmbc-mpi): EncodeOutcome and DecodeOutcome
// give back every field exactly (doubles bit for bit, NULL measures, empty and binary
// strings), a real case's row decoded from its bytes is stored as the same results row as
// the row itself, and malformed bytes are refused.
#include "batch/runner.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "batch/results_db.hpp"
#include "batch/study.hpp"

namespace pmbc::batch {
namespace {

const std::string kSource = PMBC_SOURCE_DIR;

std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

void ExpectSameBits(const std::optional<double>& a, const std::optional<double>& b) {
  ASSERT_EQ(a.has_value(), b.has_value());
  if (a) {
    EXPECT_EQ(Bits(*a), Bits(*b));
  }
}

constexpr char kBinaryError[] = "a NUL \0 inside, and \xce\xbc";  // 22 bytes, one of them 0

CaseOutcome Awkward() {
  CaseOutcome o;
  o.row.case_id = "0123456789abcdef";
  o.row.case_index = 999999;
  o.row.case_label = "";  // stored NULL
  o.row.coordinates = "{\"split.fixed\":\"0.6\",\"w\":\"0.1/0.4/0.5\"}";
  o.row.seed_index = 0;
  o.row.seed = 9007199254740991LL;  // 2^53 - 1, the largest seed
  o.row.rng = "pcg64";
  o.row.ok = false;
  o.row.error = std::string(kBinaryError, sizeof kBinaryError - 1);
  o.row.pmbc_version = "0.1.0";
  o.row.measures = {0.1 + 0.2,
                    -0.0,
                    std::nullopt,
                    std::numeric_limits<double>::denorm_min(),
                    std::numeric_limits<double>::max(),
                    -1e-300,
                    std::nullopt,
                    499.3507605655497};
  o.row.settings = std::string(70000, 'x');  // longer than any 16-bit length
  o.row.summary = "";
  o.row.revision = "v0.1.0-12-g0e28a2a-dirty";
  o.timing.case_id = o.row.case_id;
  o.timing.wall_s = 0.004321;
  o.timing.cpu_s = 1.0 / 3.0;
  o.timing.plant_s = 1800.0000000000002;
  o.timing.worker = 255;
  o.timing.jobs = -1;
  return o;
}

TEST(EncodeOutcome, DecodesToEveryFieldExactly) {
  const CaseOutcome o = Awkward();
  const CaseOutcome d = DecodeOutcome(EncodeOutcome(o));
  EXPECT_EQ(d.row.case_id, o.row.case_id);
  EXPECT_EQ(d.row.case_index, o.row.case_index);
  EXPECT_EQ(d.row.case_label, o.row.case_label);
  EXPECT_EQ(d.row.coordinates, o.row.coordinates);
  EXPECT_EQ(d.row.seed_index, o.row.seed_index);
  EXPECT_EQ(d.row.seed, o.row.seed);
  EXPECT_EQ(d.row.rng, o.row.rng);
  EXPECT_EQ(d.row.ok, o.row.ok);
  EXPECT_EQ(d.row.error, o.row.error);
  EXPECT_EQ(d.row.error.size(), 22u);
  EXPECT_EQ(d.row.pmbc_version, o.row.pmbc_version);
  ASSERT_EQ(d.row.measures.size(), o.row.measures.size());
  for (std::size_t k = 0; k < o.row.measures.size(); ++k)
    ExpectSameBits(d.row.measures[k], o.row.measures[k]);
  EXPECT_TRUE(std::signbit(*d.row.measures[1]));
  EXPECT_EQ(d.row.settings, o.row.settings);
  EXPECT_EQ(d.row.summary, o.row.summary);
  EXPECT_EQ(d.row.revision, o.row.revision);
  EXPECT_EQ(d.timing.case_id, o.timing.case_id);
  EXPECT_EQ(Bits(d.timing.wall_s), Bits(o.timing.wall_s));
  EXPECT_EQ(Bits(d.timing.cpu_s), Bits(o.timing.cpu_s));
  EXPECT_EQ(Bits(d.timing.plant_s), Bits(o.timing.plant_s));
  EXPECT_EQ(d.timing.worker, o.timing.worker);
  EXPECT_EQ(d.timing.jobs, o.timing.jobs);
  EXPECT_EQ(EncodeOutcome(d), EncodeOutcome(o));
}

TEST(EncodeOutcome, ARealCaseDecodedIsStoredAsTheSameResultsRow) {
  const Study st = LoadStudyFile(kSource + "/tests/data/study-small.toml");
  ResultsDb direct(":memory:");
  ResultsDb sent(":memory:");
  for (const StudyCase& c : st.cases) {
    const CaseOutcome o = RunCase(st, c, 1, 1);
    ASSERT_TRUE(o.row.ok) << o.row.error;
    direct.Insert(o.row, o.timing);
    const CaseOutcome d = DecodeOutcome(EncodeOutcome(o));
    sent.Insert(d.row, d.timing);
  }
  const std::string dump = direct.DumpResults();
  EXPECT_NE(dump.find("iae=r:499.3507605655497\n"), std::string::npos)
      << "tests/data/golden-small.csv's number";
  EXPECT_EQ(dump, sent.DumpResults());
}

TEST(DecodeOutcome, RefusesBytesCutShortOrTooLongOrOfAnotherVersion) {
  const std::string bytes = EncodeOutcome(Awkward());
  for (std::size_t n :
       {std::size_t{0}, std::size_t{1}, std::size_t{9}, bytes.size() / 2, bytes.size() - 1}) {
    EXPECT_THROW((void)DecodeOutcome(std::string_view(bytes).substr(0, n)), std::runtime_error)
        << n;
  }
  try {
    (void)DecodeOutcome(bytes + "z");
    ADD_FAILURE() << "a trailing byte was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("has 1 bytes after its end"), std::string::npos)
        << e.what();
  }
  std::string other = bytes;
  other[0] = 1;  // before the revision field
  try {
    (void)DecodeOutcome(other);
    ADD_FAILURE() << "wire version 1 was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("every rank must run the same pmbc-mpi"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace pmbc::batch
