// The shipped configuration of hrov_nav/NavNodelet (hrov_bringup/config/nav.yaml), read by the
// nodelet's own reading function without a master (issue 16), plus what the launch files add
// on top, a typo and values out of their bounds, each refused by name.
#include <gtest/gtest.h>

#include "hrov_common/ros/config_test_util.h"

#include <string>
#include <vector>

#include "hrov_nav/ros/options.h"

namespace {

using hrov::cfgtest::anyContains;
using hrov::cfgtest::joined;

const std::string kNavYaml = std::string(HROV_BRINGUP_CONFIG_DIR) + "/nav.yaml";

}  // namespace

TEST(ConfigFiles, NavYamlIsReadWhole) {
  hrov::ParamLoader p(hrov::ParamLoader::yamlFileToXmlRpc(kNavYaml), "hrov_nav/NavNodelet",
                      kNavYaml + ": ");
  const hrov_nav::NavOptions o = hrov_nav::readNavOptions(p);
  EXPECT_TRUE(p.problems().empty()) << joined(p.problems());
  EXPECT_DOUBLE_EQ(o.filter.depth_check_bound_m, 0.3);
  EXPECT_DOUBLE_EQ(o.filter.heading_check_window_s, 10.0);
  EXPECT_FALSE(o.have_initial);
  EXPECT_NO_THROW(hrov_nav::NavFilter f(o.filter));  // and the core accepts it
}

TEST(ConfigFiles, WhatTheLaunchFilesAddIsKnown) {
  // sim.launch and hrov_ardusub/vehicle.launch set these on top of nav.yaml.
  XmlRpc::XmlRpcValue v = hrov::ParamLoader::yamlFileToXmlRpc(kNavYaml);
  v["use_ground_truth"] = false;
  v["initial"]["north_m"] = 10.0;
  v["initial"]["east_m"] = -5;  // an integer, as roslaunch passes "-5"
  v["depth_check"]["substitute"] = false;
  v["heading_check"]["substitute"] = false;
  hrov::ParamLoader p(v, "hrov_nav/NavNodelet");
  const hrov_nav::NavOptions o = hrov_nav::readNavOptions(p);
  EXPECT_TRUE(p.problems().empty()) << joined(p.problems());
  EXPECT_TRUE(o.have_initial);
  EXPECT_DOUBLE_EQ(o.initial_east_m, -5.0);
  EXPECT_FALSE(o.filter.depth_substitute);
}

TEST(ConfigFiles, TypoKeyIsRefusedByName) {
  XmlRpc::XmlRpcValue v = hrov::ParamLoader::yamlFileToXmlRpc(kNavYaml);
  v["heading_check"]["bound_deg"] = 3.0;  // for bound_rad
  hrov::ParamLoader p(v, "hrov_nav/NavNodelet");
  hrov_nav::readNavOptions(p);
  ASSERT_EQ(p.problems().size(), 1u) << joined(p.problems());
  EXPECT_TRUE(anyContains(p.problems(), "unknown parameter", "heading_check/bound_deg"))
      << joined(p.problems());
  EXPECT_THROW(p.finish(), hrov::ParamError);
}

TEST(ConfigFiles, OutOfBoundValuesNameFieldValueAndBound) {
  XmlRpc::XmlRpcValue v = hrov::ParamLoader::yamlFileToXmlRpc(kNavYaml);
  v["dvl_sigma_m_s"] = 0.0;          // a zero process noise: the filter would never move
  v["initial"]["north_m"] = 6000.0;  // outside the operating area
  hrov::ParamLoader p(v, "hrov_nav/NavNodelet");
  hrov_nav::readNavOptions(p);
  const auto pr = p.problems();
  EXPECT_TRUE(anyContains(pr, "dvl_sigma_m_s = 0", "(0, 1.5] m/s")) << joined(pr);
  EXPECT_TRUE(anyContains(pr, "initial/north_m = 6000", "[-5000, 5000] m")) << joined(pr);
  EXPECT_TRUE(anyContains(pr, "initial/east_m", "go together")) << joined(pr);
  EXPECT_EQ(pr.size(), 3u) << joined(pr);
}
