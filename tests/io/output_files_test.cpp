// Paths checked before the work (src/io/paths.hpp), several outputs written all or nothing
// (src/io/output_files.hpp) and the signal flag (src/io/interrupt.hpp).
#include "io/output_files.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <csignal>
#include <filesystem>
#include <functional>
#include <string>

#include "io/input_error.hpp"
#include "io/interrupt.hpp"
#include "io/paths.hpp"
#include "test_util/test_util.hpp"

namespace pmbc::io {
namespace {

namespace fs = std::filesystem;
using test::Contains;
using test::ReadText;
using test::ScratchDir;
using test::WriteText;

std::string InputErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

TEST(SameFile, ComparesFilesNotStrings) {
  ScratchDir dir;
  WriteText(dir / "a.csv", "x\n");
  fs::create_directory(dir / "sub");
  fs::create_symlink(dir / "a.csv", dir / "link.csv");
  fs::create_hard_link(dir / "a.csv", dir / "hard.csv");
  const std::string a = (dir / "a.csv").string();
  EXPECT_TRUE(SameFile(a, (dir / "sub" / ".." / "a.csv").string()));
  EXPECT_TRUE(SameFile(a, (dir / "link.csv").string()));
  EXPECT_TRUE(SameFile(a, (dir / "hard.csv").string()));
  EXPECT_FALSE(SameFile(a, (dir / "b.csv").string()));
  // Two files that do not exist yet: the same when their resolved paths are.
  EXPECT_TRUE(SameFile((dir / "new.csv").string(), (dir / "sub" / ".." / "new.csv").string()));
  EXPECT_FALSE(SameFile((dir / "new.csv").string(), (dir / "other.csv").string()));
}

TEST(CheckPaths, NamesTheFlagsOfAClashAndSkipsDevicesAndEmptyPaths) {
  ScratchDir dir;
  const std::string in = (dir / "in.csv").string();
  WriteText(in, "x\n");
  EXPECT_TRUE(Contains(InputErrorOf([&] {
                         CheckPaths({{"--in", in}}, {{"--out", in}});
                       }),
                       "--out '" + in + "' is the same file as the input --in '" + in + "'"));
  const std::string out = (dir / "o.csv").string();
  EXPECT_TRUE(Contains(InputErrorOf([&] {
                         CheckPaths({}, {{"--out", out}, {"--summary", out}});
                       }),
                       "--summary '" + out + "' is the same file as --out '" + out + "'"));
  EXPECT_EQ(InputErrorOf([&] {
              CheckPaths({{"--in", in}, {"--run", ""}},
                         {{"--out", "/dev/null"}, {"--summary", "/dev/null"}, {"--curve", ""}});
            }),
            "<no InputError>");
  EXPECT_TRUE(Contains(InputErrorOf([&] {
                         CheckPaths({{"--in", "/dev/null"}}, {});
                       }),
                       "--in '/dev/null' is not a regular file"));
  EXPECT_TRUE(Contains(InputErrorOf([&] {
                         CheckOutputFolder({"--db-dir", in});
                       }),
                       "--db-dir '" + in + "' is not a folder"));
  EXPECT_EQ(InputErrorOf([&] {
              CheckOutputFolder({"--db-dir", (dir / "new").string()});
            }),
            "<no InputError>");
}

TEST(OutputFiles, CommitRenamesEveryFileAndNothingBefore) {
  ScratchDir dir;
  const std::string a = (dir / "a.csv").string();
  const std::string b = (dir / "b.json").string();
  WriteText(b, "old\n");
  {
    OutputFiles files;
    files.Open({"--out", a}) << "a1\n";
    files.Open({"--summary", b}) << "b1\n";
    EXPECT_FALSE(fs::exists(a));
    EXPECT_EQ(ReadText(b), "old\n");
    EXPECT_EQ(dir.WorkEntries().size(), 3u);  // b.json and the two temporaries
    files.Commit();
  }
  EXPECT_EQ(ReadText(a), "a1\n");
  EXPECT_EQ(ReadText(b), "b1\n");
  EXPECT_EQ(dir.WorkEntries(), (std::vector<std::string>{"a.csv", "b.json"}));
}

TEST(OutputFiles, AnErrorBeforeCommitLeavesTheTargetsAsTheyWere) {
  ScratchDir dir;
  const std::string a = (dir / "a.csv").string();
  WriteText(a, "old\n");
  try {
    OutputFiles files;
    files.Open({"--out", a}) << "new\n";
    files.Open({"--summary", (dir / "s.json").string()}) << "{}\n";
    throw std::runtime_error("the work failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(ReadText(a), "old\n");
  EXPECT_EQ(dir.WorkEntries(), (std::vector<std::string>{"a.csv"}));
}

TEST(OutputFiles, AWriteErrorIsAWriteErrorAndAPendingSignalDiscards) {
  {
    OutputFiles files;
    files.Open({"--out", "/dev/full"}) << std::string(1 << 20, 'x');
    EXPECT_THROW(files.Commit(), WriteError);
  }
  ScratchDir dir;
  const std::string a = (dir / "a.csv").string();
  InstallInterruptHandlers();
  OutputFiles files;
  files.Open({"--out", a}) << "x\n";
  std::raise(SIGTERM);
  EXPECT_EQ(PendingSignal(), SIGTERM);
  try {
    files.Commit();
    ADD_FAILURE() << "Commit did not throw";
  } catch (const Interrupted& e) {
    EXPECT_EQ(e.signal(), SIGTERM);
    EXPECT_TRUE(Contains(e.what(), "interrupted by SIGTERM"));
  }
  ClearPendingSignal();
  EXPECT_TRUE(dir.WorkEntries().empty());
}

}  // namespace
}  // namespace pmbc::io
