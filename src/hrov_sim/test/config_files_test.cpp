// Every shipped configuration of the simulator's nodelets, read by the nodelets' own reading
// functions (hrov_sim/ros/options.h) without a master (issue 16), plus a typo and a value out
// of its physical bound, each refused by name.
#include <gtest/gtest.h>

#include "hrov_common/ros/config_test_util.h"

#include <string>
#include <vector>

#include "hrov_sim/ros/options.h"

namespace {

using hrov::cfgtest::anyContains;
using hrov::cfgtest::joined;

const std::string kSimYaml = std::string(HROV_BRINGUP_CONFIG_DIR) + "/sim.yaml";
const std::string kPerceptionYaml = std::string(HROV_SONAR_CONFIG_DIR) + "/perception_sim.yaml";

}  // namespace

TEST(ConfigFiles, SimYamlIsReadWhole) {
  hrov::ParamLoader p(hrov::ParamLoader::yamlFileToXmlRpc(kSimYaml), "hrov_sim/SimNodelet",
                      kSimYaml + ": ");
  const hrov_sim::SimOptions o = hrov_sim::readSimOptions(p);
  EXPECT_TRUE(p.problems().empty()) << joined(p.problems());
  // The file's values, not the defaults, arrived (they differ for these two).
  EXPECT_DOUBLE_EQ(o.sim.vehicle.net_weight_n, -0.5);
  EXPECT_EQ(o.give_up_misses, 15);
  EXPECT_EQ(o.steps_per_tick, 5);
  EXPECT_DOUBLE_EQ(o.sim.noise.usbl_processing_latency_s, 0.3);
  EXPECT_EQ(o.frames.map_ned, "map_ned");
}

TEST(ConfigFiles, PerceptionSimYamlIsReadWhole) {
  hrov::ParamLoader p(hrov::ParamLoader::yamlFileToXmlRpc(kPerceptionYaml),
                      "hrov_sim/PerceptionNodelet", kPerceptionYaml + ": ");
  const hrov_sim::PerceptionOptions o = hrov_sim::readPerceptionOptions(p);
  EXPECT_TRUE(p.problems().empty()) << joined(p.problems());
  EXPECT_EQ(o.lockstep_participant, "perception");
  EXPECT_TRUE(o.defer_ping_ack);
  EXPECT_DOUBLE_EQ(o.sonar.mount_tilt_deg, 0.0);  // the file's 0, not the simulator's 7 deg
  EXPECT_DOUBLE_EQ(o.sonar.mount_frd.z(), 0.12);
  EXPECT_TRUE(o.camera_modes.empty());
}

TEST(ConfigFiles, TypoKeyIsRefusedByName) {
  XmlRpc::XmlRpcValue v = hrov::ParamLoader::yamlFileToXmlRpc(kSimYaml);
  v["noise"]["dvl_sigma_ms"] = 0.01;  // for dvl_sigma_m_s
  hrov::ParamLoader p(v, "hrov_sim/SimNodelet", "~");
  hrov_sim::readSimOptions(p);
  ASSERT_EQ(p.problems().size(), 1u) << joined(p.problems());
  EXPECT_TRUE(anyContains(p.problems(), "unknown parameter", "noise/dvl_sigma_ms"))
      << joined(p.problems());
  EXPECT_THROW(p.finish(), hrov::ParamError);

  XmlRpc::XmlRpcValue w = hrov::ParamLoader::yamlFileToXmlRpc(kPerceptionYaml);
  w["participant"] = std::string("perception");  // the old name of lockstep_participant
  hrov::ParamLoader q(w, "hrov_sim/PerceptionNodelet", "~");
  hrov_sim::readPerceptionOptions(q);
  EXPECT_TRUE(anyContains(q.problems(), "unknown parameter", "participant"))
      << joined(q.problems());
}

TEST(ConfigFiles, OutOfBoundValuesNameFieldValueAndBound) {
  XmlRpc::XmlRpcValue v = hrov::ParamLoader::yamlFileToXmlRpc(kSimYaml);
  v["vehicle"]["x_u_kg_s"] = 1.17;  // a positive damping derivative would feed energy in
  v["initial"]["depth_m"] = 150.0;  // beyond the BlueROV2's 100 m rating
  v["control_period_s"] = 0.055;    // not a whole number of 0.01 s physics steps
  hrov::ParamLoader p(v, "hrov_sim/SimNodelet", "~");
  hrov_sim::readSimOptions(p);
  const auto pr = p.problems();
  EXPECT_EQ(pr.size(), 3u) << joined(pr);
  EXPECT_TRUE(anyContains(pr, "vehicle/x_u_kg_s = 1.17", "[-10000, 0] kg/s")) << joined(pr);
  EXPECT_TRUE(anyContains(pr, "initial/depth_m = 150", "[0, 100] m")) << joined(pr);
  EXPECT_TRUE(anyContains(pr, "control_period_s", "whole multiple")) << joined(pr);

  XmlRpc::XmlRpcValue w = hrov::ParamLoader::yamlFileToXmlRpc(kPerceptionYaml);
  w["camera"]["modes"][0] = std::string("ROV");
  hrov::ParamLoader q(w, "hrov_sim/PerceptionNodelet", "~");
  hrov_sim::readPerceptionOptions(q);
  EXPECT_TRUE(anyContains(q.problems(), "camera/modes", "'ROV'")) << joined(q.problems());
}

TEST(ConfigFiles, TickProfilePathAbsoluteOrEmpty) {
  XmlRpc::XmlRpcValue v = hrov::ParamLoader::yamlFileToXmlRpc(kSimYaml);
  v["tick_profile_path"] = std::string("runs/tick_profile.json");  // relative to what?
  hrov::ParamLoader p(v, "hrov_sim/SimNodelet", "~");
  hrov_sim::readSimOptions(p);
  EXPECT_TRUE(anyContains(p.problems(), "tick_profile_path", "'runs/tick_profile.json'"))
      << joined(p.problems());
  v["tick_profile_path"] = std::string("/tmp/tick_profile.json");
  hrov::ParamLoader q(v, "hrov_sim/SimNodelet", "~");
  EXPECT_EQ(hrov_sim::readSimOptions(q).tick_profile_path, "/tmp/tick_profile.json");
  EXPECT_TRUE(q.problems().empty()) << joined(q.problems());
}

// ~startup_settle_s: the shipped 1 s, run_scenario's 0, and out of [0, 60] s refused naming the
// field, its value and the bound.
TEST(ConfigFiles, StartupSettleBounded) {
  XmlRpc::XmlRpcValue v = hrov::ParamLoader::yamlFileToXmlRpc(kSimYaml);
  {
    hrov::ParamLoader p(v, "hrov_sim/SimNodelet", "~");
    EXPECT_EQ(hrov_sim::readSimOptions(p).startup_settle_s, 1.0);
  }
  v["startup_settle_s"] = 0.0;
  {
    hrov::ParamLoader p(v, "hrov_sim/SimNodelet", "~");
    EXPECT_EQ(hrov_sim::readSimOptions(p).startup_settle_s, 0.0);
    EXPECT_TRUE(p.problems().empty()) << joined(p.problems());
  }
  for (double bad : {-0.5, 61.0}) {
    v["startup_settle_s"] = bad;
    hrov::ParamLoader p(v, "hrov_sim/SimNodelet", "~");
    hrov_sim::readSimOptions(p);
    EXPECT_TRUE(anyContains(p.problems(), "startup_settle_s", "[0, 60] s"))
        << bad << ": " << joined(p.problems());
  }
}
