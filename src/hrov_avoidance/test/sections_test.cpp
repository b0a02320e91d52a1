#include "hrov_avoidance/sections.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using hrov_avoidance::SectionGeometry;
using hrov_avoidance::wrapPi;

namespace {
constexpr double kDeg = M_PI / 180.0;
const SectionGeometry kGeo(60.0 * kDeg, 9);
}  // namespace

TEST(Sections, WidthAndCentres) {
  // 60 deg / 9 sections: "an angle disparity of 6.7 degrees" (section 6.3.1).
  EXPECT_NEAR(kGeo.widthRad() / kDeg, 6.6667, 1e-4);
  EXPECT_EQ(kGeo.centreSection(), 5);
  EXPECT_NEAR(kGeo.centre(5), 0.0, 1e-12);  // S5 = current heading
  EXPECT_NEAR(kGeo.lowerBound(1) / kDeg, -30.0, 1e-9);
  EXPECT_NEAR(kGeo.upperBound(9) / kDeg, 30.0, 1e-9);
  EXPECT_LT(kGeo.centre(1), 0.0);  // S1 is the port (left) side: negative FRD bearing
  EXPECT_GT(kGeo.centre(9), 0.0);
  // Width at 40 m: "approximately 4.65 meters" (chord of 6.67 deg at 40 m = 4.65 m).
  EXPECT_NEAR(2.0 * 40.0 * std::sin(0.5 * kGeo.widthRad()), 4.65, 0.01);
}

TEST(Sections, SectionOfBearing) {
  EXPECT_EQ(kGeo.sectionOf(0.0), 5);
  EXPECT_EQ(kGeo.sectionOf(-30.0 * kDeg), 1);
  EXPECT_EQ(kGeo.sectionOf(30.0 * kDeg), 9);
  EXPECT_EQ(kGeo.sectionOf(-29.0 * kDeg), 1);
  EXPECT_EQ(kGeo.sectionOf(-23.0 * kDeg), 2);
  EXPECT_EQ(kGeo.sectionOf(-5.0 * kDeg), 4);
  EXPECT_EQ(kGeo.sectionOf(5.0 * kDeg), 6);
  EXPECT_EQ(kGeo.sectionOf(29.9 * kDeg), 9);
  EXPECT_EQ(kGeo.sectionOf(30.1 * kDeg), 0);
  EXPECT_EQ(kGeo.sectionOf(-31.0 * kDeg), 0);
  // Lower bound inclusive: the S4/S5 boundary belongs to S5.
  EXPECT_EQ(kGeo.sectionOf(kGeo.lowerBound(5)), 5);
}

TEST(Sections, TargetSectionOutsideFovEq616) {
  EXPECT_EQ(kGeo.targetSection(-31.0 * kDeg), 1);
  EXPECT_EQ(kGeo.targetSection(-179.0 * kDeg), 1);
  EXPECT_EQ(kGeo.targetSection(31.0 * kDeg), 9);
  EXPECT_EQ(kGeo.targetSection(180.0 * kDeg), 9);   // ]30, 180] -> S9
  EXPECT_EQ(kGeo.targetSection(-180.0 * kDeg), 9);  // wraps to +180
  EXPECT_EQ(kGeo.targetSection(350.0 * kDeg), 4);   // wraps to -10 deg
  EXPECT_EQ(kGeo.targetSection(-5.0 * kDeg), 4);
}

TEST(Sections, CoveredSections) {
  EXPECT_EQ(kGeo.sectionsCovered(0.0, 0.0), std::vector<int>({5}));
  EXPECT_TRUE(kGeo.sectionsCovered(40.0 * kDeg, 0.0).empty());
  // 20 deg wide centred at -20 deg: [-30, -10] -> S1, S2, S3 (S4 starts at -10: touching only).
  EXPECT_EQ(kGeo.sectionsCovered(-20.0 * kDeg, 20.0 * kDeg), std::vector<int>({1, 2, 3}));
  // Partly outside the field of view: clipped.
  EXPECT_EQ(kGeo.sectionsCovered(35.0 * kDeg, 12.0 * kDeg), std::vector<int>({9}));
  // Whole field of view.
  EXPECT_EQ(kGeo.sectionsCovered(0.0, 70.0 * kDeg).size(), 9u);
  EXPECT_THROW(kGeo.sectionsCovered(0.0, -1.0), std::invalid_argument);
  EXPECT_THROW(kGeo.sectionsCovered(NAN, 0.1), std::invalid_argument);
}

TEST(Sections, SectionPosition) {
  EXPECT_NEAR(kGeo.sectionPosition(0.0), 5.0, 1e-12);
  EXPECT_NEAR(kGeo.sectionPosition(kGeo.centre(2)), 2.0, 1e-12);
  EXPECT_NEAR(kGeo.sectionPosition(-90.0 * kDeg), 0.5, 1e-12);
  EXPECT_NEAR(kGeo.sectionPosition(90.0 * kDeg), 9.5, 1e-12);
}

TEST(Sections, BadConstruction) {
  EXPECT_THROW(SectionGeometry(0.0, 9), std::invalid_argument);
  EXPECT_THROW(SectionGeometry(NAN, 9), std::invalid_argument);
  EXPECT_THROW(SectionGeometry(1.0, 8), std::invalid_argument);  // even: no centre section
  EXPECT_THROW(SectionGeometry(1.0, 0), std::invalid_argument);
  EXPECT_THROW(kGeo.centre(0), std::out_of_range);
  EXPECT_THROW(kGeo.centre(10), std::out_of_range);
  EXPECT_THROW(kGeo.sectionOf(INFINITY), std::invalid_argument);
}

TEST(Sections, WrapPi) {
  EXPECT_NEAR(wrapPi(3.0 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapPi(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapPi(-0.5), -0.5, 1e-12);
  EXPECT_NEAR(wrapPi(2.0 * M_PI + 0.25), 0.25, 1e-12);
  EXPECT_THROW(wrapPi(NAN), std::invalid_argument);
}
