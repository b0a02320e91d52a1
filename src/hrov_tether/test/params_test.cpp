#include "hrov_tether/tether_cable.h"
#include "hrov_tether/tether_params.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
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

TEST(Params, NonPhysicalCableIsRefusedWithFieldValueAndBound) {
  // Issue 15 / 14: zero or negative length, EA <= 0, non-positive diameter or density, NaN, and
  // finite but absurd numbers are refused; the message names the field, the value and the bound.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* field;
    void (*set)(TetherParams*, double);
    double value;
    const char* bound;
  };
  const Case cases[] = {
      {"length_m", [](TetherParams* p, double v) { p->length_m = v; }, 0.0, "(0, 20000] m"},
      {"length_m", [](TetherParams* p, double v) { p->length_m = v; }, 1e308, "(0, 20000] m"},
      {"youngs_modulus_Pa", [](TetherParams* p, double v) { p->youngs_modulus_Pa = v; }, -1.0,
       "(0, 1e+12] Pa"},
      {"area_m2", [](TetherParams* p, double v) { p->area_m2 = v; }, 0.0, "(0, 0.2] m^2"},
      {"diameter_m", [](TetherParams* p, double v) { p->diameter_m = v; }, 0.0, "(0, 0.5] m"},
      {"diameter_m", [](TetherParams* p, double v) { p->diameter_m = v; }, nan, "(0, 0.5] m"},
      {"density_kg_m3", [](TetherParams* p, double v) { p->density_kg_m3 = v; }, -1273.0,
       "(0, 25000] kg/m^3"},
      {"breaking_strain", [](TetherParams* p, double v) { p->breaking_strain = v; }, 0.0, "(0, 1]"},
      {"water_density_kg_m3", [](TetherParams* p, double v) { p->water_density_kg_m3 = v; }, 1e6,
       "[900, 1300]"},
      {"dt_s", [](TetherParams* p, double v) { p->dt_s = v; }, 1.0, "(0, 0.1] s"},
      {"cd_normal", [](TetherParams* p, double v) { p->cd_normal = v; }, -0.5, "[0, 10]"},
      {"cd_axial", [](TetherParams* p, double v) { p->cd_axial = v; }, 12.0, "[0, 10]"},
      {"cd_axial", [](TetherParams* p, double v) { p->cd_axial = v; }, nan, "[0, 10]"},
  };
  for (const Case& c : cases) {
    TetherParams p;
    c.set(&p, c.value);
    try {
      p.validate();
      ADD_FAILURE() << "accepted " << c.field << " = " << c.value;
    } catch (const ParameterError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(c.field), std::string::npos) << m;
      EXPECT_NE(m.find(c.bound), std::string::npos) << m;
      std::ostringstream v;
      v << c.value;
      EXPECT_NE(m.find(v.str()), std::string::npos) << m;
    }
  }
  TetherParams p;
  p.inflow_m_s << 0.0, 1e308, 0.0;
  expectRejected(p, "inflow_m_s");
}

TEST(Params, GeometryBeyondTheStretchedCableIsRefused) {
  // Issue 14: `tether_static --vehicle 500,0,10` printed |F| = 122716 N, at 150 m 1930 N. The
  // anchor-to-attachment distance must not exceed length_m * (1 + breaking_strain) = 110 m.
  TetherParams p;
  p.inflow_m_s.setZero();
  TetherCable cable(p);
  VehicleState v;
  for (const double north : {500.0, 150.0, 110.5}) {
    v.position_ned << north, 0.0, 10.0;
    try {
      cable.initialize(Eigen::Vector3d::Zero(), v);
      ADD_FAILURE() << "accepted a vehicle " << north << " m from the ship";
    } catch (const GeometryError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("beyond the reach"), std::string::npos) << m;
      EXPECT_NE(m.find("110 m"), std::string::npos) << m;
    }
  }
  // Within reach it solves; a reconnection beyond reach is refused and leaves the cable as it was.
  v.position_ned << 80.0, 0.0, 10.0;
  ASSERT_TRUE(cable.initialize(Eigen::Vector3d::Zero(), v).converged);
  const Eigen::Vector3d f = cable.vehicleForceNed();
  cable.disconnect();
  VehicleState far = v;
  far.position_ned.x() = 200.0;
  EXPECT_THROW(cable.connect(far), GeometryError);
  EXPECT_FALSE(cable.connected());
  EXPECT_TRUE(cable.connect(v).converged);
  EXPECT_NEAR((cable.vehicleForceNed() - f).norm(), 0.0, 1e-6);
}
