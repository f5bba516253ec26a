#include "spot_io/run_folder.h"

#include "temp_folder_test.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace spot_io {
namespace {
namespace fs = std::filesystem;

class RunFolderTest : public TempFolderTest {
 protected:
  static void Put(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
  }
  // The names in the test folder (lock files included).
  std::set<std::string> Names() const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.insert(e.path().filename().string());
    return names;
  }
  // A run into `out` writing the given files (summary.json always).
  static void Run(const std::string& out, const std::string& tag) {
    RunFolder f = RunFolder::Begin(out);
    Put((fs::path(f.staging()) / "a.txt").string(), tag);
    Put((fs::path(f.staging()) / "summary.json").string(), "{\"run\": \"" + tag + "\"}");
    f.Commit();
  }
};

TEST_F(RunFolderTest, NewFolderAppearsOnlyAtCommit) {
  const std::string out = Path("run");
  RunFolder f = RunFolder::Begin(out);
  EXPECT_FALSE(fs::exists(out));
  ASSERT_TRUE(fs::is_directory(f.staging()));
  EXPECT_TRUE(fs::is_empty(f.staging()));
  EXPECT_EQ(fs::path(f.staging()).parent_path(), dir_);
  Put((fs::path(f.staging()) / "summary.json").string(), "{}");
  f.Commit();
  EXPECT_TRUE(fs::exists(fs::path(out) / "summary.json"));
  EXPECT_TRUE(f.previous().empty());
  // Only the run and its (empty) lock file: no staging folder left.
  EXPECT_EQ(Names(), (std::set<std::string>{"run", ".run.lock"}));
}

TEST_F(RunFolderTest, RerunKeepsThePreviousRunWhole) {
  const std::string out = Path("run");
  Run(out, "first");
  Run(out, "second");
  EXPECT_EQ(Slurp(out + "/a.txt"), "second");
  EXPECT_EQ(Slurp(out + ".prev/a.txt"), "first");
  Run(out, "third");  // the older .prev goes
  EXPECT_EQ(Slurp(out + "/a.txt"), "third");
  EXPECT_EQ(Slurp(out + ".prev/a.txt"), "second");
  EXPECT_EQ(Names(), (std::set<std::string>{"run", "run.prev", ".run.lock"}));
}

TEST_F(RunFolderTest, TrailingSlashIsTheSameFolder) {
  Run(Path("run") + "/", "first");
  Run(Path("run"), "second");
  EXPECT_EQ(Slurp(Path("run/a.txt")), "second");
  EXPECT_EQ(Slurp(Path("run.prev/a.txt")), "first");
}

TEST_F(RunFolderTest, AbandonedRunLeavesTheDestinationUntouched) {
  const std::string out = Path("run");
  Run(out, "first");
  {
    RunFolder f = RunFolder::Begin(out);
    Put((fs::path(f.staging()) / "a.txt").string(), "half");
    // destroyed without Commit(): an exception in the run, say
  }
  EXPECT_EQ(Slurp(out + "/a.txt"), "first");
  EXPECT_FALSE(fs::exists(out + ".prev"));
  EXPECT_EQ(Names(), (std::set<std::string>{"run", ".run.lock"}));
}

TEST_F(RunFolderTest, EmptyFolderIsReplacedWithoutPrev) {
  const std::string out = Path("run");
  fs::create_directory(out);
  Run(out, "first");
  EXPECT_EQ(Slurp(out + "/a.txt"), "first");
  EXPECT_FALSE(fs::exists(out + ".prev"));
}

TEST_F(RunFolderTest, RefusesAFolderThatIsNotARun) {
  const std::string out = Path("home");
  fs::create_directory(out);
  Put(out + "/thesis.tex", "precious");
  try {
    (void)RunFolder::Begin(out);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(e.file(), out);
    EXPECT_NE(e.problem().find("not a previous run"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Slurp(out + "/thesis.tex"), "precious");
  // ... and a file in its place.
  Put(Path("file"), "x");
  EXPECT_THROW((void)RunFolder::Begin(Path("file")), IoError);
  EXPECT_EQ(Slurp(Path("file")), "x");
  // No staging folder left by the refusals.
  for (const std::string& n : Names()) EXPECT_EQ(n.find("staging"), std::string::npos) << n;
}

TEST_F(RunFolderTest, KeepPreviousFalseRefusesAnyNonEmptyFolder) {
  const std::string out = Path("run");
  Run(out, "first");
  RunFolderOptions o;
  o.keep_previous = false;
  EXPECT_THROW((void)RunFolder::Begin(out, o), IoError);
  EXPECT_EQ(Slurp(out + "/a.txt"), "first");
}

TEST_F(RunFolderTest, SecondRunOnTheSameFolderIsRefusedWhileTheFirstRuns) {
  const std::string out = Path("run");
  RunFolder first = RunFolder::Begin(out);
  // flock locks belong to the open file description: a second process is what a second run is.
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    try {
      (void)RunFolder::Begin(out);
      ::_exit(0);
    } catch (const IoError& e) {
      ::_exit(std::string(e.problem()).find("another run holds the lock") != std::string::npos ? 7 : 8);
    }
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 7) << "the second run was not refused by the lock";
  Put((fs::path(first.staging()) / "summary.json").string(), "{}");
  first.Commit();
  EXPECT_TRUE(fs::exists(out + "/summary.json"));
  // Once the first is gone the next run goes ahead.
  { RunFolder after = std::move(first); }
  Run(out, "next");
  EXPECT_EQ(Slurp(out + "/a.txt"), "next");
}

TEST_F(RunFolderTest, KilledRunLeavesThePreviousRunAndItsStagingIsCleanedUp) {
  const std::string out = Path("run");
  Run(out, "first");
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    RunFolder f = RunFolder::Begin(out);
    Put((fs::path(f.staging()) / "a.txt").string(), "half");
    Put((fs::path(f.staging()) / "summary.json").string(), "{\"run\": \"killed\"}");
    const char c = 'x';
    (void)!::write(ready[1], &c, 1);
    ::pause();  // killed here, before Commit()
    ::_exit(0);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(ready[0]);
  ::close(ready[1]);
  // The destination is the first run, whole; the dead run's staging folder is there ...
  EXPECT_EQ(Slurp(out + "/a.txt"), "first");
  int staging = 0;
  for (const std::string& n : Names()) staging += n.find(".run.staging-") == 0 ? 1 : 0;
  EXPECT_EQ(staging, 1);
  // ... until the next run (the lock died with the process) removes it.
  Run(out, "second");
  EXPECT_EQ(Slurp(out + "/a.txt"), "second");
  EXPECT_EQ(Slurp(out + ".prev/a.txt"), "first");
  EXPECT_EQ(Names(), (std::set<std::string>{"run", "run.prev", ".run.lock"}));
}

TEST_F(RunFolderTest, BadDestinations) {
  EXPECT_THROW((void)RunFolder::Begin(""), IoError);
  EXPECT_THROW((void)RunFolder::Begin("/"), IoError);
  EXPECT_THROW((void)RunFolder::Begin(Path(".")), IoError);
  // A parent that is a file cannot hold the run.
  Put(Path("f"), "x");
  EXPECT_THROW((void)RunFolder::Begin(Path("f/run")), IoError);
}

TEST_F(RunFolderTest, MissingParentsAreCreated) {
  Run(Path("a/b/run"), "deep");
  EXPECT_EQ(Slurp(Path("a/b/run/a.txt")), "deep");
}

}  // namespace
}  // namespace spot_io
