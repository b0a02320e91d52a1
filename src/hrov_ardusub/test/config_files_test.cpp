// Every shipped configuration file of hrov_ardusub, and the ardusub / dvl parameters of
// launch/vehicle.launch, loaded through the reading functions the nodes run (issue 16):
// hrov::ParamLoader bounds, unknown keys refused, the core's cross-field checks.
#include <gtest/gtest.h>

#include "hrov_common/ros/config_test_util.h"

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "hrov_common/ros/launch_params.h"
#include "hrov_common/ros/param_loader.h"
#include "node_options.h"

namespace {

using hrov::cfgtest::anyContains;
using hrov::cfgtest::joined;

const std::string kDir = HROV_ARDUSUB_CONFIG_DIR;
const std::set<std::string> kArdusubFiles = {"ardusub.yaml"};

std::vector<std::string> ardusubProblems(const XmlRpc::XmlRpcValue& v,
                                         hrov_ardusub::ArdusubNodeOptions* out = nullptr) {
  hrov::ParamLoader p(v, "hrov_ardusub/ardusub_node");
  const auto o = hrov_ardusub::readArdusubOptions(p, "/home/test");
  if (out) *out = o;
  return p.problems();
}

std::vector<std::string> dvlProblems(const XmlRpc::XmlRpcValue& v,
                                     hrov_ardusub::DvlNodeOptions* out = nullptr) {
  hrov::ParamLoader p(v, "hrov_ardusub/dvl_node");
  const auto o = hrov_ardusub::readDvlOptions(p);
  if (out) *out = o;
  return p.problems();
}

XmlRpc::XmlRpcValue ardusubFile() {
  return hrov::ParamLoader::yamlFileToXmlRpc(kDir + "/ardusub.yaml");
}

}  // namespace

TEST(ConfigFiles, EveryFileOfConfigIsCovered) {
  for (const auto& e : std::filesystem::directory_iterator(kDir)) {
    if (e.path().extension() != ".yaml") continue;
    EXPECT_TRUE(kArdusubFiles.count(e.path().filename().string()))
        << e.path() << " is not loaded by this test";
  }
}

TEST(ConfigFiles, ArdusubFileLoads) {
  for (const std::string& f : kArdusubFiles) {
    hrov_ardusub::ArdusubNodeOptions o;
    const auto probs = ardusubProblems(hrov::ParamLoader::yamlFileToXmlRpc(kDir + "/" + f), &o);
    EXPECT_TRUE(probs.empty()) << f << ":\n" << joined(probs);
    EXPECT_EQ(o.interface.sysid, 255);
    EXPECT_DOUBLE_EQ(o.layout.curve.k_forward, 3.97e-6);
    EXPECT_DOUBLE_EQ(o.interface.pwm.max_rpm, 3600.0);
    EXPECT_EQ(o.interface.state_file, "/home/test/.hrov/ardusub_params.txt");
    EXPECT_EQ(o.frames.base_frd, "base_link_frd");
  }
}

// launch/vehicle.launch (the real vehicle) sets no key the nodes do not read.
TEST(ConfigFiles, VehicleLaunchSetsNoUnknownKey) {
  const std::string launch = "hrov_ardusub vehicle.launch";
  const XmlRpc::XmlRpcValue ardusub = hrov::launchParams(launch, "/ardusub");
  ASSERT_TRUE(ardusub.valid() && ardusub.hasMember("mavlink_url"))
      << "no /ardusub parameters in " << launch;
  const auto pa = ardusubProblems(ardusub);
  EXPECT_TRUE(pa.empty()) << "/ardusub in " << launch << ":\n" << joined(pa);
  const XmlRpc::XmlRpcValue dvl = hrov::launchParams(launch, "/dvl");
  ASSERT_TRUE(dvl.valid() && dvl.hasMember("host")) << "no /dvl parameters in " << launch;
  hrov_ardusub::DvlNodeOptions d;
  const auto pd = dvlProblems(dvl, &d);
  EXPECT_TRUE(pd.empty()) << "/dvl in " << launch << ":\n" << joined(pd);
  EXPECT_EQ(d.port, 16171);
}

TEST(ConfigFiles, TypoKeyIsRefusedByName) {
  XmlRpc::XmlRpcValue v = ardusubFile();
  v["pwm"]["limit_uss"] = 100.0;
  const auto probs = ardusubProblems(v);
  ASSERT_EQ(probs.size(), 1u) << joined(probs);
  EXPECT_NE(probs[0].find("unknown parameter ~pwm/limit_uss"), std::string::npos) << probs[0];
  XmlRpc::XmlRpcValue d;
  d["hots"] = std::string("10.0.0.1");
  const auto pd = dvlProblems(d);
  ASSERT_EQ(pd.size(), 1u) << joined(pd);
  EXPECT_NE(pd[0].find("unknown parameter ~hots"), std::string::npos) << pd[0];
}

TEST(ConfigFiles, BadValuesNameFieldValueAndBound) {
  XmlRpc::XmlRpcValue v = ardusubFile();
  v["attitude_hz"] = 500.0;
  v["depth"]["water_density_kg_m3"] = 1200.0;
  v["mode"] = std::string("torque");
  v["servo_outputs"][3] = 17;
  v["rc_channels"][2] = 2;  // 2 twice: the core's distinctness check
  v["flight_mode"] = std::string("HOVER");
  const auto probs = ardusubProblems(v);
  EXPECT_TRUE(anyContains(probs, "~attitude_hz = 500 is outside [1, 200] Hz")) << joined(probs);
  EXPECT_TRUE(anyContains(probs, "~depth/water_density_kg_m3 = 1200 is outside [990, 1050] kg/m^3"))
      << joined(probs);
  EXPECT_TRUE(anyContains(probs, "~mode")) << joined(probs);
  EXPECT_TRUE(anyContains(probs, "~servo_outputs[3] = 17")) << joined(probs);
  EXPECT_TRUE(anyContains(probs, "rc_channels: 2 is used twice")) << joined(probs);
  EXPECT_TRUE(anyContains(probs, "flight_mode 'HOVER'")) << joined(probs);
  XmlRpc::XmlRpcValue d;
  d["port"] = 0;
  d["mounting_yaw_deg"] = 270.0;
  const auto pd = dvlProblems(d);
  EXPECT_TRUE(anyContains(pd, "~port = 0 is outside [1, 65535]")) << joined(pd);
  EXPECT_TRUE(anyContains(pd, "~mounting_yaw_deg = 270 is outside [-180, 180] deg")) << joined(pd);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
