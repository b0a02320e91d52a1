#include "hrov_avoidance/params.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

using namespace hrov_avoidance;

namespace {
const std::string kSrc = HROV_AVOIDANCE_SOURCE_DIR;

void expectThrowMentioning(const std::string& yaml, const std::string& word) {
  try {
    paramsFromYamlString(yaml);
    ADD_FAILURE() << "no exception for: " << yaml;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos)
        << "message '" << e.what() << "' does not mention " << word;
  }
}
}  // namespace

TEST(Params, DefaultsAreValid) { EXPECT_NO_THROW(AvoidanceParams().validate()); }

TEST(Params, DefaultsEqualThesisTables) {
  // test/data holds thesis_tables.yaml section_6_3_avoidance verbatim.
  const AvoidanceParams t =
      paramsFromYamlFile(kSrc + "/test/data/thesis_section_6_3_avoidance.yaml");
  const AvoidanceParams d;
  EXPECT_EQ(t.sections, d.sections);
  EXPECT_EQ(t.bk_decision_range_m, d.bk_decision_range_m);
  EXPECT_EQ(t.reactive_range_m, d.reactive_range_m);
  EXPECT_EQ(t.emergency_range_m, d.emergency_range_m);
  EXPECT_EQ(t.proximity_alert_range_m, d.proximity_alert_range_m);
  EXPECT_EQ(t.bk_yaw_rate_deg_s, d.bk_yaw_rate_deg_s);
  EXPECT_EQ(t.bk_unbounded_yaw_rate_deg_s, d.bk_unbounded_yaw_rate_deg_s);
  EXPECT_EQ(t.reactive_gain, d.reactive_gain);
  EXPECT_EQ(t.reactive_saturation_deg_s, d.reactive_saturation_deg_s);
  EXPECT_EQ(t.reactive_unbounded_yaw_rate_deg_s, d.reactive_unbounded_yaw_rate_deg_s);
  EXPECT_EQ(t.gradual_near_yaw_rate_deg_s, d.gradual_near_yaw_rate_deg_s);
  EXPECT_EQ(t.gradual_far_yaw_rate_deg_s, d.gradual_far_yaw_rate_deg_s);
  EXPECT_EQ(t.avoidance_surge_m_s, d.avoidance_surge_m_s);
  // And the literal thesis values, in case both drifted together.
  EXPECT_EQ(d.sections, 9);
  EXPECT_EQ(d.bk_decision_range_m, 40);
  EXPECT_EQ(d.reactive_range_m, 20);
  EXPECT_EQ(d.emergency_range_m, 10);
  EXPECT_EQ(d.reactive_gain, 120);
  EXPECT_EQ(d.reactive_saturation_deg_s, 20);
  EXPECT_EQ(d.avoidance_surge_m_s, 0.3);
  EXPECT_EQ(d.fov_deg, 60);
}

TEST(Params, ShippedConfigLoadsAndEqualsDefaults) {
  const AvoidanceParams c = paramsFromYamlFile(kSrc + "/config/avoidance.yaml");
  const AvoidanceParams d;
  EXPECT_EQ(c.fov_deg, d.fov_deg);
  EXPECT_EQ(c.bk_yaw_rate_deg_s, d.bk_yaw_rate_deg_s);
  EXPECT_EQ(c.bk_membership_decimals, d.bk_membership_decimals);
  EXPECT_EQ(c.gradual_hold_s_per_m, d.gradual_hold_s_per_m);
  EXPECT_EQ(c.safety_range_m, d.safety_range_m);
  EXPECT_EQ(c.veto_range_m, d.veto_range_m);
  EXPECT_EQ(c.outside_fov_direct, d.outside_fov_direct);
  EXPECT_EQ(c.emergency_rearm.margin_m, d.emergency_rearm.margin_m);
  EXPECT_EQ(c.emergency_rearm.hold_s, d.emergency_rearm.hold_s);
  EXPECT_EQ(c.proximity_rearm.min_interval_s, d.proximity_rearm.min_interval_s);
  EXPECT_EQ(c.proximity_rearm.rearm_when_fov_empty, d.proximity_rearm.rearm_when_fov_empty);
}

TEST(Params, OverridesAndNestedRules) {
  const AvoidanceParams p = paramsFromYamlString(
      "reactive_gain: 100\nemergency_rearm: {hold_s: 2.5, rearm_when_fov_empty: true}\n");
  EXPECT_EQ(p.reactive_gain, 100);
  EXPECT_EQ(p.emergency_rearm.hold_s, 2.5);
  EXPECT_TRUE(p.emergency_rearm.rearm_when_fov_empty);
  EXPECT_EQ(p.emergency_rearm.margin_m, 2.0);  // untouched default
  EXPECT_EQ(paramsFromYamlString("").sections, 9);
}

TEST(Params, ValidationMessagesNameTheKey) {
  expectThrowMentioning("reactive_gain: -1", "reactive_gain");
  expectThrowMentioning("sections: 8\nbk_yaw_rate_deg_s: [1,2,3,4,5,6,7,8]", "sections");
  expectThrowMentioning("bk_yaw_rate_deg_s: [1, 2]", "bk_yaw_rate_deg_s");
  expectThrowMentioning("emergency_range_m: 30", "emergency_range_m");
  expectThrowMentioning("reactive_range_m: 50", "reactive_range_m");
  expectThrowMentioning("safety_range_m: 30", "safety_range_m");
  expectThrowMentioning("reactive_gian: 120", "reactive_gian");  // typo -> unknown key
  expectThrowMentioning("reactive_gain: abc", "reactive_gain");
  expectThrowMentioning("sections: 9.5", "sections");
  expectThrowMentioning("emergency_rearm: {hold_s: -1}", "emergency_rearm.hold_s");
  expectThrowMentioning("proximity_rearm: {foo: 1}", "proximity_rearm.foo");
  expectThrowMentioning("outside_fov_direct: maybe", "outside_fov_direct");
  expectThrowMentioning("bk_membership_decimals: 20", "bk_membership_decimals");
  expectThrowMentioning("fov_deg: [1, 2", "YAML");
  expectThrowMentioning("- 1\n- 2\n", "map");
  EXPECT_THROW(paramsFromYamlFile("/nonexistent/avoidance.yaml"), std::invalid_argument);
}
