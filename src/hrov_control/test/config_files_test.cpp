// The shipped configuration of hrov_control/ControlNodelet (hrov_bringup/config/control.yaml),
// read by the nodelet's own reading function without a master (issue 16), plus a typo and
// values out of their bounds, each refused by name.
#include <gtest/gtest.h>

#include "hrov_common/ros/config_test_util.h"

#include <string>
#include <vector>

#include "hrov_control/allocation.h"
#include "hrov_control/ros/options.h"

namespace {

using hrov::cfgtest::anyContains;
using hrov::cfgtest::joined;

const std::string kControlYaml = std::string(HROV_BRINGUP_CONFIG_DIR) + "/control.yaml";

}  // namespace

TEST(ConfigFiles, ControlYamlIsReadWhole) {
  hrov::ParamLoader p(hrov::ParamLoader::yamlFileToXmlRpc(kControlYaml),
                      "hrov_control/ControlNodelet", kControlYaml + ": ");
  const hrov_control::ControlOptions o = hrov_control::readControlOptions(p);
  EXPECT_TRUE(p.problems().empty()) << joined(p.problems());
  EXPECT_DOUBLE_EQ(o.inner.depth.kd, 40.0);
  EXPECT_DOUBLE_EQ(o.inner.yaw.out_min, -8.0);
  EXPECT_DOUBLE_EQ(o.outer.lookahead_m, 4.0);
  EXPECT_DOUBLE_EQ(o.monitor.abs_bound_rpm, 400.0);
  EXPECT_DOUBLE_EQ(o.limits.max_speed, 1.0);
  // and the core accepts it
  EXPECT_NO_THROW(hrov_control::InnerLoops l(o.inner));
  EXPECT_NO_THROW(hrov_control::OuterLoop l(o.outer));
  EXPECT_NO_THROW(hrov_control::ThrustAllocator a(o.layout));
  EXPECT_NO_THROW(hrov_control::ThrusterMonitor m(o.layout.thrusters.size(), o.monitor));
}

TEST(ConfigFiles, TypoKeyIsRefusedByName) {
  XmlRpc::XmlRpcValue v = hrov::ParamLoader::yamlFileToXmlRpc(kControlYaml);
  v["inner"]["yaw"]["kpp"] = 2.0;  // for kp
  hrov::ParamLoader p(v, "hrov_control/ControlNodelet");
  hrov_control::readControlOptions(p);
  ASSERT_EQ(p.problems().size(), 1u) << joined(p.problems());
  EXPECT_TRUE(anyContains(p.problems(), "unknown parameter", "inner/yaw/kpp"))
      << joined(p.problems());
  EXPECT_THROW(p.finish(), hrov::ParamError);
}

TEST(ConfigFiles, OutOfBoundValuesNameFieldValueAndBound) {
  XmlRpc::XmlRpcValue v = hrov::ParamLoader::yamlFileToXmlRpc(kControlYaml);
  v["mission"]["max_speed_m_s"] = 2.0;           // beyond the BlueROV2 Heavy's 1.5 m/s
  v["inner"]["surge"]["ki"] = -6.0;              // a negative integral gain
  v["outer"]["lookahead_m"] = std::string("4");  // a string, not a number
  hrov::ParamLoader p(v, "hrov_control/ControlNodelet");
  hrov_control::readControlOptions(p);
  const auto pr = p.problems();
  EXPECT_EQ(pr.size(), 3u) << joined(pr);
  EXPECT_TRUE(anyContains(pr, "mission/max_speed_m_s = 2", "(0, 1.5] m/s")) << joined(pr);
  EXPECT_TRUE(anyContains(pr, "inner/surge/ki = -6", "[0, 10000]")) << joined(pr);
  EXPECT_TRUE(anyContains(pr, "outer/lookahead_m", "expected a number")) << joined(pr);
}
