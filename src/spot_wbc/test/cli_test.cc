// The spot_wbc command line: exit codes 0 / 2 / 3, progress lines, no partial file on failure.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace {

struct RunResult {
  int code;
  std::string out;
};

RunResult run(const std::string& args) {
  const std::string cmd = std::string(SPOT_WBC_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }
std::string data(const std::string& name) { return std::string(SPOT_WBC_TEST_DATA) + "/" + name; }

TEST(Cli, WritesTrajectoryForASpotGaitFile) {
  const std::string out = ::testing::TempDir() + "/spot_wbc_cli_ok.json";
  std::remove(out.c_str());
  const RunResult r = run("--gait " + data("gait_short.json") + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("step 1/3 front_left: success"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("step 3/3"), std::string::npos) << r.out;
  ASSERT_TRUE(exists(out));
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("\"dense\": {\"rate_hz\": 1000"), std::string::npos);
  EXPECT_FALSE(exists(out + ".tmp"));
}

TEST(Cli, BadInputExitsTwo) {
  const std::string out = ::testing::TempDir() + "/spot_wbc_cli_bad.json";
  std::remove(out.c_str());
  EXPECT_EQ(run("--gait " + data("gait_malformed.json") + " --out " + out).code, 2);
  EXPECT_EQ(run("--gait " + data("gait_bad_q.json") + " --out " + out).code, 2);
  EXPECT_EQ(run("--gait " + data("gait_short.json") + " --out " + out + " --knots 2").code, 2);
  EXPECT_EQ(run("--gait " + data("gait_short.json")).code, 2);  // --out missing
  EXPECT_EQ(run("--gait " + data("gait_short.json") + " --out " + out + " --mu -1").code, 2);
  EXPECT_FALSE(exists(out));
}

TEST(Cli, FailedStepExitsThreeAndWritesNothing) {
  const std::string out = ::testing::TempDir() + "/spot_wbc_cli_fail.json";
  std::remove(out.c_str());
  // 0.05 s per step is dynamically impossible (see Step.InfeasibleDynamicsAreReportedNotSoftened).
  const RunResult r = run("--gait " + data("gait_short.json") + " --out " + out + " --duration 0.05 --max-iter 10");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("violated by"), std::string::npos) << r.out;
  EXPECT_FALSE(exists(out));
}

}  // namespace
