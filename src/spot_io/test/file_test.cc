#include "spot_io/file.h"

#include "temp_folder_test.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace spot_io {
namespace {
namespace fs = std::filesystem;

// A fresh folder per test.
class FileTest : public TempFolderTest {
 protected:
  // Names in the folder other than the given ones (temporary files left behind).
  std::vector<std::string> Others(const std::string& keep) const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) {
      if (e.path().filename() != keep) names.push_back(e.path().filename().string());
    }
    return names;
  }
};

template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  }
  return "<no IoError>";
}

TEST_F(FileTest, WritesReadsAndReplaces) {
  const std::string p = Path("a.json");
  WriteFileAtomically(p, "first");
  EXPECT_EQ(ReadFile(p, "test file"), "first");
  WriteFileAtomically(p, std::string(100000, 'x'));
  EXPECT_EQ(ReadFile(p, "test file"), std::string(100000, 'x'));
  EXPECT_EQ(fs::status(p).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                fs::perms::others_read);
  EXPECT_TRUE(Others("a.json").empty());
}

TEST_F(FileTest, MissingFolderIsAnErrorNamingTheFile) {
  const std::string p = Path("no_such_dir/a.json");
  const std::string e = ErrorOf([&] { WriteFileAtomically(p, "x"); });
  EXPECT_NE(e.find(p + ": cannot create a temporary file in the folder"), std::string::npos) << e;
  EXPECT_NE(e.find("No such file or directory"), std::string::npos) << e;
}

TEST_F(FileTest, DirectoryAsOutputIsRefusedAndKept) {
  const std::string e = ErrorOf([&] { WriteFileAtomically(dir_.string(), "x"); });
  EXPECT_NE(e.find("it is a directory"), std::string::npos) << e;
  EXPECT_TRUE(fs::is_directory(dir_));
}

// A full disk, simulated by the file size limit (write() fails with EFBIG once the limit is
// reached, as it fails with ENOSPC on a full disk): the old file stays, no temporary is left.
TEST_F(FileTest, FailedWriteLeavesTheOldFileAndNoTemporary) {
  const std::string p = Path("old.json");
  WriteFileAtomically(p, "old contents");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    try {
      WriteFileAtomically(p, std::string(1 << 20, 'y'));
    } catch (const IoError& e) {
      const std::string what = e.what();
      ::_exit(what.find("cannot write") != std::string::npos &&
                      what.find("File too large") != std::string::npos
                  ? 42
                  : 1);
    }
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 42) << "the write must fail with an IoError naming EFBIG";
  EXPECT_EQ(Slurp(p), "old contents");
  EXPECT_TRUE(Others("old.json").empty());
}

TEST_F(FileTest, SeveralFilesAreWrittenAllOrNone) {
  const std::string a = Path("a.json"), b = Path("b.svg");
  WriteFileAtomically(a, "old a");
  // The second file cannot be written: the first keeps its old contents.
  const std::string e = ErrorOf([&] { WriteFilesAtomically({{a, "new a"}, {Path("none/b"), "b"}}); });
  EXPECT_NE(e.find("none/b: cannot create a temporary file"), std::string::npos) << e;
  EXPECT_EQ(Slurp(a), "old a");
  EXPECT_TRUE(Others("a.json").empty());
  WriteFilesAtomically({{a, "new a"}, {b, "new b"}});
  EXPECT_EQ(Slurp(a), "new a");
  EXPECT_EQ(Slurp(b), "new b");
}

TEST_F(FileTest, ReadErrors) {
  EXPECT_NE(ErrorOf([&] { (void)ReadFile(Path("none.json"), "plan file"); })
                .find("none.json: cannot open plan file: No such file"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { (void)ReadFile(dir_.string(), "plan file"); }).find("it is a directory"),
            std::string::npos);
  WriteFileAtomically(Path("big"), std::string(2000, 'b'));
  EXPECT_NE(ErrorOf([&] { (void)ReadFile(Path("big"), "plan file", 1000); })
                .find("more than the limit of"),
            std::string::npos);
  EXPECT_EQ(ReadFile(Path("big"), "plan file", 2000).size(), 2000u);
}

// /dev/zero never ends: the limit stops it.
TEST_F(FileTest, EndlessInputStopsAtTheLimit) {
  const std::string e = ErrorOf([] { (void)ReadFile("/dev/zero", "terrain file", 1 << 20); });
  EXPECT_NE(e.find("/dev/zero: terrain file holds more than the limit of 1 MiB"), std::string::npos)
      << e;
}

TEST_F(FileTest, CheckOutputs) {
  const std::string in = Path("plan.json");
  WriteFileAtomically(in, "plan");
  fs::create_symlink(in, Path("link.json"));
  EXPECT_NO_THROW(CheckOutputs({{"--out", Path("gait.json")}, {"--svg", Path("gait.svg")}},
                               {{"--plan", in}}));
  EXPECT_TRUE(Others("plan.json").size() == 1);  // only link.json: the probe file is gone
  for (const std::string& same : {in, Path("link.json"), (dir_ / "." / "plan.json").string()}) {
    const std::string e = ErrorOf([&] { CheckOutputs({{"--out", same}}, {{"--plan", in}}); });
    EXPECT_NE(e.find("--out is the same file as the input --plan"), std::string::npos) << e;
  }
  EXPECT_NE(ErrorOf([&] {
              CheckOutputs({{"--out", Path("x.json")}, {"--svg", Path("./x.json")}});
            }).find("--svg is the same file as --out"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { CheckOutputs({{"--out", dir_.string()}}); }).find("--out: cannot write: it is a directory"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { CheckOutputs({{"--out", Path("none/x.json")}}); })
                .find("does not exist"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { CheckOutputs({{"--out", in + "/x.json"}}); }).find("is not a folder"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { CheckOutputs({{"--out", ""}}); }).find("--out: no file name given"),
            std::string::npos);
  EXPECT_EQ(ReadFile(in, "plan"), "plan");
}

}  // namespace
}  // namespace spot_io
