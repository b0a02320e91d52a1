// tether_static: static equilibrium of the tether between a fixed anchor (ship) and the vehicle.
// Usage: see kUsage. NED metres. Exit 0 on success, 2 on bad arguments (a number out of its
// bounds, a geometry beyond the stretched cable's reach), 1 if no equilibrium (nothing printed).
#include "cli_args.h"
#include "hrov_tether/tether_cable.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

const char* kUsage =
    "usage: tether_static --anchor X,Y,Z --vehicle X,Y,Z [--yaw DEG] [--current UX,UY,UZ]\n"
    "                     [--length M] [--elements N] [--grading R] [--sag R] [--settle S]\n"
    "                     [--startup relax|static] [--ends pinned|clamped]\n"
    "                     [--strain engineering|green] [--drag-law thesis|constant_coefficients\n"
    "                     --cd-normal CD --cd-axial CDAX] [--json]\n"
    "  --anchor    ship end of the cable, NED metres (z down)\n"
    "  --vehicle   vehicle centre of gravity, NED metres; the cable is attached at\n"
    "              r_c = [-0.228, 0, 0] m in the body frame (thesis section 7.1.5)\n"
    "  --yaw       vehicle yaw in degrees (default: bearing from the anchor to the vehicle)\n"
    "  --current   water inflow U, m/s NED (default 0,0.2,0, section 7.1.5)\n"
    "  --length    cable length (default 100 m, Table 5.1)\n"
    "  --elements  number of ANCF elements (default 6)\n"
    "  --adaptive on|off  adaptive mesh (TetherParams::adaptive_mesh; default: TetherParams)\n"
    "  --ref-elements N, --turn-share F, --min-element M  its reference mesh, turning share and\n"
    "              shortest element (TetherParams::adaptive_*)\n"
    "  --grading   longest / shortest element length (default: TetherParams, shorter end\n"
    "              elements; 1 with --sag 1 = uniform)\n"
    "  --sag       leg / central element length (TetherParams::sag_refinement, default 2;\n"
    "              1 = geometric grading from the ends only)\n"
    "  --settle    after the static solve, integrate S seconds with the ends fixed and\n"
    "              report the tension at the end of that (default 0)\n"
    "  --startup   how the equilibrium with current is found: relax (default: solve without\n"
    "              current, damped relaxation with it, Newton polish) or static (Newton with\n"
    "              the current ramped by continuation)\n"
    "  --ends      pinned (default: end positions held, slopes free) or clamped (the\n"
    "              thesis's (5.22): slopes held too, ship eastward, vehicle along its heading)\n"
    "  --strain    axial strain law: engineering (default, |r_x| - 1) or green (the thesis's\n"
    "              (5.3), (r_x.r_x - 1) / 2)\n"
    "  --drag-law  thesis (default, (5.6)-(5.12)) or constant_coefficients (MoorDyn's law with\n"
    "              --cd-normal (Cd, default 1.235) and --cd-axial (CdAx, default 0.01183),\n"
    "              both in [0, 10]; TetherParams::drag_law)\n"
    "  --json      one JSON object on stdout with keys vehicle_force_N (list of 3),\n"
    "              vehicle_tension_N, anchor_tension_N, lowest_z_m, shape_ned_m (10 points\n"
    "              per element) and a few more\n";

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "tether_static: " << why << "\n" << kUsage;
  std::exit(2);
}

// Bounds of the numbers on the command line (ours): positions within 25 km horizontally (the
// longest cable TetherParams accepts is 20 km) and from 100 m above the surface (a winch on
// deck) to 11 km deep; currents up to 10 m/s per component (TetherParams::validate bounds |U|).
const Eigen::Vector3d kPosLo(-25000.0, -25000.0, -100.0), kPosHi(25000.0, 25000.0, 11000.0);
const Eigen::Vector3d kCurLo = Eigen::Vector3d::Constant(-10.0),
                      kCurHi = Eigen::Vector3d::Constant(10.0);

std::string jsonVec(const Eigen::Vector3d& v) {
  char b[128];
  std::snprintf(b, sizeof b, "[%.6f, %.6f, %.6f]", v.x(), v.y(), v.z());
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  hrov_tether::TetherParams p;
  bool have_anchor = false, have_vehicle = false, have_yaw = false, json = false;
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero(), vehicle_pos = Eigen::Vector3d::Zero();
  double yaw_deg = 0.0, settle_s = 0.0;
  bool relax = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    namespace cli = hrov_tether_cli;
    if (a == "--anchor") {
      anchor = cli::vec3(value(), a, kPosLo, kPosHi, "m", usage);
      have_anchor = true;
    } else if (a == "--vehicle") {
      vehicle_pos = cli::vec3(value(), a, kPosLo, kPosHi, "m", usage);
      have_vehicle = true;
    } else if (a == "--yaw") {
      yaw_deg = cli::number(value(), a, -360.0, 360.0, "deg", usage);
      have_yaw = true;
    } else if (a == "--current") {
      p.inflow_m_s = cli::vec3(value(), a, kCurLo, kCurHi, "m/s", usage);
    } else if (a == "--length") {
      p.length_m = cli::number(value(), a, 0.1, 20000.0, "m", usage);
    } else if (a == "--elements") {
      p.elements = cli::integer(value(), a, 1, 1000, usage);
    } else if (a == "--grading") {
      p.element_grading = cli::number(value(), a, 1.0, 100.0, "", usage);
    } else if (a == "--sag") {
      p.sag_refinement = cli::number(value(), a, 1.0, 100.0, "", usage);
    } else if (a == "--adaptive") {
      const std::string m = value();
      if (m != "on" && m != "off") usage("--adaptive must be on or off, got '" + m + "'");
      p.adaptive_mesh = m == "on";
    } else if (a == "--ref-elements") {
      p.adaptive_reference_elements = cli::integer(value(), a, 2, 200, usage);
    } else if (a == "--turn-share") {
      p.adaptive_turn_share = cli::number(value(), a, 0.0, 0.95, "", usage);
    } else if (a == "--min-element") {
      p.adaptive_min_element_m = cli::number(value(), a, 0.01, 10000.0, "m", usage);
    } else if (a == "--settle") {
      settle_s = cli::number(value(), a, 0.0, 3600.0, "s", usage);
    } else if (a == "--ends") {
      const std::string m = value();
      if (!hrov_tether::parseEndCondition(m, &p.end_condition))
        usage("--ends must be pinned or clamped, got '" + m + "'");
    } else if (a == "--strain") {
      const std::string m = value();
      if (!hrov_tether::parseAxialStrain(m, &p.axial_strain))
        usage("--strain must be engineering or green, got '" + m + "'");
    } else if (a == "--drag-law") {
      const std::string m = value();
      if (!hrov_tether::parseDragLaw(m, &p.drag_law))
        usage("--drag-law must be thesis or constant_coefficients, got '" + m + "'");
    } else if (a == "--cd-normal") {
      p.cd_normal = cli::number(value(), a, 0.0, 10.0, "", usage);
    } else if (a == "--cd-axial") {
      p.cd_axial = cli::number(value(), a, 0.0, 10.0, "", usage);
    } else if (a == "--json") {
      json = true;
    } else if (a == "--startup") {
      const std::string m = value();
      if (m != "relax" && m != "static")
        usage("--startup must be relax or static, got '" + m + "'");
      relax = m == "relax";
    } else if (a == "-h" || a == "--help") {
      std::cout << kUsage;
      return 0;
    } else
      usage("unknown argument '" + a + "'");
  }
  if (!have_anchor || !have_vehicle) usage("--anchor and --vehicle are required");
  try {
    p.validate();
  } catch (const std::exception& e) {
    usage(e.what());
  }
  hrov_tether::VehicleState v;
  v.position_ned = vehicle_pos;
  const Eigen::Vector3d d = vehicle_pos - anchor;
  v.yaw_rad = have_yaw ? yaw_deg * M_PI / 180.0
                       : (std::hypot(d.x(), d.y()) > 1e-9 ? std::atan2(d.y(), d.x()) : 0.0);
  try {
    hrov_tether::TetherCable cable(p);
    hrov_tether::StaticSolveOptions opt;
    opt.relax_current = relax;
    const auto w0 = std::chrono::steady_clock::now();
    const auto rep = cable.initialize(anchor, v, opt);
    if (json && !rep.notes.empty())
      std::fprintf(stderr, "tether_static: note: %s\n", rep.notes.c_str());
    const double solve_wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    if (settle_s > 0.0) {
      const int n = static_cast<int>(std::ceil(settle_s / 0.02));
      for (int i = 0; i < n; ++i) cable.step(v, settle_s / n);
    }
    const Eigen::Vector3d fv = cable.vehicleForceNed(), fa = cable.shipForceNed();
    // Never print a result that is not an equilibrium (or blew up while settling).
    if (!rep.converged || !cable.isFinite() || !fv.allFinite() || !fa.allFinite()) {
      std::fprintf(stderr,
                   "tether_static: no static equilibrium (residual %.3g N%s%s): no result\n",
                   rep.residual_N, rep.notes.empty() ? "" : "; ", rep.notes.c_str());
      return 1;
    }
    const Eigen::Vector3d fb = cable.vehicleWrenchBody().head<3>();
    const Eigen::Vector3d att = cable.attachmentPoint(v);
    const double vmax = cable.velocities().lpNorm<Eigen::Infinity>();
    if (json) {
      // The cable's shape, 10 points per element (TetherCable::shape), for shape comparisons.
      std::string mesh_json;
      for (const double l : cable.elementLengths())
        mesh_json += (mesh_json.empty() ? "" : ", ") + std::to_string(l);
      std::string shape_json;
      for (const Eigen::Vector3d& q : cable.shape(10))
        shape_json += (shape_json.empty() ? "" : ", ") + jsonVec(q);
      std::printf(
          "{\"vehicle_force_N\": %s, \"vehicle_tension_N\": %.6f, \"anchor_force_N\": %s, "
          "\"anchor_tension_N\": %.6f, \"lowest_z_m\": %.6f, \"vehicle_force_body_N\": %s, "
          "\"attachment_ned_m\": %s, \"yaw_deg\": %.6f, \"elements\": %d, \"newton_iterations\": "
          "%d, "
          "\"residual_N\": %.3e, \"settle_s\": %.3f, \"max_velocity\": %.3e, \"startup\": \"%s\", "
          "\"relaxation_time_s\": %.2f, \"solve_wall_s\": %.3f, \"element_grading\": %.4g, "
          "\"sag_refinement\": %.4g, "
          "\"adaptive_mesh\": %s, \"reference_tension_N\": %.6f, \"run_time_remeshes\": %d, "
          "\"mesh_imbalance\": %.4f, \"element_lengths_m\": [%s], "
          "\"ends\": \"%s\", \"strain\": \"%s\", \"drag_law\": \"%s\", \"cd_normal\": %.6g, "
          "\"cd_axial\": %.6g, \"shape_ned_m\": [%s]}\n",
          jsonVec(fv).c_str(), fv.norm(), jsonVec(fa).c_str(), fa.norm(), cable.lowestZ(),
          jsonVec(fb).c_str(), jsonVec(att).c_str(), v.yaw_rad * 180.0 / M_PI, p.elements,
          rep.newton_iterations, rep.residual_N, settle_s, vmax, relax ? "relax" : "static",
          rep.relaxation_time_s, solve_wall, p.element_grading, p.sag_refinement,
          rep.mesh_adapted ? "true" : "false", rep.reference_force_N, cable.runTimeRemeshes(),
          cable.meshImbalance(), mesh_json.c_str(), hrov_tether::toString(p.end_condition),
          hrov_tether::toString(p.axial_strain), hrov_tether::toString(p.drag_law), p.cd_normal,
          p.cd_axial, shape_json.c_str());
    } else {
      std::printf(
          "cable: L = %.2f m, %d ANCF elements (grading %.3g: %.2f .. %.2f m), current U = [%.3f "
          "%.3f %.3f] m/s\n",
          p.length_m, p.elements, p.element_grading, cable.elementLengths().front(),
          *std::max_element(cable.elementLengths().begin(), cable.elementLengths().end()),
          p.inflow_m_s.x(), p.inflow_m_s.y(), p.inflow_m_s.z());
      if (rep.mesh_adapted) {
        std::printf("adaptive mesh (reference %d elements: |F| %.4f N), element lengths:",
                    p.adaptive_reference_elements, rep.reference_force_N);
        for (const double l : cable.elementLengths()) std::printf(" %.2f", l);
        std::printf(" m\n");
      }
      std::printf("anchor      [%.3f %.3f %.3f] m NED\n", anchor.x(), anchor.y(), anchor.z());
      std::printf("attachment  [%.3f %.3f %.3f] m NED (vehicle yaw %.2f deg)\n", att.x(), att.y(),
                  att.z(), v.yaw_rad * 180.0 / M_PI);
      std::printf("static solve (%s): %d Newton iterations, residual %.2e N, %.3f s wall%s\n",
                  relax ? "relax" : "static", rep.newton_iterations, rep.residual_N, solve_wall,
                  rep.used_relaxation ? " (with dynamic relaxation)" : "");
      if (!rep.notes.empty()) std::printf("note: %s\n", rep.notes.c_str());
      if (settle_s > 0.0)
        std::printf("after %.2f s of dynamics: max |e_dot| = %.2e%s\n", settle_s, vmax,
                    cable.runTimeRemeshes() > 0 ? " (mesh moved at run time)" : "");
      std::printf("force on vehicle (NED)   [%9.4f %9.4f %9.4f] N  |F| = %.4f N\n", fv.x(), fv.y(),
                  fv.z(), fv.norm());
      std::printf("force on vehicle (body)  [%9.4f %9.4f %9.4f] N\n", fb.x(), fb.y(), fb.z());
      std::printf("force on anchor  (NED)   [%9.4f %9.4f %9.4f] N  |F| = %.4f N\n", fa.x(), fa.y(),
                  fa.z(), fa.norm());
      std::printf("lowest point of the cable: z = %.3f m\n", cable.lowestZ());
    }
  } catch (const hrov_tether::ParameterError& e) {
    usage(e.what());
  } catch (const std::exception& e) {
    return hrov_tether_cli::failure("tether_static", e);
  }
  return 0;
}
