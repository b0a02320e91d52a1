#include "hrov_tether/tether_params.h"
#include "hrov_tether/tether_cable.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace hrov_tether;

TEST(Params, DefaultsFromTable51AndSection715) {
  TetherParams p;
  EXPECT_NO_THROW(p.validate());
  EXPECT_EQ(p.length_m, 100.0);
  EXPECT_EQ(p.elements, 6);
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
}
