#include <gtest/gtest.h>

#include "hrov_common/thruster_layout.h"

using namespace hrov;

TEST(ThrusterLayout, HeavyIsFullRankInSurgeSwayHeaveYaw) {
  ThrusterLayout l = ThrusterLayout::blueRovHeavy();
  l.validate();
  Eigen::MatrixXd t = l.configurationMatrix();
  ASSERT_EQ(t.rows(), 6);
  ASSERT_EQ(t.cols(), 8);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(t);
  EXPECT_EQ(svd.rank(), 6);
  // Horizontal thrusters give no heave, vertical ones no surge/sway/yaw.
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(t(2, i), 0.0);
  for (int i = 4; i < 8; ++i) {
    EXPECT_DOUBLE_EQ(t(0, i), 0.0);
    EXPECT_DOUBLE_EQ(t(5, i), 0.0);
  }
}

TEST(ThrusterCurve, InverseAndSaturation) {
  ThrusterCurve c;
  for (double f : {-30.0, -1.0, 0.0, 2.5, 40.0}) EXPECT_NEAR(c.thrust(c.rpmFor(f)), f, 1e-9);
  EXPECT_DOUBLE_EQ(c.rpmFor(1e6), c.max_rpm);
  EXPECT_DOUBLE_EQ(c.rpmFor(-1e6), -c.max_rpm);
}

TEST(ThrusterLayout, ValidateRejectsBadDirection) {
  ThrusterLayout l = ThrusterLayout::blueRovHeavy();
  l.thrusters[0].direction = {1, 1, 0};
  EXPECT_THROW(l.validate(), std::invalid_argument);
}
