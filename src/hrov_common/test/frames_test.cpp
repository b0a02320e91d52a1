#include <gtest/gtest.h>

#include "hrov_common/angles.h"
#include "hrov_common/frames.h"

using namespace hrov;

TEST(Angles, WrapPi) {
  EXPECT_NEAR(wrapPi(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(wrapPi(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(wrapPi(kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapPi(-kPi), kPi, 1e-12);
  EXPECT_NEAR(angleDiff(0.1, 2 * kPi - 0.1), 0.2, 1e-12);
}

// An angle already in (-pi, pi] comes back bit for bit (the one form used by every package,
// including the avoidance sections, whose bearings decide section boundaries).
TEST(Angles, WrapPiLeavesInRangeAnglesExact) {
  for (double a : {0.1, -0.1, 1e-17, -3.0, 3.0, kPi, 0.7853981633974483})
    EXPECT_EQ(wrapPi(a), a) << a;
  EXPECT_EQ(wrapPi(-kPi), kPi);
  EXPECT_EQ(wrapPi(0.1 + 4 * kPi), std::fmod(0.1 + 4 * kPi, 2 * kPi));
  EXPECT_TRUE(std::isnan(wrapPi(std::nan(""))));
}

TEST(Frames, NedEnuRoundTrip) {
  Eigen::Vector3d ned(1, 2, 3);
  EXPECT_TRUE(nedToEnu(ned).isApprox(Eigen::Vector3d(2, 1, -3)));
  EXPECT_TRUE(enuToNed(nedToEnu(ned)).isApprox(ned));
  EXPECT_TRUE(fluToFrd(frdToFlu(ned)).isApprox(ned));
}

TEST(Frames, HeadingNorthIsEnuYaw90) {
  // A vehicle heading north (NED yaw 0) points along ENU +y, i.e. ENU yaw +90 degrees.
  Eigen::Quaterniond q = orientationEnuFlu(0, 0, 0);
  Eigen::Vector3d fwd = q * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(fwd.x(), 0, 1e-12);
  EXPECT_NEAR(fwd.y(), 1, 1e-12);
  // Heading east (NED yaw 90): ENU +x. Body left (FLU +y) is then ENU north (+y).
  q = orientationEnuFlu(0, 0, kPi / 2);
  EXPECT_TRUE((q * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));
  EXPECT_TRUE((q * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
}

TEST(Frames, RotationMatchesThesisEq24) {
  const double phi = 0.1, th = -0.2, psi = 0.7;
  Eigen::Matrix3d r = rotationNedFrd(phi, th, psi);
  EXPECT_NEAR(r(0, 0), std::cos(psi) * std::cos(th), 1e-12);
  EXPECT_NEAR(r(2, 0), -std::sin(th), 1e-12);
  EXPECT_NEAR(r(2, 2), std::cos(th) * std::cos(phi), 1e-12);
  EXPECT_NEAR(r(0, 1),
              -std::sin(psi) * std::cos(phi) + std::cos(psi) * std::sin(th) * std::sin(phi), 1e-12);
}

TEST(Frames, Rep105TreeComposesToTheNedPose) {
  // map -> odom (identity) -> base_link (ENU/FLU pose) -> base_link_frd (static) must give the
  // NED/FRD pose seen from map_ned (map -> map_ned static): the tree nav publishes.
  const double phi = 0.1, th = -0.2, psi = 0.7;
  const Eigen::Vector3d ned(3, -4, 12);
  const Eigen::Isometry3d map_base =
      Eigen::Translation3d(nedToEnu(ned)) * orientationEnuFlu(phi, th, psi);
  const Eigen::Isometry3d map_frd = map_base * Eigen::Isometry3d(quatFluFrd());
  const Eigen::Isometry3d ned_frd = Eigen::Isometry3d(quatEnuNed()).inverse() * map_frd;
  EXPECT_TRUE(ned_frd.translation().isApprox(ned, 1e-12));
  EXPECT_TRUE(ned_frd.linear().isApprox(rotationNedFrd(phi, th, psi), 1e-12));
}
