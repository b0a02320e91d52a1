// Every shipped configuration file of hrov_sonar, loaded through the reading functions the
// nodes run (issue 16, cartographer's configuration-files test): the node file through
// readDetectionOptions (hrov::ParamLoader: bounds, unknown keys), the method files through
// the core's validator (loadSonarConfig). A typo key is refused by name.
#include <gtest/gtest.h>

#include "hrov_common/ros/config_test_util.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "detection_options.h"
#include "hrov_common/ros/launch_params.h"
#include "hrov_common/ros/param_loader.h"
#include "hrov_sonar/config.h"

namespace {

using hrov::cfgtest::joined;

const std::string kDir = HROV_SONAR_CONFIG_DIR;
// Node parameter files (hrov_sonar/DetectionNodelet) and method files
// (config/sonar_detection.yaml's format).
const std::set<std::string> kNodeFiles = {"detection_node.yaml"};
const std::set<std::string> kMethodFiles = {"sonar_detection.yaml", "sonar_detection_sim.yaml",
                                            "sonar_detection_aris.yaml"};
// Read by another package's node, and tested there: hrov_sim/PerceptionNodelet's parameters.
const std::set<std::string> kOtherPackages = {"perception_sim.yaml"};

// What the nodelet reads: ~lockstep_participant (hrov::LockstepParticipant::init) and the rest.
std::vector<std::string> problemsOf(const XmlRpc::XmlRpcValue& params, const std::string& what,
                                    hrov_sonar::DetectionOptions* out = nullptr) {
  hrov::ParamLoader p(params, "hrov_sonar/DetectionNodelet " + what);
  p.text("lockstep_participant", "");
  const hrov_sonar::DetectionOptions o =
      hrov_sonar::readDetectionOptions(p, kDir + "/sonar_detection_sim.yaml");
  if (out) *out = o;
  return p.problems();
}

XmlRpc::XmlRpcValue nodeFile() {
  return hrov::ParamLoader::yamlFileToXmlRpc(kDir + "/detection_node.yaml");
}

std::vector<std::string> errorsContaining(const std::vector<std::string>& probs,
                                          const std::string& text) {
  std::vector<std::string> r;
  for (const auto& s : probs)
    if (s.find(text) != std::string::npos) r.push_back(s);
  return r;
}

}  // namespace

TEST(ConfigFiles, EveryFileOfConfigIsCovered) {
  size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(kDir)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".yaml") continue;
    ++n;
    EXPECT_TRUE(kNodeFiles.count(name) || kMethodFiles.count(name) || kOtherPackages.count(name))
        << name << " is not loaded by this test: add it to one of its lists";
  }
  EXPECT_EQ(n, kNodeFiles.size() + kMethodFiles.size() + kOtherPackages.size());
}

TEST(ConfigFiles, NodeFilesLoadWithoutProblems) {
  for (const std::string& f : kNodeFiles) {
    hrov_sonar::DetectionOptions o;
    const auto probs = problemsOf(hrov::ParamLoader::yamlFileToXmlRpc(kDir + "/" + f), f, &o);
    EXPECT_TRUE(probs.empty()) << f << ":\n" << joined(probs);
    EXPECT_EQ(o.frames.map, "map");
  }
}

TEST(ConfigFiles, MethodFilesLoadThroughTheNodeReader) {
  for (const std::string& f : kMethodFiles) {
    EXPECT_NO_THROW(hrov_sonar::loadSonarConfig(kDir + "/" + f)) << f;
    XmlRpc::XmlRpcValue v = nodeFile();
    v["config_file"] = kDir + "/" + f;  // as perception.launch sets it
    hrov_sonar::DetectionOptions o;
    const auto probs = problemsOf(v, f, &o);
    EXPECT_TRUE(probs.empty()) << f << ":\n" << joined(probs);
    EXPECT_TRUE(o.pipeline.detection.keep_obstacle_pixels);
  }
}

// The launch files that start the detector set no key it does not read.
TEST(ConfigFiles, LaunchFilesSetNoUnknownKey) {
  for (const std::string launch :
       {"hrov_sonar perception.launch", "hrov_oculus oculus_perception.launch"}) {
    const XmlRpc::XmlRpcValue v = hrov::launchParams(launch, "/sonar_detection");
    ASSERT_TRUE(v.valid() && v.hasMember("config_file"))
        << "no /sonar_detection parameters in " << launch;
    const auto probs = problemsOf(v, launch);
    EXPECT_TRUE(probs.empty()) << launch << ":\n" << joined(probs);
  }
}

TEST(ConfigFiles, TypoKeyIsRefusedByName) {
  XmlRpc::XmlRpcValue v = nodeFile();
  v["nav_wait_ss"] = 0.5;
  const auto probs = problemsOf(v, "typo");
  ASSERT_EQ(probs.size(), 1u) << joined(probs);
  EXPECT_NE(probs[0].find("unknown parameter ~nav_wait_ss"), std::string::npos) << probs[0];
  // A typo inside a group too.
  XmlRpc::XmlRpcValue g = nodeFile();
  g["octomap"]["enabeld"] = true;
  EXPECT_EQ(errorsContaining(problemsOf(g, "typo"), "~octomap/enabeld").size(), 1u);
}

TEST(ConfigFiles, BadValuesNameFieldValueAndBound) {
  XmlRpc::XmlRpcValue v = nodeFile();
  v["nav_buffer_s"] = 0.0;           // (0, 600] s
  v["cloud_every_n_pings"] = 0;      // [1, 100000]
  v["octomap_marker_tile_m"] = 0.2;  // < the OctoMap resolution 0.5 m
  v["octomap_save_path"] = std::string("maps/x.bt");
  const auto probs = problemsOf(v, "bad");
  EXPECT_EQ(probs.size(), 4u) << joined(probs);
  EXPECT_EQ(errorsContaining(probs, "~nav_buffer_s = 0 is outside (0, 600] s").size(), 1u)
      << joined(probs);
  EXPECT_EQ(errorsContaining(probs, "~cloud_every_n_pings = 0 is outside [1, 100000]").size(), 1u)
      << joined(probs);
  EXPECT_EQ(errorsContaining(probs, "~octomap_marker_tile_m = 0.2").size(), 1u) << joined(probs);
  EXPECT_EQ(errorsContaining(probs, "relative").size(), 1u) << joined(probs);
}

TEST(ConfigFiles, BadMethodFileIsReportedWithItsKey) {
  const std::string f =
      std::filesystem::temp_directory_path() / "hrov_sonar_config_files_test.yaml";
  {
    std::ofstream out(f);
    out << "detection: {power_law_gian: 0.1}\n";
  }
  XmlRpc::XmlRpcValue v = nodeFile();
  v["config_file"] = f;
  const auto probs = problemsOf(v, "method");
  std::remove(f.c_str());
  ASSERT_EQ(probs.size(), 1u) << joined(probs);
  EXPECT_NE(probs[0].find("detection.power_law_gian"), std::string::npos) << probs[0];
  XmlRpc::XmlRpcValue m = nodeFile();
  m["config_file"] = std::string("/nonexistent/sonar.yaml");
  EXPECT_EQ(problemsOf(m, "missing").size(), 1u);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
