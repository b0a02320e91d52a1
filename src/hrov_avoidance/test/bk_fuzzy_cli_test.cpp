#include "hrov_avoidance/bk_fuzzy_cli.h"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

using hrov_avoidance::runBkFuzzyCli;

namespace {
struct CliRun {
  int code;
  std::string out, err;
};
CliRun run(std::vector<const char*> args) {
  args.insert(args.begin(), "bk_fuzzy");
  std::ostringstream out, err;
  const int code = runBkFuzzyCli(static_cast<int>(args.size()), args.data(), out, err);
  return {code, out.str(), err.str()};
}
const char* kS = "4,4,4,2,1,2,4,4,2";
const char* kR = "1,2,3,4,3,2,1,1,1";
}  // namespace

TEST(BkFuzzyCli, WorkedExampleText) {
  const CliRun r = run({"--safety", kS, "--remoteness", kR});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("alpha (6.12) = 0.986"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("chosen section: S4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("yaw_rate_deg_s (6.15): -1.0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("favourable sections: S4\n"), std::string::npos) << r.out;
  // First row of R: S1 mu_r = 0.018, mu_s = 0.731.
  EXPECT_NE(r.out.find("S1  0.018  0.731"), std::string::npos) << r.out;
}

TEST(BkFuzzyCli, WorkedExampleJson) {
  const CliRun r = run({"--safety", kS, "--remoteness", kR, "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string& j = r.out;
  EXPECT_EQ(j.front(), '{');
  EXPECT_EQ(j.substr(j.size() - 2), "}\n");
  EXPECT_NE(j.find("\"R\":[[0.018,0.731],[0.047,0.731]"), std::string::npos) << j;
  EXPECT_NE(j.find("\"T\":[[1,1,1,1,1,1,1,1,1],[0.9855,1,"), std::string::npos) << j;
  EXPECT_NE(j.find("\"alpha\":0.9855"), std::string::npos) << j;
  EXPECT_NE(j.find("\"section\":4"), std::string::npos) << j;
  EXPECT_NE(j.find("\"yaw_rate_deg_s\":-1}"), std::string::npos) << j;
}

TEST(BkFuzzyCli, ExactAndTargetSection) {
  const CliRun e = run({"--safety", kS, "--remoteness", kR, "--exact", "--json"});
  ASSERT_EQ(e.code, 0);
  EXPECT_NE(e.out.find("\"alpha\":0.98528"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("\"section\":4"), std::string::npos);
  // Free field, target in S9.
  const CliRun f = run({"--safety", "1,1,1,1,1,1,1,1,1", "--remoteness", "1,1,1,1,1,1,2,3,4",
                        "--json", "--target-section", "9"});
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_NE(f.out.find("\"section\":9,\"yaw_rate_deg_s\":4}"), std::string::npos) << f.out;
}

TEST(BkFuzzyCli, BadArgumentsExit2WithUsage) {
  const std::vector<std::vector<const char*>> bad = {
      {},
      {"--safety", kS},
      {"--safety", "4,4,4,2,1,2,4,4", "--remoteness", kR},
      {"--safety", "4,4,4,2,1,2,4,4,5", "--remoteness", kR},
      {"--safety", kS, "--remoteness", "1,2,3,4,3,2,1,1,x"},
      {"--safety", kS, "--remoteness", "1,2,3,4,3,2,1,1,1,"},
      {"--safety", kS, "--remoteness", kR, "--frobnicate"},
      {"--safety", kS, "--remoteness"},
      {"--safety", kS, "--remoteness", kR, "--target-section", "12"},
  };
  for (const auto& args : bad) {
    const CliRun r = run(args);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("usage: bk_fuzzy"), std::string::npos);
    EXPECT_TRUE(r.out.empty());
  }
  const CliRun h = run({"--help"});
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("usage: bk_fuzzy"), std::string::npos);
}

TEST(BkFuzzyCli, Executable) {
  const std::string exe = HROV_AVOIDANCE_BK_FUZZY_EXE;
  int st = std::system((exe + " --safety 4,4,4,2,1,2,4,4,2 --remoteness 1,2,3,4,3,2,1,1,1 --json"
                              " > /dev/null")
                           .c_str());
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 0);
  st = std::system((exe + " --safety 1,2 2> /dev/null").c_str());
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 2);
}
