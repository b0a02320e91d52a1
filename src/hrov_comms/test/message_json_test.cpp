#include "hrov_comms/message_json.h"

#include <gtest/gtest.h>

#include "hrov_comms/frame.h"
#include "test_util.h"

using namespace hrov_comms;
using hrov_comms::test::o2v;
using hrov_comms::test::v2o;

namespace {
std::string errorOf(const DirectionSchema& ds, const std::string& json) {
  try {
    messageFromJson(ds, json);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(MessageJson, ParsesAllShapes) {
  const Message m = messageFromJson(
      o2v(), R"({"joystick_commands": {"surge_ref": 0.1234, "sway_ref": 0, "heave_ref": -0.5,
                 "yaw_rate_ref": 1e1, "yaw_ref": 270, "depth_ref": 5},
                 "roi_flag": {"value": true},
                 "mission_file": {"text": "LINE \"a\"\n\u0041"}})");
  EXPECT_DOUBLE_EQ(m.get("joystick_commands", "yaw_rate_ref"), 10.0);
  EXPECT_DOUBLE_EQ(m.get("roi_flag", "value"), 1.0);
  EXPECT_EQ(m.text("mission_file"), "LINE \"a\"\nA");
  const Message im = messageFromJson(v2o(), R"({"image": {"kind": 1, "hex": "a5f0", "bits": 13}})");
  EXPECT_EQ(im.group(6).data_bits, 13u);
  EXPECT_EQ(im.group(6).data, (std::vector<uint8_t>{0xa5, 0xf0}));
}

TEST(MessageJson, PrintsQuantisedValuesAndRoundTrips) {
  Message m(v2o());
  m.setValue("obstacle_distance", 12.3456);
  m.set("image", "kind", 0).setPayload("image", {0xde, 0xad, 0xbe}, 20);
  FrameEncoder enc(test::shippedSchema(), Direction::kVehicleToOperator, generateKey());
  const std::string compact = messageToJson(m, false);
  EXPECT_EQ(compact,
            R"({"obstacle_distance":{"value":12.35},"image":{"kind":0,"bits":20,"hex":"deadb0"}})");
  const Message back = messageFromJson(v2o(), messageToJson(m));
  EXPECT_EQ(messageToJson(back, false), compact);
}

TEST(MessageJson, ErrorsNameThePath) {
  EXPECT_NE(errorOf(v2o(), R"({"hrov_stat": {}})").find("hrov_stat"), std::string::npos);
  EXPECT_NE(errorOf(v2o(), R"({"obstacle_distance": {"valu": 1}})").find("obstacle_distance.valu"),
            std::string::npos);
  EXPECT_NE(errorOf(v2o(), R"({"hrov_state": {"yaw": 1}})").find("hrov_state.northing"),
            std::string::npos);
  EXPECT_NE(errorOf(v2o(), R"({"obstacle_distance": {"value": "nan"}})").find("NaN"),
            std::string::npos);
  EXPECT_NE(errorOf(v2o(), R"({"obstacle_distance": {"value": 1})").find("JSON"),
            std::string::npos);
  EXPECT_NE(
      errorOf(v2o(), R"({"task_flag": {"value": 1}, "task_flag": {"value": 0}})").find("duplicate"),
      std::string::npos);
  EXPECT_NE(errorOf(o2v(), R"({"mission_file": {"text": "\u00e9"}})").find("ASCII"),
            std::string::npos);
  EXPECT_NE(errorOf(v2o(), R"({"image": {"kind": 0, "hex": "abc"}})").find("image.hex"),
            std::string::npos);
  EXPECT_NE(errorOf(v2o(), R"([1, 2])").find("top level"), std::string::npos);
}

TEST(MessageJson, ReportHasTableBits) {
  const std::string r = reportJson(test::shippedSchema());
  EXPECT_NE(r.find("\"hrov_state\": 174"), std::string::npos);
  EXPECT_NE(r.find("\"joystick_commands\": 78"), std::string::npos);
  EXPECT_NE(r.find("\"obstacle_distance\": 13"), std::string::npos);
  EXPECT_NE(r.find("\"yaw\": 19"), std::string::npos);
}
