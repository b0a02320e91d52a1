// The shipped configurations of hrov_fsm's nodelets (hrov_bringup/config/fsm.yaml and
// refsel.yaml), read by the nodelets' own reading functions without a master (issue 16), plus
// a typo and values out of their bounds, each refused by name.
#include <gtest/gtest.h>

#include "hrov_common/ros/config_test_util.h"

#include <string>
#include <vector>

#include "hrov_fsm/mode_watch.h"
#include "hrov_fsm/ros/options.h"

namespace {

using hrov::cfgtest::anyContains;
using hrov::cfgtest::joined;

const std::string kFsmYaml = std::string(HROV_BRINGUP_CONFIG_DIR) + "/fsm.yaml";
const std::string kRefSelYaml = std::string(HROV_BRINGUP_CONFIG_DIR) + "/refsel.yaml";

}  // namespace

TEST(ConfigFiles, FsmYamlIsReadWhole) {
  XmlRpc::XmlRpcValue v = hrov::ParamLoader::yamlFileToXmlRpc(kFsmYaml);
  // sim.launch and hrov_ardusub/vehicle.launch set these on top of the file.
  v["initial_mode"] = std::string("ROV-T");
  v["logbook_path"] = std::string("");
  hrov::ParamLoader p(v, "hrov_fsm/FsmNodelet", kFsmYaml + ": ");
  const hrov_fsm::FsmOptions o = hrov_fsm::readFsmOptions(p);
  EXPECT_TRUE(p.problems().empty()) << joined(p.problems());
  EXPECT_EQ(o.initial_mode, hrov_fsm::Mode::kRovT);
  EXPECT_FALSE(o.machine.allow_reconnect);
}

// sim.launch's lockstep parameters: the list is read; an empty name is refused, named.
TEST(ConfigFiles, FsmLockstepAfterIsReadAndChecked) {
  XmlRpc::XmlRpcValue v = hrov::ParamLoader::yamlFileToXmlRpc(kFsmYaml);
  v["lockstep_after"][0] = std::string("tether");
  v["lockstep_after"][1] = std::string("scripted_operator");
  hrov::ParamLoader p(v, "hrov_fsm/FsmNodelet", kFsmYaml + ": ");
  const hrov_fsm::FsmOptions o = hrov_fsm::readFsmOptions(p);
  EXPECT_TRUE(p.problems().empty()) << joined(p.problems());
  EXPECT_EQ(o.lockstep_after, (std::vector<std::string>{"tether", "scripted_operator"}));
  v["lockstep_after"][1] = std::string("");
  hrov::ParamLoader q(v, "hrov_fsm/FsmNodelet", kFsmYaml + ": ");
  hrov_fsm::readFsmOptions(q);
  ASSERT_FALSE(q.problems().empty());
  EXPECT_NE(joined(q.problems()).find("lockstep_after"), std::string::npos) << joined(q.problems());
}

TEST(ConfigFiles, RefSelYamlIsReadWhole) {
  hrov::ParamLoader p(hrov::ParamLoader::yamlFileToXmlRpc(kRefSelYaml), "hrov_fsm/RefSelNodelet",
                      kRefSelYaml + ": ");
  const hrov_fsm::RefSelOptions o = hrov_fsm::readRefSelOptions(p);
  EXPECT_TRUE(p.problems().empty()) << joined(p.problems());
  EXPECT_DOUBLE_EQ(o.limits.max_heave, 1.0);
  EXPECT_DOUBLE_EQ(o.limits.max_future_s, 5.0);
  EXPECT_NO_THROW(hrov_fsm::ModeWatch w(o.mode_heartbeat_timeout_s));
}

TEST(ConfigFiles, TypoKeyIsRefusedByName) {
  XmlRpc::XmlRpcValue v = hrov::ParamLoader::yamlFileToXmlRpc(kFsmYaml);
  v["allow_reconect"] = true;  // for allow_reconnect
  hrov::ParamLoader p(v, "hrov_fsm/FsmNodelet");
  hrov_fsm::readFsmOptions(p);
  ASSERT_EQ(p.problems().size(), 1u) << joined(p.problems());
  EXPECT_TRUE(anyContains(p.problems(), "unknown parameter", "allow_reconect"))
      << joined(p.problems());
  EXPECT_THROW(p.finish(), hrov::ParamError);

  XmlRpc::XmlRpcValue w = hrov::ParamLoader::yamlFileToXmlRpc(kRefSelYaml);
  w["max_surge"] = 1.0;  // for max_surge_m_s
  hrov::ParamLoader q(w, "hrov_fsm/RefSelNodelet");
  hrov_fsm::readRefSelOptions(q);
  ASSERT_EQ(q.problems().size(), 1u) << joined(q.problems());
  EXPECT_TRUE(anyContains(q.problems(), "unknown parameter", "max_surge")) << joined(q.problems());
}

TEST(ConfigFiles, OutOfBoundValuesNameFieldValueAndBound) {
  XmlRpc::XmlRpcValue v = hrov::ParamLoader::yamlFileToXmlRpc(kFsmYaml);
  v["initial_mode"] = std::string("SUBMARINE");
  v["heartbeat_period_s"] = 30.0;
  hrov::ParamLoader p(v, "hrov_fsm/FsmNodelet");
  hrov_fsm::readFsmOptions(p);
  EXPECT_EQ(p.problems().size(), 2u) << joined(p.problems());
  EXPECT_TRUE(anyContains(p.problems(), "initial_mode = 'SUBMARINE'", "AUV-UNT"))
      << joined(p.problems());
  EXPECT_TRUE(anyContains(p.problems(), "heartbeat_period_s = 30", "[0.01, 10] s"))
      << joined(p.problems());

  XmlRpc::XmlRpcValue w = hrov::ParamLoader::yamlFileToXmlRpc(kRefSelYaml);
  w["max_surge_m_s"] = 3.0;       // twice the vehicle's top speed
  w["max_future_stamp_s"] = 0.5;  // below source_timeout_s = 1 s
  hrov::ParamLoader q(w, "hrov_fsm/RefSelNodelet");
  hrov_fsm::readRefSelOptions(q);
  EXPECT_EQ(q.problems().size(), 2u) << joined(q.problems());
  EXPECT_TRUE(anyContains(q.problems(), "max_surge_m_s = 3", "(0, 1.5] m/s"))
      << joined(q.problems());
  EXPECT_TRUE(anyContains(q.problems(), "max_future_stamp_s", "below")) << joined(q.problems());
}

// The ascent rate of a 'surface' answer (issue 19): within the vehicle's top speed and at most
// max_heave_m_s (a heave reference the selection would refuse otherwise).
TEST(ConfigFiles, SurfaceRateIsBoundedByMaxHeave) {
  XmlRpc::XmlRpcValue w = hrov::ParamLoader::yamlFileToXmlRpc(kRefSelYaml);
  w["max_heave_m_s"] = 0.5;
  w["surface_rate_m_s"] = 0.8;
  hrov::ParamLoader q(w, "hrov_fsm/RefSelNodelet");
  hrov_fsm::readRefSelOptions(q);
  ASSERT_EQ(q.problems().size(), 1u) << joined(q.problems());
  EXPECT_TRUE(anyContains(q.problems(), "surface_rate_m_s = 0.8", "max_heave_m_s = 0.5"))
      << joined(q.problems());
  XmlRpc::XmlRpcValue z = hrov::ParamLoader::yamlFileToXmlRpc(kRefSelYaml);
  z["surface_rate_m_s"] = 0.0;
  hrov::ParamLoader r(z, "hrov_fsm/RefSelNodelet");
  hrov_fsm::readRefSelOptions(r);
  ASSERT_EQ(r.problems().size(), 1u) << joined(r.problems());
  EXPECT_TRUE(anyContains(r.problems(), "surface_rate_m_s = 0", "(0, 1.5] m/s"))
      << joined(r.problems());
  // the shipped value
  hrov::ParamLoader s(hrov::ParamLoader::yamlFileToXmlRpc(kRefSelYaml), "hrov_fsm/RefSelNodelet");
  EXPECT_DOUBLE_EQ(hrov_fsm::readRefSelOptions(s).limits.surface_rate, 0.25);
}
