// Every shipped configuration file of hrov_oculus, loaded through the reading function the
// nodelet runs (issue 16): config/oculus.yaml through readOculusOptions (hrov::ParamLoader:
// bounds, unknown keys, the core's cross-field checks), the detector file through
// hrov_sonar's validator, as the driver's detector_config (oculus.launch). A typo is refused.
#include <gtest/gtest.h>

#include "hrov_common/ros/config_test_util.h"

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "hrov_common/ros/launch_params.h"
#include "hrov_common/ros/param_loader.h"
#include "hrov_sonar/config.h"
#include "oculus_options.h"

namespace {

using hrov::cfgtest::anyContains;
using hrov::cfgtest::joined;

const std::string kDir = HROV_OCULUS_CONFIG_DIR;
const std::string kDetector = kDir + "/sonar_detection_oculus.yaml";
const std::set<std::string> kNodeFiles = {"oculus.yaml"};
const std::set<std::string> kDetectorFiles = {"sonar_detection_oculus.yaml"};

std::vector<std::string> problemsOf(XmlRpc::XmlRpcValue v,
                                    hrov_oculus::OculusOptions* out = nullptr) {
  hrov::ParamLoader p(v, "hrov_oculus/OculusNodelet");
  const hrov_oculus::OculusOptions o = hrov_oculus::readOculusOptions(p, kDetector);
  if (out) *out = o;
  return p.problems();
}

XmlRpc::XmlRpcValue nodeFile() {
  return hrov::ParamLoader::yamlFileToXmlRpc(kDir + "/oculus.yaml");
}

}  // namespace

TEST(ConfigFiles, EveryFileOfConfigIsCovered) {
  for (const auto& e : std::filesystem::directory_iterator(kDir)) {
    if (e.path().extension() != ".yaml") continue;
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(kNodeFiles.count(name) || kDetectorFiles.count(name))
        << name << " is not loaded by this test";
  }
}

TEST(ConfigFiles, NodeFileLoadsWithEveryDetectorFile) {
  for (const std::string& d : kDetectorFiles) {
    EXPECT_NO_THROW(hrov_sonar::loadSonarConfig(kDir + "/" + d)) << d;
    XmlRpc::XmlRpcValue v = nodeFile();
    v["detector_config"] = kDir + "/" + d;  // as oculus.launch sets it
    hrov_oculus::OculusOptions o;
    const auto probs = problemsOf(v, &o);
    EXPECT_TRUE(probs.empty()) << d << ":\n" << joined(probs);
    EXPECT_EQ(o.frames.sonar, "sonar_link");
    EXPECT_DOUBLE_EQ(o.fire.range_m, 40.0);
    EXPECT_DOUBLE_EQ(o.layout.max_range_m, 40.0);  // from the detector file
    EXPECT_EQ(o.layout.width, 512);
  }
}

// The launch files set no key the driver does not read (both start it as /oculus).
TEST(ConfigFiles, LaunchFilesSetNoUnknownKey) {
  for (const std::string launch :
       {"hrov_oculus oculus.launch", "hrov_oculus oculus.launch use_nodelets:=true",
        "hrov_oculus oculus_perception.launch"}) {
    const XmlRpc::XmlRpcValue v = hrov::launchParams(launch, "/oculus");
    ASSERT_TRUE(v.valid() && v.hasMember("detector_config"))
        << "no /oculus parameters in " << launch;
    const auto probs = problemsOf(v);
    EXPECT_TRUE(probs.empty()) << launch << ":\n" << joined(probs);
  }
}

TEST(ConfigFiles, TypoKeyIsRefusedByName) {
  XmlRpc::XmlRpcValue v = nodeFile();
  v["gain_percnt"] = 3.0;
  const auto probs = problemsOf(v);
  ASSERT_EQ(probs.size(), 1u) << joined(probs);
  EXPECT_NE(probs[0].find("unknown parameter ~gain_percnt"), std::string::npos) << probs[0];
  // The old frame key is refused too (it is ~sonar_frame now).
  XmlRpc::XmlRpcValue f = nodeFile();
  f["frame_id"] = std::string("sonar_link");
  EXPECT_TRUE(anyContains(problemsOf(f), "unknown parameter ~frame_id"));
}

TEST(ConfigFiles, BadValuesNameFieldValueAndBound) {
  XmlRpc::XmlRpcValue v = nodeFile();
  v["data_port"] = 70000;
  v["range_m"] = 50.0;       // within [0.1, 120] but beyond the M1200d's 40 m in mode 1
  v["backoff_max_s"] = 0.1;  // below backoff_initial_s
  v["raw_width"] = 5;
  v["model"] = std::string("M900");
  const auto probs = problemsOf(v);
  EXPECT_TRUE(anyContains(probs, "~data_port = 70000 is outside [1, 65535]")) << joined(probs);
  EXPECT_TRUE(anyContains(probs, "range_m = 50 outside [0.1, 40] (M1200d in master mode 1)"))
      << joined(probs);
  EXPECT_TRUE(anyContains(probs, "backoff_max_s")) << joined(probs);
  EXPECT_TRUE(anyContains(probs, "~raw_width = 5 is outside [16, 4096]")) << joined(probs);
  EXPECT_TRUE(anyContains(probs, "model = 'M900'")) << joined(probs);
}

TEST(ConfigFiles, MissingDetectorFileIsReported) {
  XmlRpc::XmlRpcValue v = nodeFile();
  v["detector_config"] = std::string("/nonexistent/sonar.yaml");
  const auto probs = problemsOf(v);
  ASSERT_EQ(probs.size(), 1u) << joined(probs);
  EXPECT_NE(probs[0].find("~detector_config /nonexistent/sonar.yaml"), std::string::npos)
      << probs[0];
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
