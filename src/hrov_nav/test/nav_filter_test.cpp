#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hrov_nav/nav_filter.h"

using namespace hrov_nav;

TEST(NavFilter, DeadReckonsWithDvlAndHeading) {
  NavFilter f;
  f.initialise(0, 0, 0);
  for (int i = 1; i <= 200; ++i) {
    const double t = i * 0.05;
    f.dvl(t, 0.5, 0.0, 0.0, 10.0, true);
    f.ahrs(t, 0, 0, M_PI / 2, 0, 0, 0);  // heading east
  }
  EXPECT_NEAR(f.estimate().east, 5.0, 1e-9);
  EXPECT_NEAR(f.estimate().north, 0.0, 1e-9);
}

TEST(NavFilter, DelayedUsblFixCorrectsDrift) {
  NavParams p;
  NavFilter f(p);
  f.initialise(0, 0, 0);
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0, 1);
  double truth_n = 0;
  // The DVL has a 2 cm/s bias: without fixes, 300 s drift 6 m.
  for (int i = 1; i <= 6000; ++i) {
    const double t = i * 0.05;
    truth_n += 0.3 * 0.05;
    f.dvl(t, 0.32, 0, 0, 10, true);
    f.ahrs(t, 0, 0, 0, 0, 0, 0);
    if (i % 20 == 0 && i > 40) {
      const double stamp = t - 1.0;  // a fix measured 1 s ago arrives now
      f.usbl(stamp, (stamp)*0.3 + 0.5 * n(rng), 0.5 * n(rng));
    }
  }
  EXPECT_NEAR(f.estimate().north, truth_n, 1.5);
  EXPECT_GT(f.acceptedFixes(), 250u);
}

TEST(NavFilter, OutlierFixRejectedAndDropoutGrowsUncertainty) {
  NavFilter f;
  f.initialise(0, 0, 0);
  for (int i = 1; i <= 20; ++i) {
    f.dvl(i * 0.05, 0.0, 0, 0, 10, true);
    f.ahrs(i * 0.05, 0, 0, 0, 0, 0, 0);
  }
  EXPECT_FALSE(f.usbl(0.9, 500, 0));
  EXPECT_FALSE(f.usbl(0.9, std::nan(""), 0));
  EXPECT_EQ(f.rejectedFixes(), 2u);
  const double s0 = f.estimate().sigma_north;
  for (int i = 21; i <= 400; ++i) f.ahrs(i * 0.05, 0, 0, 0, 0, 0, 0);  // DVL silent
  // Variance grows at dvl_sigma^2 per second for the 1 s DVL timeout, then at no_dvl_sigma^2
  // for the remaining 18 s of silence.
  const double s1 = f.estimate().sigma_north;
  EXPECT_NEAR(s1 * s1 - s0 * s0, 0.02 * 0.02 * 1.0 + 0.3 * 0.3 * 18.0, 1e-6);
  EXPECT_DOUBLE_EQ(f.estimate().u, 0.0);  // no stale velocity kept beyond the timeout
}
