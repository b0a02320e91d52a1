// Every shipped YAML of hrov_avoidance/config loads through the reader the nodelet uses
// (issue 16): *_node.yaml through readOptions (hrov::ParamLoader: bounds, unknown keys refused),
// the method files through paramsFromYamlFile. A typo key is refused by both.
#include <gtest/gtest.h>

#include "hrov_common/ros/config_test_util.h"

#include <fstream>
#include <string>
#include <vector>

#include "hrov_avoidance/params.h"
#include "options.h"

namespace {

const std::string kConfig = std::string(HROV_AVOIDANCE_SOURCE_DIR) + "/config";

std::vector<std::string> yamlFiles() { return hrov::cfgtest::yamlFilesIn(kConfig); }

bool isNodeFile(const std::string& n) {
  return n.size() > 10 && n.compare(n.size() - 10, 10, "_node.yaml") == 0;
}

std::vector<std::string> nodeProblems(const std::string& path) {
  hrov::ParamLoader p(hrov::ParamLoader::yamlFileToXmlRpc(path), "hrov_avoidance/AvoidanceNodelet",
                      path + ": ");
  hrov_avoidance::readOptions(p, kConfig + "/avoidance.yaml");
  return p.problems();
}

}  // namespace

TEST(ConfigFiles, EveryShippedYamlLoads) {
  const std::vector<std::string> files = yamlFiles();
  int node = 0, method = 0;
  for (const std::string& f : files) {
    const std::string path = kConfig + "/" + f;
    if (isNodeFile(f)) {
      const std::vector<std::string> problems = nodeProblems(path);
      EXPECT_TRUE(problems.empty()) << f << ": " << (problems.empty() ? "" : problems.front());
      ++node;
    } else {
      EXPECT_NO_THROW(hrov_avoidance::paramsFromYamlFile(path)) << f;
      ++method;
    }
  }
  EXPECT_GE(node, 1);
  EXPECT_GE(method, 2);  // avoidance.yaml, avoidance_vertical.yaml
}

TEST(ConfigFiles, ShippedDefaultsKeepTheThesisBehaviour) {
  EXPECT_FALSE(hrov_avoidance::paramsFromYamlFile(kConfig + "/avoidance.yaml").vertical.enabled);
  EXPECT_TRUE(
      hrov_avoidance::paramsFromYamlFile(kConfig + "/avoidance_vertical.yaml").vertical.enabled);
}

TEST(ConfigFiles, TypoKeyIsRefused) {
  const std::string dir = ::testing::TempDir();
  const std::string node = dir + "/typo_node.yaml";
  std::ofstream(node) << "enabled: true\ncontrol_period_s: 0.05\nobstacle_timout_s: 1.5\n";
  const std::vector<std::string> problems = nodeProblems(node);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("obstacle_timout_s"), std::string::npos) << problems[0];
  // A value out of its bound names the field, its value and the bound.
  const std::string bad = dir + "/bad_node.yaml";
  std::ofstream(bad) << "control_period_s: 5.0\n";
  const std::vector<std::string> b = nodeProblems(bad);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_NE(b[0].find("control_period_s"), std::string::npos) << b[0];
  EXPECT_NE(b[0].find("5"), std::string::npos) << b[0];
  const std::string method = dir + "/typo_method.yaml";
  std::ofstream(method) << "avoidance:\n  reactive_gian: 120\n";
  EXPECT_THROW(hrov_avoidance::paramsFromYamlFile(method), std::invalid_argument);
}
