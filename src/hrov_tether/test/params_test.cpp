#include "hrov_tether/tether_params.h"
#include "hrov_tether/tether_cable.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

using namespace hrov_tether;

TEST(Params, DefaultsFromTable51AndSection715) {
  TetherParams p;
  EXPECT_NO_THROW(p.validate());
  EXPECT_EQ(p.length_m, 100.0);
  EXPECT_EQ(p.elements, 6);
  // Graded lengths (ours): symmetric, summing to L, end elements the shortest, ratio as set.
  const std::vector<double> l = p.elementLengths();
  ASSERT_EQ(l.size(), 6u);
  double sum = 0.0;
  for (double x : l) sum += x;
  EXPECT_NEAR(sum, p.length_m, 1e-9);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(l[i], l[5 - i], 1e-12);
  // Default rule: end elements the shortest, the legs element_grading times longer, the central
  // ones 1/sag_refinement of the legs.
  EXPECT_NEAR(l[1] / l[0], p.element_grading, 1e-9);
  EXPECT_NEAR(l[1] / l[2], p.sag_refinement, 1e-9);
  EXPECT_NEAR(l[0], 100.0 / (2.0 + 2.0 * p.element_grading * (1.0 + 1.0 / p.sag_refinement)), 1e-9);
  TetherParams g;  // sag_refinement 1: geometric progression from both ends, longest/shortest = G
  g.sag_refinement = 1.0;
  g.element_grading = 6.0;
  const std::vector<double> lg = g.elementLengths();
  EXPECT_NEAR(lg[2] / lg[0], 6.0, 1e-9);
  EXPECT_NEAR(lg[1] / lg[0], std::sqrt(6.0), 1e-9);
  TetherParams u;
  u.element_grading = 1.0;
  u.sag_refinement = 1.0;
  for (double x : u.elementLengths()) EXPECT_NEAR(x, 100.0 / 6, 1e-12);
  EXPECT_EQ(p.dt_s, 0.001);
  EXPECT_EQ(p.kinematic_viscosity_m2_s, 9.1e-7);
  EXPECT_NEAR(p.axialStiffness(), 2010.56, 0.01);
  EXPECT_NEAR(p.bendingStiffness(), 0.96, 1e-12);
  EXPECT_NEAR(p.submergedWeightPerLength() * p.length_m, 3.0818, 1e-3);
}

namespace {
void expectRejected(const TetherParams& p, const std::string& field) {
  try {
    p.validate();
    FAIL() << "accepted bad " << field;
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
  EXPECT_THROW(TetherCable c(p), ParameterError);
}
}  // namespace

TEST(Params, RejectsNonsense) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  TetherParams p;
  p.length_m = -1;
  expectRejected(p, "length_m");
  p = TetherParams();
  p.elements = 0;
  expectRejected(p, "elements");
  p = TetherParams();
  p.dt_s = 0.0;
  expectRejected(p, "dt_s");
  p = TetherParams();
  p.dt_s = nan;
  expectRejected(p, "dt_s");
  p = TetherParams();
  p.youngs_modulus_Pa = nan;
  expectRejected(p, "youngs_modulus_Pa");
  p = TetherParams();
  p.kinematic_viscosity_m2_s = 0.0091;  // the thesis's number read in m^2/s
  expectRejected(p, "kinematic_viscosity_m2_s");
  p = TetherParams();
  p.inflow_m_s.x() = nan;
  expectRejected(p, "inflow_m_s");
  p = TetherParams();
  p.ship_slope << 0, 2, 0;
  expectRejected(p, "ship_slope");
  p = TetherParams();
  p.added_mass_coefficient = -1;
  expectRejected(p, "added_mass_coefficient");
  p = TetherParams();
  p.element_grading = nan;
  expectRejected(p, "element_grading");
  p.element_grading = 0.9;
  expectRejected(p, "element_grading");
  p.element_grading = 12.0;
  p.sag_refinement = 0.5;
  expectRejected(p, "sag_refinement");
}
