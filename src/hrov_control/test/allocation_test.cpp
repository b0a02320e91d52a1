#include <gtest/gtest.h>

#include "hrov_control/allocation.h"

using namespace hrov_control;

TEST(Allocation, ReproducesFeasibleWrench) {
  ThrustAllocator a(hrov::ThrusterLayout::blueRovHeavy());
  Eigen::Matrix<double, 6, 1> tau;
  tau << 20, -10, 15, 0, 0, 3;
  Allocation r = a.allocate(tau);
  EXPECT_DOUBLE_EQ(r.scale, 1.0);
  EXPECT_TRUE(a.wrenchOf(r.force).isApprox(tau, 1e-9)) << a.wrenchOf(r.force).transpose();
  // RPMs invert the thrust curve.
  hrov::ThrusterCurve c;
  for (size_t i = 0; i < r.rpm.size(); ++i)
    EXPECT_NEAR(c.thrust(r.rpm[i]), r.force[static_cast<int>(i)], 1e-6);
}

TEST(Allocation, SaturationKeepsDirection) {
  ThrustAllocator a(hrov::ThrusterLayout::blueRovHeavy());
  Eigen::Matrix<double, 6, 1> tau;
  tau << 400, 150, -300, 0, 0, 40;
  Allocation r = a.allocate(tau);
  EXPECT_LT(r.scale, 1.0);
  const Eigen::Matrix<double, 6, 1> got = a.wrenchOf(r.force);
  EXPECT_NEAR(got.normalized().dot(tau.normalized()), 1.0, 1e-9);
  EXPECT_TRUE(got.isApprox(r.scale * tau, 1e-9));
  hrov::ThrusterCurve c;
  bool at_limit = false;
  for (int i = 0; i < r.force.size(); ++i) {
    EXPECT_LE(r.force[i], c.maxForward() + 1e-9);
    EXPECT_GE(r.force[i], -c.maxReverse() - 1e-9);
    at_limit |= std::abs(r.force[i] - c.maxForward()) < 1e-6 ||
                std::abs(r.force[i] + c.maxReverse()) < 1e-6;
  }
  EXPECT_TRUE(at_limit);  // the scaling uses the whole capacity of the busiest thruster
}

TEST(Allocation, NonFiniteWrenchStops) {
  ThrustAllocator a(hrov::ThrusterLayout::blueRovHeavy());
  Eigen::Matrix<double, 6, 1> tau = Eigen::Matrix<double, 6, 1>::Zero();
  tau[0] = std::nan("");
  Allocation r = a.allocate(tau);
  for (double x : r.rpm) EXPECT_EQ(x, 0.0);
}
