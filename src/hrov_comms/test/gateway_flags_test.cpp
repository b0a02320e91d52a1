// The acoustic gateway's joystick_valid mask (Table A.2 extension) <-> References flags: every
// flag is stored as exactly 0 or 1, so that C++ readers comparing with `true` agree with the
// mask (a flag stored as 2, 4 or 8 compares unequal to true), and the mask round-trips.
#include <gtest/gtest.h>

#include "acoustic_gateways.h"

namespace hrov_comms {

TEST(GatewayFlags, EveryMaskGivesZeroOrOneFlagsAndRoundTrips) {
  for (int mask = 0; mask < 64; ++mask) {
    hrov_msgs::References r;
    setJoystickValid(mask, r);
    const uint8_t flags[6] = {r.surge_valid, r.sway_valid, r.heave_valid, r.yaw_rate_valid, r.yaw_valid, r.depth_valid};
    for (int bit = 0; bit < 6; ++bit) {
      const bool set = (mask >> bit) & 1;
      EXPECT_EQ(flags[bit], set ? 1 : 0) << "mask " << mask << " bit " << bit;
      EXPECT_EQ(flags[bit] == true, set) << "mask " << mask << " bit " << bit;
    }
    EXPECT_EQ(joystickValidMask(r), mask);
  }
}

TEST(GatewayFlags, BitsAboveTheSixAreIgnored) {
  hrov_msgs::References r;
  setJoystickValid(0x40 | 0x02, r);
  EXPECT_EQ(joystickValidMask(r), 0x02);
}

}  // namespace hrov_comms
