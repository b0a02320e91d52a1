// Every shipped YAML of hrov_tether through the nodelets' own parameter readers (issue 16,
// cartographer's configuration-files test): config/force_observer.yaml is loaded into the
// observer's private namespace by force_observer.launch; config/tether.yaml is the tether
// nodelet's ~config_file (its own validator). No master needed (hrov::ParamLoader on XmlRpc).
#include "hrov_tether/ros/nodelet_options.h"

#include <gtest/gtest.h>

#include "hrov_common/ros/config_test_util.h"

#include <string>
#include <vector>

using namespace hrov_tether;

namespace {

using hrov::cfgtest::joined;

const std::string kDir = HROV_TETHER_CONFIG_DIR;

std::vector<std::string> yamlFiles() { return hrov::cfgtest::yamlFilesIn(kDir); }

// The tether nodelet's parameters as tether.launch sets them.
XmlRpc::XmlRpcValue tetherParams(const std::string& config_file) {
  XmlRpc::XmlRpcValue v;
  v["config_file"] = config_file;
  v["world_file"] = std::string(HROV_SIM_WORLDS_DIR) + "/wreck_site.yaml";
  v["sim_namespace"] = std::string("/sim");
  v["lockstep_participant"] = std::string("tether");
  v["emergency_source"] = std::string("");
  return v;
}

}  // namespace

TEST(ConfigFiles, EveryShippedYamlLoadsThroughItsNodeletsReader) {
  const std::vector<std::string> files = yamlFiles();
  ASSERT_EQ(files.size(), 2u) << "a new YAML in config/: add it to this test";
  for (const std::string& f : files) {
    const std::string path = kDir + "/" + f;
    SCOPED_TRACE(path);
    if (f == "tether.yaml") {
      hrov::ParamLoader p(tetherParams(path), "hrov_tether/TetherNodelet", "~");
      const TetherNodeOptions o = readTetherOptions(p);
      EXPECT_TRUE(p.problems().empty()) << joined(p.problems());
      EXPECT_EQ(o.config.cable.length_m, 100.0);  // Table 5.1, read from the file
      EXPECT_EQ(o.lockstep_participant, "tether");
      EXPECT_EQ(o.estimate_topic, "hrov/tether/force_estimate");
      EXPECT_EQ(o.frames.base_frd, "base_link_frd");
    } else if (f == "force_observer.yaml") {
      hrov::ParamLoader p(hrov::ParamLoader::yamlFileToXmlRpc(path),
                          "hrov_tether/ForceObserverNodelet", path + ": ");
      const ForceObserverOptions o = readForceObserverOptions(p);
      EXPECT_TRUE(p.problems().empty()) << joined(p.problems());
      EXPECT_EQ(o.vehicle.x_uu, -46.27);  // Table 2.2, read from the file
      EXPECT_EQ(o.observer.disturbance_process_noise[0], 20.0);
      EXPECT_EQ(o.lockstep_participant, "");
    } else {
      ADD_FAILURE() << "no reader known for " << f;
    }
  }
}

TEST(ConfigFiles, ShippedWorldGivesTheShipEnd) {
  hrov::ParamLoader p(tetherParams(kDir + "/tether.yaml"), "hrov_tether/TetherNodelet");
  const TetherNodeOptions o = readTetherOptions(p);
  ASSERT_TRUE(p.problems().empty()) << joined(p.problems());
  EXPECT_TRUE(o.ship_ned.allFinite());
  EXPECT_EQ(o.ship_ned.z(), o.config.node.ship_depth_m);
}

TEST(ConfigFiles, ATypoKeyIsRefused) {
  XmlRpc::XmlRpcValue v = tetherParams(kDir + "/tether.yaml");
  v["emergency_sorce"] = std::string("estimated");
  hrov::ParamLoader p(v, "hrov_tether/TetherNodelet");
  readTetherOptions(p);
  const std::string all = joined(p.problems());
  EXPECT_NE(all.find("emergency_sorce"), std::string::npos) << all;
  EXPECT_THROW(p.finish(), hrov::ParamError);

  // The old parameter name is a typo now too.
  XmlRpc::XmlRpcValue w = hrov::ParamLoader::yamlFileToXmlRpc(kDir + "/force_observer.yaml");
  w["participant"] = std::string("force_observer");
  w["vehicle"]["mass_kgg"] = 11.5;
  hrov::ParamLoader q(w, "hrov_tether/ForceObserverNodelet");
  readForceObserverOptions(q);
  const std::string all2 = joined(q.problems());
  EXPECT_NE(all2.find("participant"), std::string::npos) << all2;
  EXPECT_NE(all2.find("mass_kgg"), std::string::npos) << all2;
}

TEST(ConfigFiles, BadValuesAreRefusedNamingTheField) {
  XmlRpc::XmlRpcValue v = tetherParams(kDir + "/tether.yaml");
  v["emergency_source"] = std::string("load_cell");
  hrov::ParamLoader p(v, "hrov_tether/TetherNodelet");
  readTetherOptions(p);
  EXPECT_NE(joined(p.problems()).find("emergency_source"), std::string::npos)
      << joined(p.problems());

  XmlRpc::XmlRpcValue bad_file = tetherParams(kDir + "/no_such_file.yaml");
  hrov::ParamLoader pf(bad_file, "hrov_tether/TetherNodelet");
  readTetherOptions(pf);
  EXPECT_NE(joined(pf.problems()).find("config_file"), std::string::npos) << joined(pf.problems());

  XmlRpc::XmlRpcValue w = hrov::ParamLoader::yamlFileToXmlRpc(kDir + "/force_observer.yaml");
  w["thrusters"]["max_rpm"] = 0.5;
  w["observer"]["velocity_measurement_sigma"][1] = 0.0;
  hrov::ParamLoader q(w, "hrov_tether/ForceObserverNodelet");
  readForceObserverOptions(q);
  const std::string all = joined(q.problems());
  EXPECT_NE(all.find("thrusters/max_rpm = 0.5"), std::string::npos) << all;
  EXPECT_NE(all.find("velocity_measurement_sigma[1]"), std::string::npos) << all;
}

// The cross-field bounds of thruster_residual/* (issue 19 follow-up): each value inside its own
// range, but not against the other field it is bounded by. Each is refused naming the field,
// its value and the bound, and the reader's problems make finish() throw (nothing applied).
TEST(ConfigFiles, ThrusterResidualCrossFieldValuesAreRefused) {
  struct Case {
    const char* key;
    double value;
    const char* expect;
  };
  // Shipped: window_s 20, min_loss 0.3, eval_period_s 0.5, hold_s 2.
  const Case cases[] = {
      {"eval_period_s", 30.0, "eval_period_s = 30.000000 outside (0, window_s] s"},
      {"max_loss", 0.2, "max_loss = 0.200000 outside (min_loss, 3]"},
      {"max_other_loss", 0.4, "max_other_loss = 0.400000 outside [0, min_loss]"},
      {"hold_s", 25.0, "hold_s = 25.000000 outside [0, window_s] s"},
  };
  for (const Case& c : cases) {
    XmlRpc::XmlRpcValue w = hrov::ParamLoader::yamlFileToXmlRpc(kDir + "/force_observer.yaml");
    w["thruster_residual"][c.key] = c.value;
    hrov::ParamLoader q(w, "hrov_tether/ForceObserverNodelet");
    readForceObserverOptions(q);
    const std::string all = joined(q.problems());
    EXPECT_NE(all.find(std::string("~thruster_residual/") + c.expect), std::string::npos)
        << c.key << ": " << all;
    EXPECT_THROW(q.finish(), hrov::ParamError) << c.key;
  }
  // The shipped file itself passes the same check.
  XmlRpc::XmlRpcValue ok = hrov::ParamLoader::yamlFileToXmlRpc(kDir + "/force_observer.yaml");
  hrov::ParamLoader p(ok, "hrov_tether/ForceObserverNodelet");
  readForceObserverOptions(p);
  EXPECT_TRUE(p.problems().empty()) << joined(p.problems());
}
