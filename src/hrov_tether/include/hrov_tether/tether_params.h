// Parameters of the ANCF tether cable model (thesis chapter 5, section 7.1.2, section 7.1.5).
// Every default comes from Table 5.1 or section 7.1.5 unless marked as an addition of ours.
#pragma once

#include "hrov_tether/ancf.h"
#include "hrov_tether/hydrodynamics.h"

#include <Eigen/Core>

#include <stdexcept>
#include <string>
#include <vector>

namespace hrov_tether {

/// Thrown when a parameter set is inconsistent; the message names the offending field.
class ParameterError : public std::invalid_argument {
 public:
  explicit ParameterError(const std::string& what) : std::invalid_argument(what) {}
};

/// How the two cable ends are held (boundary conditions, thesis section 5.3).
///  kPinned (default, ours): only the end positions are prescribed, the end slopes r_x are free
///    coordinates: no bending moment and no axial-strain constraint at the ends, as a cable on a
///    shackle / sheave, MoorDyn's points and the elastic catenary have.
///  kClamped: (5.22) as printed, e_{0,l} = [ship, ship_slope], e_{n_e,r} = [vehicle,
///    cos psi, sin psi, 0]: position AND slope prescribed at both ends. The slope is a unit
///    vector, so besides fixing the end directions horizontally (the ship end eastward whatever
///    the bearing of the vehicle) it also fixes |r_x| = 1, i.e. zero axial strain at both ends.
///    Near taut (chord / length 0.9-1.03, strain up to 3 %) that is what over-tensioned the cable:
///    at chord / length 1.02, 6 m deep, the thesis model gave 41.6 N east, 53.4 N north, 76.1 N
///    west of the ship for MoorDyn's 40.17 N (README "Near taut"). Reading (ours): the ends are
///    held by a shackle / sheave that transmits no moment; the thesis's model stays available.
enum class EndCondition { kPinned, kClamped };

/// "pinned" / "clamped" -> EndCondition, "engineering" / "green" -> AxialStrain; false if unknown.
bool parseEndCondition(const std::string& word, EndCondition* out);
bool parseAxialStrain(const std::string& word, AxialStrain* out);
/// "thesis" / "constant_coefficients" -> DragLaw; false if unknown.
bool parseDragLaw(const std::string& word, DragLaw* out);
const char* toString(DragLaw d);
const char* toString(EndCondition c);
const char* toString(AxialStrain a);

struct TetherParams {
  // --- Cable (Table 5.1) ---
  double length_m = 100.0;            // L
  double diameter_m = 0.004;          // d_c
  double density_kg_m3 = 1273.0;      // rho_c
  double youngs_modulus_Pa = 0.16e9;  // E
  double area_m2 = 1.2566e-5;         // A
  double area_moment_m4 = 6.0e-9;     // I
  // Relative elongation at which the cable breaks (ours; Table 5.1 gives none). It bounds the
  // geometry: an anchor-to-vehicle distance above length_m * (1 + breaking_strain), the reach of
  // the stretched cable, is refused (TetherCable::initialize / connect). At 10 % the tension of
  // the straight cable is EA / 10 = 201 N, four times the 50 N emergency threshold (section 5.5).
  double breaking_strain = 0.10;
  /// length_m * (1 + breaking_strain): the farthest the cable's ends can be apart.
  double reach() const { return length_m * (1.0 + breaking_strain); }

  // --- Environment and discretisation (section 7.1.5, section 7.1.2) ---
  int elements = 6;  // n_e gradient-deficient ANCF beams
  // Element lengths (ours; the thesis uses 6 equal elements, section 7.1.2). The mesh was chosen
  // with the clamped ends of (5.22) (below); with the default pinned ends it is kept (measured
  // with current: the 2 m ends still resolve the drag-bent slack cable best, e.g. +0.3 % against
  // MoorDyn at 28.4,28.4,30 where 6 equal elements give +10.6 %, README "Near taut"). Two effects
  // set where a 100 m cable needs short cubic elements:
  //  1. the clamps of (5.22) (ship slope [0 1 0], vehicle heading): the cable bends within
  //     sqrt(EI/T) ~ 0.4-1 m of each clamp, so a long end element is held along the clamp
  //     direction over much of its length, which shortens the free cable and raises the tension;
  //  2. the sag / drag-bent turn of the slack cable between its two nearly straight legs: with
  //     the 0.2 m/s current the slack cable (e.g. vehicle 40 m north, 20 m deep) is a "V", two
  //     straight legs joined by a ~90 deg turn of ~20 m at mid-span, which two 32 m cubic
  //     elements cannot follow (the old 6:1 geometric grading, 5.3/13/31.7 m, gave +20 % there
  //     against the converged model).
  // Rule (elementLengths()): the two end elements are the shortest (1 in relative length), the
  // elements next to them (the legs) the longest (element_grading times the end ones), and from
  // there the lengths fall geometrically towards the middle to 1/sag_refinement of the legs. For
  // 6 elements with the defaults (16, 2): 2, 32, 16, 16, 32, 2 m.
  // Why these numbers: a shorter end element is more accurate at the clamps (measured: 1, 1.5,
  // 2, 3, 4 m ends monotonic with current; 2.63 m ends, grading 12, left the nearly taut
  // 90,0,10 case with current at +5.0 % of MoorDyn, 2 m ends at +4.1 %, README "Accuracy"), and
  // 2 m ends are well inside what the explicit RK2 at dt = 1 ms integrates
  // (TetherCable::checkStepStability): connected, the highest mode is 188 rad/s (w dt = 0.19)
  // and damped; disconnected, the free end element has much higher modes and is integrated
  // with dt / 2 (disconnectedSubsteps(); from 2.44 m ends on, grading 13, it grows at dt: 2.27 m
  // by e^48 per second). Undamped, the energy drift over 60 s is 4e-7 of the kinetic energy
  // (Dynamics.EnergyConservedWithoutDragAndDamping; an earlier figure of 2.9e-2 came from a
  // test initial velocity that was not smooth on graded meshes and excited the top modes).
  // The central elements half the legs: the slack cable's sag / drag-bent turn at mid-span is
  // twice as finely resolved as its nearly straight legs (sag 1.5-3 measured: all within 5 % of
  // the converged model, README "Accuracy"; the result does not hinge on the exact ratio).
  // sag_refinement = 1 gives the previous rule, a symmetric geometric progression from both ends
  // to the middle with longest / shortest = element_grading (1 = uniform L / n_e); it is also
  // used for fewer than 5 elements (no interior to refine).
  double element_grading = 16.0;
  double sag_refinement = 2.0;
  // Adaptive mesh (ours, issue 15): at start-up (initialize / connect) the static equilibrium is
  // first solved on adaptive_reference_elements equal elements; the n_e nodes are then placed so
  // that every element carries an equal share of the indicator
  //   rho(s) = (1 - adaptive_turn_share) / L + adaptive_turn_share * tau(s) / int tau ds
  // (tau = |r_x x r_xx| / |r_x|^2, the turning rate of the reference shape's tangent), with
  // no element shorter than adaptive_min_element_m (the explicit-step stability check is redone
  // for the new mesh); the reference shape is re-sampled exactly onto the new nodes (r, r_x of
  // its cubic Hermite field) and the equilibrium polished on the n_e-element mesh. The mesh
  // is then checked every adaptive_check_period_s of cable time (0 = never at run time): once
  // its worst element carries more than adaptive_remesh_ratio times the indicator share it had
  // when placed (TetherCable::meshImbalance, on the current shape), the nodes move towards the
  // equidistributing nodes of the current shape by at most adaptive_max_node_move_m per check,
  // the state re-sampled onto them each time (TetherCable::remesh; small moves because a
  // re-sampled state is not an equilibrium of the new elements). Deterministic (a function of
  // the state), and a steady cable is never remeshed. false = the fixed graded mesh above.
  bool adaptive_mesh = true;
  int adaptive_reference_elements = 24;
  double adaptive_turn_share = 0.5;
  double adaptive_min_element_m = 2.0;
  double adaptive_check_period_s = 0.05;
  double adaptive_remesh_ratio = 1.1;
  double adaptive_max_node_move_m = 0.02;     // per node and check (TetherCable::adaptAtRunTime)
  double water_density_kg_m3 = 1023.0;        // rho_w (section 5.2.2)
  double gravity_m_s2 = 9.81;                 // g (NED: +z is down)
  Eigen::Vector3d inflow_m_s{0.0, 0.2, 0.0};  // U, NED
  // Kinematic viscosity nu. The thesis prints "0.0091" without a unit (section 7.1.5); that is
  // the value of sea water in cm^2/s, i.e. 9.1e-7 m^2/s. Read in m^2/s it would put Re_n below 1
  // and the Stokes branch of (5.11) would give hundreds of newtons of drag. SI is used here.
  double kinematic_viscosity_m2_s = 9.1e-7;
  double added_mass_coefficient = 1.0;                  // C_a (5.14)
  double dt_s = 0.001;                                  // ANCF step (section 7.1.2)
  Eigen::Vector3d attachment_body_m{-0.228, 0.0, 0.0};  // r_c (5.24), body frame FRD
  Eigen::Vector3d ship_slope{0.0, 1.0, 0.0};            // r_x at the ship end (5.22), kClamped only
  EndCondition end_condition = EndCondition::kPinned;   // see EndCondition (ours; thesis: kClamped)
  AxialStrain axial_strain = AxialStrain::kEngineering;  // see AxialStrain (ours; thesis: kGreen)
  // Drag law (ours, issue 15; DragLaw in hydrodynamics.h). kThesis (default) = (5.6)-(5.12).
  // kConstantCoefficients = MoorDyn's two constants, per unit length
  //   f_D = -1/2 rho_w d_c (cd_normal |V_R,n| V_R,n + cd_axial pi |V_R,t| V_R,t),
  // to run both codes with the same physics (README "Downstream of the ship", same drag law).
  // Defaults of the constants: the perpendicular mapping at |U| = 0.2 m/s, Cd = C_d(Re_n 879)
  // f_n(pi/2) = 1.235 and CdAx = C_d(Re floor 30) f_t(0) / pi = 1.8505 x 0.02008 / pi = 0.01183
  // (moordyn_compare.py, "MD perp").
  // Bounds [0, 10] both (dimensionless; a cylinder's normal Cd is ~1-2, skin friction ~0.01).
  DragLaw drag_law = DragLaw::kThesis;
  double cd_normal = 1.235;
  double cd_axial = 0.01183;

  // --- Switches (for tests and studies; the thesis model has all of them on) ---
  bool enable_drag = true;
  bool enable_weight = true;

  // --- Additions of ours (not in the thesis) ---
  // Floor on the normal Reynolds number used in C_d (5.11). As the flow aligns with the cable
  // (eta -> 0) Re_n -> 0 and the Stokes branch makes C_d grow like 1/Re_n, so the tangential
  // part D_f f_t of (5.7) would diverge although the flow is purely tangential. Below
  // Re_n = 30 (|V_R,n| < 6.8 mm/s for this cable) the normal drag is negligible (< 2e-4 N/m), so
  // the floor only bounds the tangential term (C_d <= 1.83, skin-friction magnitude).
  // Set it to a tiny positive value for the literal formula.
  double reynolds_floor = 30.0;
  // Kelvin-Voigt axial damping: Q_damp = int beta*EA*eps_dot*S_x^T r_x dx (seconds). Any explicit
  // 2nd-order Runge-Kutta amplifies undamped oscillations (|G|^2 = 1 + (w dt)^4 / 4), and the
  // highest axial mode of the 6-element cable has w ~ 130 rad/s, so without some internal damping
  // it grows ~e^4 per minute. beta = 2e-4 s gives a damping ratio of 1.3 % on that mode
  // (5.5 % on 24 elements) and < 1e-3 % on the cable's swinging modes (w < 3 rad/s).
  // Real cables have such internal damping (MoorDyn's "BA" coefficient plays the same role).
  double axial_damping_s = 2.0e-4;
  // The added mass (5.16) depends on the cable tangent (D_n), so the total mass M + M_a must be
  // re-assembled and re-factorised as the cable moves (the structural mass (5.18) alone, C_a = 0,
  // is factorised once). Doing it every mass_refresh_steps RK2 sub-steps instead of at every force
  // evaluation halves the cost of a step; in 10 ms a tangent turns by ~1e-3 rad, so the lag
  // changes the added mass by ~1e-3 of itself. 1 = refresh at every sub-step.
  int mass_refresh_steps = 10;
  // Extra mass-proportional damping (1/s) used only by the static relaxation fallback.
  double relaxation_damping_1_s = 0.5;

  double axialStiffness() const { return youngs_modulus_Pa * area_m2; }
  double bendingStiffness() const { return youngs_modulus_Pa * area_moment_m4; }
  double massPerLength() const { return density_kg_m3 * area_m2; }
  /// Submerged weight per unit length (N/m), +z (down) when positive (5.4).
  double submergedWeightPerLength() const {
    return (density_kg_m3 - water_density_kg_m3) * gravity_m_s2 * area_m2;
  }
  /// Mean element length L / n_e.
  double elementLength() const { return length_m / elements; }
  /// Lengths of the n_e elements from the ship end (sum L), graded by element_grading and
  /// sag_refinement (see there).
  std::vector<double> elementLengths() const;

  /// Throws ParameterError naming the first invalid field.
  void validate() const;
};

}  // namespace hrov_tether
