// The acoustic gateway's joystick_valid mask (Table A.2 extension) <-> References flags: every
// flag is stored as exactly 0 or 1, so that C++ readers comparing with `true` agree with the
// mask (a flag stored as 2, 4 or 8 compares unequal to true), and the mask round-trips.
#include <gtest/gtest.h>

#include "hrov_comms/crypto.h"
#include "hrov_comms/field_codec.h"
#include "hrov_comms/frame.h"
#include "hrov_comms/gateway.h"

namespace hrov_comms {

TEST(GatewayFlags, EveryMaskGivesZeroOrOneFlagsAndRoundTrips) {
  for (int mask = 0; mask < 64; ++mask) {
    RefsData r;
    setJoystickValid(mask, r);
    const uint8_t flags[6] = {r.surge_valid,    r.sway_valid, r.heave_valid,
                              r.yaw_rate_valid, r.yaw_valid,  r.depth_valid};
    for (int bit = 0; bit < 6; ++bit) {
      const bool set = (mask >> bit) & 1;
      EXPECT_EQ(flags[bit], set ? 1 : 0) << "mask " << mask << " bit " << bit;
      EXPECT_EQ(flags[bit] == true, set) << "mask " << mask << " bit " << bit;
    }
    EXPECT_EQ(joystickValidMask(r), mask);
  }
}

TEST(GatewayFlags, BitsAboveTheSixAreIgnored) {
  RefsData r;
  setJoystickValid(0x40 | 0x02, r);
  EXPECT_EQ(joystickValidMask(r), 0x02);
}

// Co-control over the link (issue 21): the mode request of a frame with its DOF mask. A mask
// that is not a state of the mode machine is refused at the edge with the reason, not passed on.
TEST(GatewayModeRequest, ValidAndForgedMasks) {
  ModeRequestData q;
  EXPECT_EQ(modeRequestFromFrame(true, 3, true, 8, q), "");
  EXPECT_EQ(q.mode, 3);
  EXPECT_EQ(q.dof_mask, 8);
  EXPECT_EQ(modeRequestFromFrame(true, 1, false, 0, q), "");
  EXPECT_EQ(q.dof_mask, 0);
  struct Bad {
    bool has_mode;
    double mode;
    bool has_mask;
    double mask;
    const char* says;
  };
  for (const Bad& b :
       {Bad{true, 4, true, 8, "only to the AUV modes"},
        Bad{true, 2, true, 15, "only to the AUV modes"},
        Bad{false, 0, true, 8, "dof_mask without operational_mode_flag"},
        Bad{true, 3, true, 16, "outside [0, 15]"}, Bad{true, 3, true, 3.5, "not an integer"},
        Bad{true, 3, true, NAN, "not an integer"}, Bad{true, 5, true, 1, "outside 1..4"},
        Bad{true, 0, false, 0, "outside 1..4"}}) {
    ModeRequestData r;
    r.mode = 9;
    const std::string why = modeRequestFromFrame(b.has_mode, b.mode, b.has_mask, b.mask, r);
    EXPECT_NE(why.find(b.says), std::string::npos) << b.mode << "/" << b.mask << ": " << why;
    EXPECT_EQ(r.mode, 9) << "a refused request must leave q alone";
  }
}

// The joystick drives over the acoustic link in ROV-UNT and, with co-control, in CO-UNT (an
// AUV-UNT with a DOF mask); never tethered (the wired link carries it) nor in plain AUV-UNT.
TEST(GatewayModeRequest, JoystickRepublishedInRovUntAndCoUnt) {
  for (int mode = 1; mode <= 4; ++mode)
    for (int mask = 0; mask <= 15; ++mask) {
      ModeData m;
      m.mode = static_cast<uint8_t>(mode);
      m.dof_mask = static_cast<uint8_t>(mask);
      const bool expect = mode == mode::kRovUnt || (mode == mode::kAuvUnt && mask != 0);
      EXPECT_EQ(joystickOverAcoustic(m), expect) << "mode " << mode << " mask " << mask;
    }
}

// The co-control command frame (joystick references + their validity + mode flag + DOF mask)
// in the gateway schema: the bits each group costs, the frame within one instant message
// (64 bytes, thesis section 4.1), the mask round-trips, and a frame with a forged mask (one
// bit flipped after authentication) is refused.
TEST(GatewayModeRequest, CoControlFrameBudgetAndForgery) {
  const Schema s = Schema::loadFile(HROV_COMMS_GATEWAY_SCHEMA_FILE);
  const DirectionSchema& ds = s.direction(Direction::kOperatorToVehicle);
  ASSERT_GE(ds.findGroup("dof_mask"), 0);
  EXPECT_EQ(ds.groups[ds.findGroup("dof_mask")].fixedBits(), 4);
  EXPECT_EQ(ds.groups[ds.findGroup("joystick_commands")].fixedBits(), 78);
  EXPECT_EQ(ds.groups[ds.findGroup("operational_mode_flag")].fixedBits(), 2);
  const DirectionSchema& vs = s.direction(Direction::kVehicleToOperator);
  EXPECT_EQ(vs.groups[vs.findGroup("vehicle_mode")].fixedBits(), 7);
  Message m(ds);
  m.set("joystick_commands", "surge_ref", 0).set("joystick_commands", "sway_ref", 0);
  m.set("joystick_commands", "heave_ref", 0).set("joystick_commands", "yaw_rate_ref", 8.0);
  m.set("joystick_commands", "yaw_ref", 0).set("joystick_commands", "depth_ref", 0);
  m.setValue("joystick_valid", 8);  // yaw rate only
  m.setValue("operational_mode_flag", 3);
  m.setValue("dof_mask", 8);
  const Key key = generateKey();
  FrameEncoder enc(s, Direction::kOperatorToVehicle, key);
  const EncodedFrame f = enc.encode(m);
  EXPECT_EQ(f.clamped_fields, 0u);
  EXPECT_EQ(f.body_bits, ds.groups.size() + 78 + 6 + 2 + 4);
  EXPECT_LE(f.bytes.size(), 64u) << "co-control command frame: " << f.bytes.size() << " bytes";
  std::printf("co-control command frame: body %zu bits, frame %zu bytes\n", f.body_bits,
              f.bytes.size());
  FrameDecoder dec(s, Direction::kOperatorToVehicle, key);
  const DecodeResult r = dec.decode(f.bytes);
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_EQ(r.message->get("dof_mask", "value"), 8.0);
  ModeRequestData q;
  EXPECT_EQ(modeRequestFromFrame(true, r.message->get("operational_mode_flag", "value"), true,
                                 r.message->get("dof_mask", "value"), q),
            "");
  EXPECT_EQ(q.dof_mask, 8);
  // Forged: every single-bit flip of the frame is refused (MAC or structure), never decoded.
  FrameEncoder enc2(s, Direction::kOperatorToVehicle, key);
  enc2.setNextSequence(100);
  const EncodedFrame g = enc2.encode(m);
  for (size_t bit = 0; bit < 8 * g.bytes.size(); ++bit) {
    std::vector<uint8_t> forged = g.bytes;
    forged[bit / 8] ^= static_cast<uint8_t>(0x80u >> (bit % 8));
    FrameDecoder d2(s, Direction::kOperatorToVehicle, key);
    EXPECT_FALSE(d2.decode(forged).ok()) << "bit " << bit;
  }
}

}  // namespace hrov_comms
