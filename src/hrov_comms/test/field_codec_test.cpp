#include "hrov_comms/field_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "hrov_comms/frame.h"
#include "test_util.h"

using namespace hrov_comms;
using hrov_comms::test::o2v;
using hrov_comms::test::shippedSchema;
using hrov_comms::test::v2o;

namespace {
const FieldSpec& field(const DirectionSchema& ds, const std::string& g, const std::string& f) {
  const GroupSpec& gs = ds.group(g);
  return gs.fields[gs.fieldIndex(f)];
}
}  // namespace

// Every field of both directions, random values in range: |decoded - value| <= res / 2.
TEST(FieldCodec, RoundTripWithinResolution) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const DirectionSchema* ds : {&o2v(), &v2o()}) {
    for (const auto& g : ds->groups) {
      for (const auto& f : g.fields) {
        for (int i = 0; i < 2000; ++i) {
          const double v = f.lower + (f.upper - f.lower) * u(rng);
          const Quantized q = quantize(f, v);
          EXPECT_FALSE(q.clamped);
          ASSERT_LT(q.code >> f.bits, 1u) << f.name;  // fits its bits
          const double back = dequantize(f, q.code);
          double err = std::fabs(back - v);
          if (f.wrap) err = std::min(err, std::fabs(err - (f.upper - f.lower)));
          ASSERT_LE(err, 0.5 * f.resolution * (1 + 1e-6)) << g.name << "." << f.name << " v=" << v;
        }
        // end points are exact
        EXPECT_DOUBLE_EQ(dequantize(f, quantize(f, f.lower).code), f.lower);
        if (!f.wrap) {
          EXPECT_DOUBLE_EQ(dequantize(f, quantize(f, f.upper).code), f.upper);
        }
      }
    }
  }
}

TEST(FieldCodec, ClampsCountsAndNeverWraps) {
  const FieldSpec& dist = field(v2o(), "obstacle_distance", "value");  // 0..60 m
  Quantized q = quantize(dist, 75.0);
  EXPECT_TRUE(q.clamped);
  EXPECT_DOUBLE_EQ(dequantize(dist, q.code), 60.0);
  q = quantize(dist, -3.0);
  EXPECT_TRUE(q.clamped);
  EXPECT_DOUBLE_EQ(dequantize(dist, q.code), 0.0);
  // Far out of range (would wrap modulo 2^13 in a naive codec) still saturates.
  q = quantize(dist, 1e12);
  EXPECT_DOUBLE_EQ(dequantize(dist, q.code), 60.0);
  q = quantize(dist, 60.004);  // within half a step: ordinary rounding, not a clamp
  EXPECT_FALSE(q.clamped);
  EXPECT_DOUBLE_EQ(dequantize(dist, q.code), 60.0);

  const FieldSpec& roll = field(v2o(), "hrov_state", "roll");  // +-90 deg is no circle
  q = quantize(roll, 100.0);
  EXPECT_TRUE(q.clamped);
  EXPECT_DOUBLE_EQ(dequantize(roll, q.code), 90.0);
  const FieldSpec& lat = field(o2v(), "support_ship_position", "latitude");
  EXPECT_DOUBLE_EQ(quantizeValue(lat, 95.0), 90.0);

  // Counted per field by the encoder.
  FrameEncoder enc(shippedSchema(), Direction::kVehicleToOperator, generateKey());
  Message m(v2o());
  m.setValue("obstacle_distance", 99.0);
  EXPECT_EQ(enc.encode(m).clamped_fields, 1u);
  m.setValue("obstacle_distance", 30.0);
  EXPECT_EQ(enc.encode(m).clamped_fields, 0u);
  m.setValue("obstacle_distance", -1.0);
  enc.encode(m);
  const size_t g = v2o().groupIndex("obstacle_distance");
  EXPECT_EQ(enc.stats().clamped[g][0], 2u);
}

TEST(FieldCodec, NonFiniteRefused) {
  const FieldSpec& yaw = field(v2o(), "hrov_state", "yaw");
  EXPECT_THROW(quantize(yaw, std::nan("")), std::invalid_argument);
  EXPECT_THROW(quantize(yaw, std::numeric_limits<double>::infinity()), std::invalid_argument);
  Message m(v2o());
  EXPECT_THROW(m.set("hrov_state", "depth", std::nan("")), std::invalid_argument);
  EXPECT_THROW(m.setValue("obstacle_distance", -std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  try {
    m.set("hrov_state", "depth", std::nan(""));
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hrov_state.depth"), std::string::npos) << e.what();
  }
}

TEST(FieldCodec, AnglesWrap) {
  const FieldSpec& yaw = field(v2o(), "hrov_state", "yaw");
  EXPECT_NEAR(quantizeValue(yaw, 190.0), -170.0, 1e-9);
  EXPECT_NEAR(quantizeValue(yaw, 180.0), -180.0, 1e-9);  // same heading
  EXPECT_NEAR(quantizeValue(yaw, -540.0), -180.0, 1e-9);
  EXPECT_NEAR(quantizeValue(yaw, 719.9994), -0.001, 1e-9);  // 2 turns - 0.0006 deg
  EXPECT_NEAR(quantizeValue(yaw, 359.0), -1.0, 1e-9);
  EXPECT_NEAR(quantizeValue(yaw, 179.9996), -180.0, 1e-9);  // rounds to 180 == -180
  EXPECT_FALSE(quantize(yaw, 1000.0).clamped);
  const FieldSpec& yr = field(o2v(), "joystick_commands", "yaw_ref");
  EXPECT_NEAR(quantizeValue(yr, -181.5), 178.5, 1e-9);
  const FieldSpec& lon = field(o2v(), "support_ship_position", "longitude");
  EXPECT_NEAR(quantizeValue(lon, 181.0), -179.0, 1e-9);
  // yaw rate is a rate, not an angle: clamped.
  const FieldSpec& r = field(v2o(), "hrov_state", "yaw_rate");
  EXPECT_TRUE(quantize(r, 40.0).clamped);
  EXPECT_DOUBLE_EQ(quantizeValue(r, 40.0), 32.0);
}

TEST(FieldCodec, DequantizeRefusesCodesAboveRange) {
  const FieldSpec& mode = field(o2v(), "operational_mode_flag", "value");  // 1..4, 2 bits
  EXPECT_EQ(mode.bits, 2);
  EXPECT_DOUBLE_EQ(dequantize(mode, 3), 4.0);
  const FieldSpec& d = field(v2o(), "obstacle_distance", "value");  // 6001 codes in 13 bits
  EXPECT_THROW(dequantize(d, 6001), std::out_of_range);
  EXPECT_THROW(dequantize(d, 8191), std::out_of_range);
}

TEST(FieldCodec, MessageApi) {
  Message m(o2v());
  EXPECT_FALSE(m.has("roi_flag"));
  m.setValue("roi_flag", 1);
  EXPECT_TRUE(m.has("roi_flag"));
  EXPECT_DOUBLE_EQ(m.get("roi_flag", "value"), 1.0);
  EXPECT_THROW(m.set("joystick_commands", "no_such", 1), std::invalid_argument);
  EXPECT_THROW(m.set("no_group", "value", 1), std::invalid_argument);
  EXPECT_THROW(m.get("joystick_commands", "yaw_ref"), std::invalid_argument);
  EXPECT_THROW(m.setText("mission_file", std::string("caf\xc3\xa9")), std::invalid_argument);
  EXPECT_THROW(m.setPayload("roi_flag", {1, 2}), std::invalid_argument);
  m.setText("mission_file", "WPT 1 2\n");
  EXPECT_EQ(m.text("mission_file"), "WPT 1 2\n");
  m.clear("roi_flag");
  EXPECT_FALSE(m.has("roi_flag"));
  EXPECT_EQ(m.presentCount(), 1u);
}
