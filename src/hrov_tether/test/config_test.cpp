// Tests of the tether configuration loader (tether_config.h).
#include "hrov_tether/tether_config.h"

#include <gtest/gtest.h>

#include <string>

using namespace hrov_tether;

namespace {
std::string errorOf(const std::string& yaml) {
  try {
    parseTetherConfig(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Config, ShippedFileLoadsWithTheThesisValues) {
  const TetherConfig c = loadTetherConfigFile(std::string(HROV_TETHER_CONFIG_DIR) + "/tether.yaml");
  EXPECT_EQ(c.cable.length_m, 100.0);  // Table 5.1
  EXPECT_EQ(c.cable.elements, 6);
  EXPECT_EQ(c.cable.element_grading, TetherParams().element_grading);  // file and code agree
  EXPECT_EQ(c.cable.youngs_modulus_Pa, 0.16e9);
  EXPECT_EQ(c.cable.inflow_m_s, Eigen::Vector3d(0.0, 0.2, 0.0));  // section 7.1.5
  EXPECT_EQ(c.cable.attachment_body_m, Eigen::Vector3d(-0.228, 0.0, 0.0));
  EXPECT_EQ(c.cable.kinematic_viscosity_m2_s, 9.1e-7);
  EXPECT_EQ(c.cable.added_mass_coefficient, 1.0);
  EXPECT_EQ(c.cable.dt_s, 0.001);
  EXPECT_EQ(c.emergency.threshold_N, 50.0);  // section 5.5.1
  EXPECT_EQ(c.emergency.rearm_fraction, 0.8);
  EXPECT_EQ(c.emergency.rearm_hold_s, 5.0);
  EXPECT_EQ(c.startup.method, "relax");
  EXPECT_EQ(c.node.shape_period_s, 0.5);
  EXPECT_EQ(c.node.inflow_source, "config");
  EXPECT_EQ(c.node.emergency_source, "measured");
  EXPECT_EQ(c.cable.end_condition, TetherParams().end_condition);
  EXPECT_EQ(c.cable.axial_strain, TetherParams().axial_strain);
  EXPECT_EQ(c.cable.breaking_strain, TetherParams().breaking_strain);
  const TetherConfig t =
      parseTetherConfig("cable: {end_condition: clamped, axial_strain: green}", "thesis");
  EXPECT_EQ(t.cable.end_condition, EndCondition::kClamped);
  EXPECT_EQ(t.cable.axial_strain, AxialStrain::kGreen);
  // The drag law: the thesis's by default (file and code agree), MoorDyn's constants on request.
  EXPECT_EQ(c.cable.drag_law, DragLaw::kThesis);
  EXPECT_EQ(c.cable.cd_normal, TetherParams().cd_normal);
  EXPECT_EQ(c.cable.cd_axial, TetherParams().cd_axial);
  const TetherConfig m = parseTetherConfig(
      "cable: {drag_law: constant_coefficients, cd_normal: 1.017, cd_axial: 0.0112}", "moordyn");
  EXPECT_EQ(m.cable.drag_law, DragLaw::kConstantCoefficients);
  EXPECT_EQ(m.cable.cd_normal, 1.017);
  EXPECT_EQ(m.cable.cd_axial, 0.0112);
}

TEST(Config, EmptyTextGivesTheDefaults) {
  const TetherConfig c = parseTetherConfig("", "empty");
  EXPECT_EQ(c.cable.length_m, TetherParams().length_m);
  EXPECT_EQ(c.emergency.threshold_N, 50.0);
}

TEST(Config, ValuesAreRead) {
  const TetherConfig c = parseTetherConfig(
      "cable: {length_m: 80, elements: 12, adaptive_mesh: true, adaptive_reference_elements: 30,\n"
      "        adaptive_turn_share: 0.6, adaptive_min_element_m: 3, adaptive_check_period_s: 2,\n"
      "        adaptive_remesh_ratio: 2, adaptive_max_node_move_m: 0.05}\n"
      "environment: {inflow_m_s: [0.1, 0, 0], enable_drag: false}\n"
      "integration: {mass_refresh_steps: 1}\n"
      "emergency: {threshold_N: 40}\n"
      "startup: {method: static}\n"
      "node: {shape_period_s: 1.0, inflow_source: sim, ship_depth_m: 1.5, emergency_source: "
      "estimated}\n");
  EXPECT_EQ(c.cable.length_m, 80.0);
  EXPECT_EQ(c.cable.elements, 12);
  EXPECT_TRUE(c.cable.adaptive_mesh);
  EXPECT_EQ(c.cable.adaptive_reference_elements, 30);
  EXPECT_EQ(c.cable.adaptive_turn_share, 0.6);
  EXPECT_EQ(c.cable.adaptive_min_element_m, 3.0);
  EXPECT_EQ(c.cable.adaptive_check_period_s, 2.0);
  EXPECT_EQ(c.cable.adaptive_remesh_ratio, 2.0);
  EXPECT_EQ(c.cable.adaptive_max_node_move_m, 0.05);
  EXPECT_EQ(c.cable.inflow_m_s, Eigen::Vector3d(0.1, 0.0, 0.0));
  EXPECT_FALSE(c.cable.enable_drag);
  EXPECT_EQ(c.cable.mass_refresh_steps, 1);
  EXPECT_EQ(c.emergency.threshold_N, 40.0);
  EXPECT_EQ(c.startup.method, "static");
  EXPECT_EQ(c.node.shape_period_s, 1.0);
  EXPECT_EQ(c.node.inflow_source, "sim");
  EXPECT_EQ(c.node.ship_depth_m, 1.5);
  EXPECT_EQ(c.node.emergency_source, "estimated");
}

TEST(Config, ErrorsNameTheKey) {
  EXPECT_NE(errorOf("cable: {lenght_m: 100}").find("cable.lenght_m: unknown key"),
            std::string::npos)
      << errorOf("cable: {lenght_m: 100}");
  EXPECT_NE(errorOf("cabel: {}").find("cabel: unknown key"), std::string::npos);
  EXPECT_NE(errorOf("cable: {length_m: long}").find("cable.length_m: must be a number"),
            std::string::npos);
  EXPECT_NE(errorOf("cable: {elements: 6.5}").find("cable.elements: must be an integer"),
            std::string::npos);
  EXPECT_NE(errorOf("environment: {inflow_m_s: [0, 1]}")
                .find("environment.inflow_m_s: must be a list of 3"),
            std::string::npos);
  EXPECT_NE(errorOf("environment: {inflow_m_s: [0, x, 0]}").find("environment.inflow_m_s[1]"),
            std::string::npos);
  EXPECT_NE(errorOf("environment: {enable_drag: maybe}")
                .find("environment.enable_drag: must be true or false"),
            std::string::npos);
  EXPECT_NE(errorOf("cable: [1, 2]").find("cable: must be a mapping"), std::string::npos);
  EXPECT_NE(errorOf("cable: {length_m: 100\n").find("YAML syntax error"), std::string::npos);
  EXPECT_NE(errorOf("startup: {method: magic}").find("startup.method"), std::string::npos);
  EXPECT_NE(errorOf("node: {inflow_source: ocean}").find("node.inflow_source"), std::string::npos);
  EXPECT_NE(errorOf("node: {emergency_source: guessed}")
                .find("node.emergency_source must be 'measured' or 'estimated', got 'guessed'"),
            std::string::npos)
      << errorOf("node: {emergency_source: guessed}");
  EXPECT_NE(errorOf("node: {shape_period_s: 0}").find("node.shape_period_s"), std::string::npos);
  EXPECT_NE(errorOf("cable: {element_grading: 0.5}").find("element_grading"), std::string::npos);
  // Validation of the physics names the field too (TetherParams::validate).
  EXPECT_NE(errorOf("cable: {length_m: -1}").find("length_m"), std::string::npos);
  EXPECT_NE(
      errorOf("environment: {kinematic_viscosity_m2_s: 0.0091}").find("kinematic_viscosity_m2_s"),
      std::string::npos);
  EXPECT_NE(errorOf("emergency: {rearm_fraction: 1.5}").find("rearm_fraction"), std::string::npos);
  EXPECT_NE(errorOf("cable: {end_condition: welded}")
                .find("cable.end_condition: must be 'pinned' or 'clamped'"),
            std::string::npos);
  EXPECT_NE(errorOf("cable: {axial_strain: true}").find("cable.axial_strain"), std::string::npos);
  EXPECT_NE(errorOf("cable: {breaking_strain: 0}").find("breaking_strain = 0 is outside (0, 1]"),
            std::string::npos)
      << errorOf("cable: {breaking_strain: 0}");
  EXPECT_NE(
      errorOf("cable: {diameter_m: 1.0e+308}").find("diameter_m = 1e+308 is outside (0, 0.5] m"),
      std::string::npos);
  EXPECT_NE(
      errorOf("cable: {adaptive_mesh: 1.5}").find("cable.adaptive_mesh: must be true or false"),
      std::string::npos)
      << errorOf("cable: {adaptive_mesh: 1.5}");
  EXPECT_NE(errorOf("cable: {adaptive_turn_share: 1.5}")
                .find("adaptive_turn_share = 1.5 is outside [0, 0.95]"),
            std::string::npos)
      << errorOf("cable: {adaptive_turn_share: 1.5}");
  EXPECT_NE(errorOf("cable: {adaptive_mesh: true, adaptive_min_element_m: 20}")
                .find("adaptive_min_element_m = 20 is outside (0, 16.6667] m"),
            std::string::npos)
      << errorOf("cable: {adaptive_mesh: true, adaptive_min_element_m: 20}");
  EXPECT_NE(errorOf("cable: {adaptive_min_element_m: 0}").find("adaptive_min_element_m = 0"),
            std::string::npos);
  EXPECT_NE(errorOf("cable: {adaptive_reference_elements: 1}").find("adaptive_reference_elements"),
            std::string::npos);
  EXPECT_NE(errorOf("cable: {adaptive_remesh_ratio: 1}")
                .find("adaptive_remesh_ratio = 1 is outside (1, 100]"),
            std::string::npos)
      << errorOf("cable: {adaptive_remesh_ratio: 1}");
  EXPECT_NE(errorOf("cable: {drag_law: morison}")
                .find("cable.drag_law: must be 'thesis' ((5.6)-(5.12)) or 'constant_coefficients'"),
            std::string::npos)
      << errorOf("cable: {drag_law: morison}");
  EXPECT_NE(errorOf("cable: {cd_normal: 20}").find("cd_normal = 20 is outside [0, 10]"),
            std::string::npos)
      << errorOf("cable: {cd_normal: 20}");
  EXPECT_NE(errorOf("cable: {cd_axial: -1}").find("cd_axial = -1 is outside [0, 10]"),
            std::string::npos);
  // Every message names the source.
  EXPECT_EQ(errorOf("cabel: {}").rfind("test.yaml", 0), 0u);
}

TEST(Config, MissingFileIsAClearError) {
  try {
    loadTetherConfigFile("/nonexistent/tether.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/tether.yaml"), std::string::npos);
  }
}

TEST(Config, RelaxStartupMatchesTheContinuationSolve) {
  // The fast start-up (pseudo-dynamic relaxation + Newton) finds the same equilibrium as the
  // Newton continuation in the current, for the thesis's geometry (about 40 m apart), on the
  // fixed graded mesh (the adaptive mesh's reference solve is checked in tether_static_test).
  TetherParams p;
  p.adaptive_mesh = false;
  VehicleState v;
  v.position_ned = Eigen::Vector3d(60.0, 0.0, 10.0);
  StaticSolveOptions fast, slow;
  fast.relax_current = true;
  slow.relax_current = false;
  TetherCable a(p), b(p);
  const StaticSolveReport ra = a.initialize(Eigen::Vector3d::Zero(), v, fast);
  b.initialize(Eigen::Vector3d::Zero(), v, slow);
  EXPECT_TRUE(ra.converged);
  EXPECT_TRUE(ra.used_relaxation);
  EXPECT_LT(ra.residual_N, 1e-6);
  EXPECT_LT((a.vehicleForceNed() - b.vehicleForceNed()).norm(), 1e-4 * b.vehicleForceNed().norm());
  EXPECT_LT((a.coordinates() - b.coordinates()).lpNorm<Eigen::Infinity>(), 1e-4);
  // At rest: 2 s of dynamics with the vehicle held keep the force (no start transient).
  const Eigen::Vector3d f0 = a.vehicleForceNed();
  for (int k = 0; k < 40; ++k) a.step(v, 0.05);
  EXPECT_LT((a.vehicleForceNed() - f0).norm(), 1e-6 * f0.norm() + 1e-9);
}
