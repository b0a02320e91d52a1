// Every shipped configuration file of the link loads through the reading functions the nodelets
// use (gateway_params.h), without a master (cartographer's configuration-files test), and a
// typo'd key is refused by name. acoustic.yaml is the base every variant is loaded on top of
// (launch/acoustic.launch), so each variant is checked merged onto it.
#include <gtest/gtest.h>

#include "hrov_common/ros/config_test_util.h"

#include <algorithm>
#include <string>
#include <vector>

#include "gateway_params.h"
#include "hrov_comms/schema.h"

namespace hrov_comms {
namespace {

using hrov::cfgtest::joined;

const std::string kDir = HROV_COMMS_CONFIG_DIR;

std::vector<std::string> yamlFiles(const std::string& dir) {
  return hrov::cfgtest::yamlFilesIn(dir);
}

// `over` on top of `base`, map by map (what rosparam load does with two files).
void merge(XmlRpc::XmlRpcValue& base, XmlRpc::XmlRpcValue& over) {
  if (base.getType() != XmlRpc::XmlRpcValue::TypeStruct ||
      over.getType() != XmlRpc::XmlRpcValue::TypeStruct) {
    base = over;
    return;
  }
  for (auto it = over.begin(); it != over.end(); ++it) {
    if (base.hasMember(it->first) && base[it->first].getType() == XmlRpc::XmlRpcValue::TypeStruct &&
        it->second.getType() == XmlRpc::XmlRpcValue::TypeStruct)
      merge(base[it->first], it->second);
    else
      base[it->first] = it->second;
  }
}

bool isSchema(const std::string& name) { return name.find("schema") != std::string::npos; }

// The shipped parameter files are exactly these, and the schemas these (a new file must be
// added here, so that it is tested).
TEST(ConfigFiles, EveryYamlIsKnown) {
  std::vector<std::string> params, schemas;
  for (const auto& f : yamlFiles(kDir)) (isSchema(f) ? schemas : params).push_back(f);
  EXPECT_EQ(params, (std::vector<std::string>{"acoustic.yaml", "acoustic_blackout.yaml"}));
  EXPECT_EQ(schemas, (std::vector<std::string>{"gateway_schema.yaml", "schema.yaml"}));
}

// Each parameter file, merged onto acoustic.yaml, loads into each of the three gateway nodelets
// (the file part, plus what each launch file sets) with no problem.
TEST(ConfigFiles, EveryGatewayFileLoadsInEveryNodelet) {
  for (const auto& f : yamlFiles(kDir)) {
    if (isSchema(f)) continue;
    XmlRpc::XmlRpcValue base = hrov::ParamLoader::yamlFileToXmlRpc(kDir + "/acoustic.yaml");
    XmlRpc::XmlRpcValue over = hrov::ParamLoader::yamlFileToXmlRpc(kDir + "/" + f);
    merge(base, over);
    {  // AcousticLinkNodelet (launch/acoustic.launch adds modem/seed and key_file)
      XmlRpc::XmlRpcValue v = base;
      v["modem"]["seed"] = 3;
      v["key_file"] = std::string("/tmp/k");
      hrov::ParamLoader p(v, "hrov_comms/AcousticLinkNodelet", f + ": ");
      const GatewayFileOptions o = readGatewayFile(p);
      p.text("lockstep_participant", "acoustic");
      p.allow("at_server_port_bound");
      EXPECT_TRUE(p.problems().empty()) << f << ":\n" << joined(p.problems());
      EXPECT_EQ(o.modem.seed, 3u);
      EXPECT_EQ(o.vehicle.core.schedule.budget_bytes, 1800u);
      EXPECT_EQ(o.topside.core.schedule.budget_bytes, 600u);
      EXPECT_EQ(o.topside.core.image_kind, 0);
      EXPECT_EQ(o.vehicle.sonar_topic, "hrov/sonar/display") << "relative topic names";
      if (f == "acoustic_blackout.yaml") {
        ASSERT_EQ(o.modem.blackouts.size(), 1u);
        EXPECT_EQ(o.modem.blackouts[0], std::make_pair(30.0, 40.0));
      }
    }
    for (const std::string side :
         {"vehicle", "topside"}) {  // vehicle_master / topside_master.launch
      XmlRpc::XmlRpcValue v = base;
      v["create_key_if_missing"] = false;
      v["modem_host"] = std::string("127.0.0.1");
      v["modem_port"] = 4002;
      v["post_position"] = true;
      if (side == "vehicle")
        v["lockstep_participant"] = std::string("acoustic");
      else
        v["ship_topic"] = std::string("topside/ship/position");
      hrov::ParamLoader p(v, "hrov_comms/" + side + "GatewayNodelet", f + ": ");
      readGatewayFile(p);
      const TcpGatewayOptions t = readTcpGatewayOptions(p, side);
      p.text("lockstep_participant", "");
      EXPECT_TRUE(p.problems().empty()) << f << " (" << side << "):\n" << joined(p.problems());
      EXPECT_EQ(t.modem_port, 4002);
    }
  }
}

TEST(ConfigFiles, SchemasLoad) {
  for (const auto& f : yamlFiles(kDir))
    if (isSchema(f)) {
      EXPECT_NO_THROW(Schema::loadFile(kDir + "/" + f)) << f;
    }
}

TEST(ConfigFiles, WiredLinkFileLoads) {
  const std::string path = std::string(HROV_BRINGUP_CONFIG_DIR) + "/wired_link.yaml";
  hrov::ParamLoader p(hrov::ParamLoader::yamlFileToXmlRpc(path), "hrov_comms/WiredLinkNodelet",
                      path + ": ");
  const std::vector<std::string> types{"hrov_msgs/ModeRequest",
                                       "hrov_msgs/Waypoint",
                                       "hrov_msgs/Mission",
                                       "std_msgs/String",
                                       "hrov_msgs/References",
                                       "hrov_msgs/AlertResponse",
                                       "std_msgs/Bool",
                                       "hrov_msgs/ImageRequest",
                                       "hrov_msgs/NavState",
                                       "hrov_msgs/OperationalMode",
                                       "hrov_msgs/ModeConfirmation",
                                       "hrov_msgs/Alert",
                                       "hrov_msgs/LogEntry",
                                       "hrov_msgs/TaskStatus",
                                       "hrov_msgs/SelectionStatus",
                                       "nav_msgs/Path",
                                       "std_msgs/Float64",
                                       "hrov_msgs/AutopilotStatus"};
  const WiredLinkOptions o = readWiredLinkOptions(p, types);
  EXPECT_TRUE(p.problems().empty()) << joined(p.problems());
  EXPECT_GE(o.pairs.size(), 20u);
  int throttled = 0, latched = 0;
  for (const auto& pr : o.pairs) {
    throttled += pr.throttle_s > 0;
    latched += pr.latched;
  }
  EXPECT_EQ(throttled, 3);
  EXPECT_EQ(latched, 6);  // mode, alerts, refs status, confirmations, path, vertical report
}

// A typo is an error naming the key, not a silent default.
TEST(ConfigFiles, TypoKeyIsRefused) {
  XmlRpc::XmlRpcValue v = hrov::ParamLoader::yamlFileToXmlRpc(kDir + "/acoustic.yaml");
  v["vehicle"]["budget_byte"] = 1800;
  v["modem"]["packet_los"] = 0.1;
  hrov::ParamLoader p(v, "hrov_comms/AcousticLinkNodelet");
  readGatewayFile(p);
  const std::string all = joined(p.problems());
  EXPECT_NE(all.find("vehicle/budget_byte"), std::string::npos) << all;
  EXPECT_NE(all.find("modem/packet_los"), std::string::npos) << all;
  EXPECT_THROW(p.finish(), hrov::ParamError);
}

// A bad value names the field, the value and the bound; nothing half applied (finish throws).
TEST(ConfigFiles, BadValuesNameFieldValueAndBound) {
  XmlRpc::XmlRpcValue v = hrov::ParamLoader::yamlFileToXmlRpc(kDir + "/acoustic.yaml");
  v["vehicle"]["budget_bytes"] = 10;
  v["modem"]["packet_loss"] = 1.5;
  v["topside"]["image"] = std::string("thermal");
  v["modem"]["blackouts_s"][0][0] = 40.0;
  v["modem"]["blackouts_s"][0][1] = 30.0;
  hrov::ParamLoader p(v, "hrov_comms/AcousticLinkNodelet");
  readGatewayFile(p);
  const std::string all = joined(p.problems());
  EXPECT_NE(all.find("vehicle/budget_bytes"), std::string::npos) << all;
  EXPECT_NE(all.find("10"), std::string::npos) << all;
  EXPECT_NE(all.find("64"), std::string::npos) << all;
  EXPECT_NE(all.find("modem/packet_loss"), std::string::npos) << all;
  EXPECT_NE(all.find("topside/image"), std::string::npos) << all;
  EXPECT_NE(all.find("blackouts_s[0]"), std::string::npos) << all;
  EXPECT_THROW(p.finish(), hrov::ParamError);
}

TEST(ConfigFiles, WiredLinkBadThrottleRefused) {
  XmlRpc::XmlRpcValue v;
  v["uplink"][0][0] = std::string("/hrov/nav/state");
  v["uplink"][0][1] = std::string("/topside/nav/state");
  v["uplink"][0][2] = std::string("hrov_msgs/NavState");
  v["throttle_s"][0][0] = std::string("/topside/nav/stat");
  v["throttle_s"][0][1] = 0.5;
  v["throtle_s"] = 1;
  hrov::ParamLoader p(v, "hrov_comms/WiredLinkNodelet");
  readWiredLinkOptions(p, {"hrov_msgs/NavState"});
  const std::string all = joined(p.problems());
  EXPECT_NE(all.find("'/topside/nav/stat' is not a relayed destination topic"), std::string::npos)
      << all;
  EXPECT_NE(all.find("throtle_s"), std::string::npos) << all;
}

}  // namespace
}  // namespace hrov_comms
