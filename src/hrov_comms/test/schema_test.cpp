#include "hrov_comms/schema.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "test_util.h"

using namespace hrov_comms;
using hrov_comms::test::shippedSchema;

namespace {
std::string shippedText() {
  std::ifstream f(HROV_COMMS_SCHEMA_FILE);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

void expectRefused(const std::string& yaml, const std::string& must_mention) {
  try {
    Schema::fromYaml(yaml, "test");
    ADD_FAILURE() << "accepted a schema that should mention " << must_mention;
  } catch (const SchemaError& e) {
    EXPECT_NE(std::string(e.what()).find(must_mention), std::string::npos) << e.what();
  }
}
}  // namespace

// Tables A.2 / A.3 "Bits Per Message", summed per group.
TEST(Schema, GroupBitsMatchTables) {
  const std::map<std::string, int> o2v = {{"support_ship_position", 51},
                                          {"joystick_commands", 78},
                                          {"waypoint_target", 50},
                                          {"debt_compression_ratio", 7},
                                          {"roi_flag", 1},
                                          {"roi_shift", 7},
                                          {"roi_coordinates", 38},
                                          {"operational_mode_flag", 2},
                                          {"sonar_or_camera_flag", 1},
                                          {"obstacle_avoidance_flag", 1},
                                          {"obstacle_emergency_response", 1}};
  const std::map<std::string, int> v2o = {{"hrov_state", 174},
                                          {"emergency_request", 1},
                                          {"obstacle_distance", 13},
                                          {"obstacle_proximity_alert", 1},
                                          {"mode_transition_confirmation", 1},
                                          {"task_flag", 1}};
  for (const auto& [g, bits] : o2v)
    EXPECT_EQ(shippedSchema().direction(Direction::kOperatorToVehicle).group(g).fixedBits(), bits)
        << g;
  for (const auto& [g, bits] : v2o)
    EXPECT_EQ(shippedSchema().direction(Direction::kVehicleToOperator).group(g).fixedBits(), bits)
        << g;
}

TEST(Schema, FieldBitsMatchTables) {
  const auto& v = shippedSchema().direction(Direction::kVehicleToOperator).group("hrov_state");
  const std::vector<std::pair<std::string, int>> expect = {
      {"northing", 25}, {"easting", 25},  {"surge", 10},   {"sway", 10},
      {"heave", 10},    {"yaw_rate", 13}, {"roll", 15},    {"pitch", 15},
      {"yaw", 19},      {"depth", 16},    {"altitude", 16}};
  ASSERT_EQ(v.fields.size(), expect.size());
  for (size_t i = 0; i < expect.size(); ++i) {  // order of Table A.3 rows
    EXPECT_EQ(v.fields[i].name, expect[i].first);
    EXPECT_EQ(v.fields[i].bits, expect[i].second) << expect[i].first;
  }
  const auto& j =
      shippedSchema().direction(Direction::kOperatorToVehicle).group("joystick_commands");
  const std::vector<std::pair<std::string, int>> ej = {{"surge_ref", 10}, {"sway_ref", 10},
                                                       {"heave_ref", 10}, {"yaw_rate_ref", 13},
                                                       {"yaw_ref", 19},   {"depth_ref", 16}};
  ASSERT_EQ(j.fields.size(), ej.size());
  for (size_t i = 0; i < ej.size(); ++i) {
    EXPECT_EQ(j.fields[i].name, ej[i].first);
    EXPECT_EQ(j.fields[i].bits, ej[i].second);
  }
  const auto& ss =
      shippedSchema().direction(Direction::kOperatorToVehicle).group("support_ship_position");
  EXPECT_EQ(ss.fields[0].bits, 25);
  EXPECT_EQ(ss.fields[1].bits, 26);
  const auto& roi =
      shippedSchema().direction(Direction::kOperatorToVehicle).group("roi_coordinates");
  EXPECT_EQ(roi.fields[0].name, "x0");
  EXPECT_EQ(roi.fields[3].name, "y1");
}

TEST(Schema, GroupOrderIsTableA1) {
  const std::vector<std::string> o2v = {"support_ship_position",
                                        "joystick_commands",
                                        "waypoint_target",
                                        "debt_compression_ratio",
                                        "roi_flag",
                                        "roi_shift",
                                        "roi_coordinates",
                                        "operational_mode_flag",
                                        "sonar_or_camera_flag",
                                        "obstacle_avoidance_flag",
                                        "obstacle_emergency_response",
                                        "mission_file"};
  const std::vector<std::string> v2o = {"hrov_state",
                                        "emergency_request",
                                        "obstacle_distance",
                                        "obstacle_proximity_alert",
                                        "mode_transition_confirmation",
                                        "task_flag",
                                        "image"};
  const auto& a = shippedSchema().direction(Direction::kOperatorToVehicle).groups;
  const auto& b = shippedSchema().direction(Direction::kVehicleToOperator).groups;
  ASSERT_EQ(a.size(), o2v.size());
  ASSERT_EQ(b.size(), v2o.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].name, o2v[i]);
  for (size_t i = 0; i < b.size(); ++i) EXPECT_EQ(b[i].name, v2o[i]);
  EXPECT_TRUE(a.back().has_payload);
  EXPECT_TRUE(a.back().payload.ascii);
  EXPECT_TRUE(b.back().has_payload);
  EXPECT_TRUE(b.back().payload.codebook);
}

TEST(Schema, WrapOnlyOnFullCircles) {
  const auto& o = shippedSchema().direction(Direction::kOperatorToVehicle);
  const auto& v = shippedSchema().direction(Direction::kVehicleToOperator);
  EXPECT_TRUE(o.group("joystick_commands").fields[4].wrap);       // yaw_ref
  EXPECT_TRUE(o.group("support_ship_position").fields[1].wrap);   // longitude
  EXPECT_FALSE(o.group("support_ship_position").fields[0].wrap);  // latitude
  EXPECT_TRUE(v.group("hrov_state").fields[8].wrap);              // yaw
  EXPECT_FALSE(v.group("hrov_state").fields[6].wrap);             // roll
}

TEST(Schema, HashIgnoresFormattingButNotContent) {
  const std::string t = shippedText();
  const Schema a = Schema::fromYaml(t);
  const Schema b = Schema::fromYaml("# another comment\n" + t);
  EXPECT_EQ(a.hash(), b.hash());
  EXPECT_EQ(a.hash(), shippedSchema().hash());
  const Schema c =
      Schema::fromYaml(replaced(t, "resolution: 0.01}    # deg/s", "resolution: 0.02}"));
  EXPECT_NE(a.hash(), c.hash());
}

TEST(Schema, MalformedSchemasAreRefusedNamingTheKey) {
  const std::string t = shippedText();
  expectRefused(replaced(t, "resolution: 0.00001}", "resolutoin: 0.00001}"), "resolutoin");
  expectRefused(replaced(t, "{name: latitude,  lower: -90,", "{name: latitude,"), "lower");
  expectRefused(replaced(t, "resolution: 0.001}  # m/s", "resolution: 0}  # m/s"), "resolution");
  expectRefused(replaced(t, "upper: 60, resolution: 0.01", "upper: -60, resolution: 0.01"),
                "upper");
  expectRefused(replaced(t, "upper: 60, resolution: 0.01", "upper: 60, resolution: 0.007"),
                "resolution");
  expectRefused(replaced(t, "upper: 60, resolution: 0.01", "upper: 60, resolution: abc"),
                "resolution");
  expectRefused(replaced(t, "group: roi_shift", "group: roi_flag"), "duplicate group 'roi_flag'");
  expectRefused(replaced(t, "vehicle_to_operator:", "vehicle_to_operatr:"), "vehicle_to_operatr");
  expectRefused(replaced(t, "unit: bits", "unit: nibbles"), "unit");
  expectRefused(replaced(t, "length_bits: 16", "length_bits: 40"), "length_bits");
  expectRefused(replaced(t, "group: task_flag", "group: Task-Flag"), "snake_case");
  expectRefused("schema_version: 1\noperator_to_vehicle: []\n", "operator_to_vehicle");
  expectRefused("[1, 2", "YAML");
  EXPECT_THROW(Schema::loadFile("/nonexistent/schema.yaml"), SchemaError);
}

TEST(Schema, DefaultPathFindsShippedFile) {
  EXPECT_NO_THROW(Schema::loadFile(defaultSchemaPath()));
}
