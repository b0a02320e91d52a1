// ANCF tether cable between a fixed ship end and the vehicle (thesis chapter 5, section 7.1.2).
//
// Frames: NED ({I}, z down, gravity +z) for the cable; the vehicle body frame is FRD ({B}).
// Node j has coordinates e_j = [r_j, r_j,x] (6); node 0 is the ship end, node n_e the vehicle end.
//
// Typical use (one call per vehicle step, e.g. 20 ms = 20 cable sub-steps of 1 ms):
//   TetherCable cable(params);
//   cable.initialize(ship_ned, vehicle);          // static equilibrium, no start transient
//   loop: cable.step(vehicle_now, 0.02);          // vehicle = state at the END of the step
//         Vector6d tau_c = cable.vehicleWrenchBody();   // (5.23)-(5.24), feed into (5.25)
#pragma once

#include "hrov_common/cpu_features.h"
#include "hrov_tether/ancf.h"
#include "hrov_tether/tether_params.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/StdVector>

#include <stdexcept>
#include <string>
#include <vector>

namespace hrov_tether {

/// Thrown by TetherCable::step() (and the start-up solve) when the cable state stops being finite
/// (a numerical blow-up, e.g. an explicit step too large for the elements). The cable keeps the
/// last finite state it had before the failed call.
class NonFiniteStateError : public std::runtime_error {
 public:
  explicit NonFiniteStateError(const std::string& what) : std::runtime_error(what) {}
};

/// Thrown by TetherCable::initialize() / connect() for a geometry the cable cannot have: the
/// attachment point farther from the ship end than the stretched cable reaches
/// (TetherParams::reach()), or non-finite positions. Nothing is changed.
class GeometryError : public std::invalid_argument {
 public:
  explicit GeometryError(const std::string& what) : std::invalid_argument(what) {}
};

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// Vehicle state needed for the boundary condition (5.22): centre of gravity in NED, its NED
/// velocity, yaw psi and yaw rate (the thesis's vehicle stays level, so roll = pitch = 0).
struct VehicleState {
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  double yaw_rate_rad_s = 0.0;
};

struct StaticSolveOptions {
  double tolerance_N = 1e-6;             // max |generalized residual| at the free coordinates
  int max_newton_iterations = 200;       // per continuation stage and method
  int current_ramp_stages = 4;           // the inflow U is ramped 1/k, 2/k, ..., 1 (continuation)
  double max_relaxation_time_s = 600.0;  // fallback: damped dynamic relaxation, simulated time
  // Start-up "relax" (ours): instead of Newton continuation from the catenary guess (which
  // stalls on a slack cable clamped by (5.22), then falls back to a long physical relaxation),
  // move the cable under the static forces (weight, elasticity, drag of U on the cable at rest)
  // with mass-proportional damping until every coordinate velocity is below rest_velocity_m_s
  // (at most max_relaxation_time_s of pseudo-time), then polish with Newton.
  bool relax_current = true;
  double relax_damping_1_s = 0.4;   // 1/s, used by the relaxation only (~2x the lowest mode)
  double rest_velocity_m_s = 1e-3;  // at rest below this max |e_dot|, then Newton polishes
  double accept_residual_N = 1e-3;  // if the polish fails, the relaxed state is kept if its
                                    // residual is below this (the start transient is then tiny)
};

struct StaticSolveReport {
  bool converged = false;
  int newton_iterations = 0;
  double residual_N = 0.0;
  bool used_relaxation = false;
  double relaxation_time_s = 0.0;  // simulated time spent in damped relaxation
  bool mesh_adapted = false;       // TetherParams::adaptive_mesh: the nodes were placed adaptively
  double reference_force_N = 0.0;  // |F| at the vehicle on the adaptive reference mesh
  std::string
      notes;  // what went wrong on the way (e.g. a diverged relaxation and the fallback used)
};

struct CableEnergy {
  double kinetic_J = 0.0;    // 1/2 edot^T (M + M_a) edot
  double elastic_J = 0.0;    // int EA/2 eps^2 + EI/2 k^2 dx
  double potential_J = 0.0;  // submerged weight, -Q^hs . e
  double total() const { return kinetic_J + elastic_J + potential_J; }
};

class TetherCable {
 public:
  /// Validates the parameters (throws ParameterError) and precomputes the mass matrix (5.18),
  /// (5.21) and the weight vector (5.4).
  explicit TetherCable(const TetherParams& params);

  const TetherParams& params() const { return p_; }
  int numElements() const { return ne_; }
  int numNodes() const { return ne_ + 1; }
  int numCoordinates() const { return 6 * (ne_ + 1); }

  /// Attachment point of the cable on the vehicle, NED: p + R_z(psi) r_c.
  Eigen::Vector3d attachmentPoint(const VehicleState& v) const;

  /// Sets the ship end and the vehicle, connects the cable, solves the static equilibrium for this
  /// geometry (with the inflow U) and puts the cable at rest there, time = 0.
  /// Throws GeometryError (state unchanged) if the ends are farther apart than
  /// TetherParams::reach(), std::runtime_error if no equilibrium is found.
  StaticSolveReport initialize(const Eigen::Vector3d& ship_ned, const VehicleState& vehicle,
                               const StaticSolveOptions& opt = StaticSolveOptions());
  /// The geometric checks of initialize() alone, without solving (throws GeometryError or
  /// std::invalid_argument as it does): a caller that solves later can refuse a bad geometry at
  /// once.
  void checkStart(const Eigen::Vector3d& ship_ned, const VehicleState& vehicle) const;

  /// Advances the cable by duration_s (>0) in ceil(duration_s / dt) equal RK2 sub-steps. `vehicle`
  /// is the vehicle state at the end of the interval; the vehicle end is interpolated between the
  /// previous state and this one (cubic Hermite in position and yaw, so positions, velocities and
  /// accelerations of the prescribed coordinates are consistent). Ignored while disconnected.
  void step(const VehicleState& vehicle, double duration_s);

  /// Disconnect: the vehicle end node becomes free (the cable keeps being simulated hanging from
  /// the ship, so its shape can still be shown) and the force on the vehicle is exactly zero.
  void disconnect();
  /// Reconnect to the vehicle: re-solves the static equilibrium for the new geometry (a cable
  /// end cannot jump to the vehicle), like initialize() but keeping the clock.
  StaticSolveReport connect(const VehicleState& vehicle,
                            const StaticSolveOptions& opt = StaticSolveOptions());
  bool connected() const { return connected_; }

  /// Force of the cable on the vehicle, NED (the tension T_c of (5.23)), from the last element:
  /// reaction at the prescribed position coordinates of node n_e, F = Q_p - (M ë)_p. Exactly zero
  /// when disconnected. Updated at the end of every step() and by initialize()/connect().
  const Eigen::Vector3d& vehicleForceNed() const { return f_vehicle_; }
  /// Force of the cable on the ship (first element), NED.
  const Eigen::Vector3d& shipForceNed() const { return f_ship_; }
  /// (5.23)-(5.25): [F_c; r_c x F_c] in the body frame for the vehicle's last yaw (level vehicle).
  Vector6d vehicleWrenchBody() const;
  /// Same with a full attitude R_ib (body to NED), for a non-level vehicle.
  Vector6d vehicleWrenchBody(const Eigen::Matrix3d& R_ib) const;

  /// Changes the water inflow U (NED, m/s) from now on (e.g. to follow the simulator's current).
  void setInflow(const Eigen::Vector3d& u);

  double time() const { return t_; }
  const Eigen::VectorXd& coordinates() const { return e_; }
  const Eigen::VectorXd& velocities() const { return v_; }
  /// Replaces the state (sizes must be numCoordinates()); prescribed coordinates are then reset
  /// to the boundary conditions. Recomputes the end forces.
  void setState(const Eigen::VectorXd& e, const Eigen::VectorXd& edot);

  /// Point on the centre line at unstretched arc length s in [0, L] (5.1).
  Eigen::Vector3d positionAt(double s) const;
  /// points_per_element samples per element plus the last node (for markers / plots).
  std::vector<Eigen::Vector3d> shape(int points_per_element = 10) const;
  /// Deepest point of the cable (largest NED z), sampled 50 times per element.
  double lowestZ() const;
  CableEnergy energy() const;
  bool isFinite() const;

  /// Total generalized force Q = Q^hs + Q^d - Q^e (without the added-mass term) at (e, edot),
  /// with the inflow scaled by inflow_scale. Exposed for tests and the static solver.
  void generalizedForces(const Eigen::VectorXd& e, const Eigen::VectorXd& edot, double inflow_scale,
                         Eigen::VectorXd* Q) const;
  /// Scalar structural mass matrix (5.18) of element i (the 12x12 one is this (x) I3).
  const Matrix4d& scalarElementMass(int i = 0) const { return el_.at(i).m0; }
  /// Upper bound of the cable's natural frequencies (shortest element, rad/s) and the largest
  /// per-second growth rate the explicit RK2 step gives any mode up to it (1/s; the constructor
  /// refuses parameters where it exceeds 1/s).
  double highestFrequency() const { return max_frequency_rad_s_; }
  double stepGrowthRate() const { return max_growth_1_s_; }
  /// The disconnected cable (vehicle end node free, hanging from the ship) has higher modes (the
  /// free end element): it is integrated with dt_s / disconnectedSubsteps(), the smallest power
  /// of two (<= 16) for which its growth rate is below 1/s too (the constructor refuses a mesh
  /// that needs more). disconnectedStepGrowthRate(): at that step; ...AtDt(): at dt_s itself.
  int disconnectedSubsteps() const { return free_substeps_; }
  double disconnectedStepGrowthRate() const { return max_growth_free_1_s_; }
  double disconnectedStepGrowthRateAtDt() const { return max_growth_free_dt_1_s_; }
  /// Element lengths from the ship end (TetherParams::elementLengths(), or the adaptive mesh).
  const std::vector<double>& elementLengths() const { return len_; }
  /// Unstretched arc lengths of the n_e + 1 nodes (0 .. L).
  const std::vector<double>& nodeArcLengths() const { return s_node_; }
  /// Moves the nodes to the arc lengths s_nodes (n_e + 1 values, 0 .. length_m, increasing; throws
  /// std::invalid_argument otherwise): the nodal coordinates and rates are those of the current
  /// cubic Hermite field at the new nodes (the shape is kept where the new elements can represent
  /// it, exactly where it is cubic), the mass, weight and stability tables are rebuilt. Returns
  /// false (nothing changed) if the explicit step could not integrate the new elements.
  bool remesh(const std::vector<double>& s_nodes);
  /// Adaptive mesh (TetherParams::adaptive_mesh): the largest share of the mesh indicator carried
  /// by one element over the mean share (1 = equidistributed for the current shape), and how
  /// many times the mesh was moved at run time since construction.
  double meshImbalance() const;
  int runTimeRemeshes() const { return remesh_count_; }

 private:
  struct EndKinematics {
    Vector6d e = Vector6d::Zero(), v = Vector6d::Zero(), a = Vector6d::Zero();
  };
  EndKinematics shipEnd() const;
  EndKinematics vehicleEnd(const VehicleState& v) const;
  EndKinematics interpolateEnd(const EndKinematics& ka, const EndKinematics& kb,
                               const VehicleState& a, const VehicleState& b, double T,
                               double tau) const;
  void applyBoundary(Eigen::VectorXd* e, Eigen::VectorXd* v, const EndKinematics& end) const;
  void assembleMass(const Eigen::VectorXd& e);
  // Q of (5.20) without the added-mass term. drag_at_rest: the drag is that of the inflow on the
  // cable at rest (static forces); the internal (Kelvin-Voigt) damping still uses edot.
  void forces(const Eigen::VectorXd& e, const Eigen::VectorXd& edot, double inflow_scale,
              bool drag_at_rest, Eigen::VectorXd* Q) const;
  void computeAcceleration(const Eigen::VectorXd& e, const Eigen::VectorXd& v,
                           const EndKinematics& end, double extra_damping, Eigen::VectorXd* a);
  // The baseline and AVX2 builds of forces and computeAcceleration (one body each, forcesT and
  // accelerationT, flattened into each build); the two functions above pick one build, chosen
  // once when the library is loaded (src/core/cpu_dispatch.h).
  template <bool kAvx2>
  void forcesT(const Eigen::VectorXd& e, const Eigen::VectorXd& edot, double inflow_scale,
               bool drag_at_rest, Eigen::VectorXd* Q) const;
  void forcesBaseline(const Eigen::VectorXd& e, const Eigen::VectorXd& edot, double inflow_scale,
                      bool drag_at_rest, Eigen::VectorXd* Q) const;
  HROV_TARGET_AVX2 void forcesAvx2(const Eigen::VectorXd& e, const Eigen::VectorXd& edot,
                                   double inflow_scale, bool drag_at_rest,
                                   Eigen::VectorXd* Q) const;
  template <bool kAvx2>
  void accelerationT(const Eigen::VectorXd& e, const Eigen::VectorXd& v, const EndKinematics& end,
                     double extra_damping, Eigen::VectorXd* a);
  void computeAccelerationBaseline(const Eigen::VectorXd& e, const Eigen::VectorXd& v,
                                   const EndKinematics& end, double extra_damping,
                                   Eigen::VectorXd* a);
  HROV_TARGET_AVX2 void computeAccelerationAvx2(const Eigen::VectorXd& e, const Eigen::VectorXd& v,
                                                const EndKinematics& end, double extra_damping,
                                                Eigen::VectorXd* a);
  void updateEndForces(const EndKinematics& end);
  void rk2Step(double h, const EndKinematics& mid, const EndKinematics& end, double extra_damping);
  StaticSolveReport solveStatic(const StaticSolveOptions& opt);
  bool solveRelaxed(const StaticSolveOptions& opt, StaticSolveReport* rep);
  double relax(double damping, double rest_velocity, double max_time_s);
  bool newton(double inflow_scale, const StaticSolveOptions& opt, StaticSolveReport* rep, bool ptc);
  void staticResidual(const Eigen::VectorXd& e, double inflow_scale, Eigen::VectorXd* r);
  void initialGuess();
  void buildMesh(const std::vector<double>& lengths, bool small_move = false);
  bool remeshTo(const std::vector<double>& s_nodes, bool small_move);
  static constexpr double kStableLengthChange = 0.02;  // see buildMesh
  std::vector<double> verified_len_;  // element lengths at the last full stability check
  void fieldAt(double s, Eigen::Vector3d* r, Eigen::Vector3d* rx, Eigen::Vector3d* rd,
               Eigen::Vector3d* rxd) const;
  static constexpr int kIndicatorPoints = 16;  // indicator samples per element
  void indicatorDensity(const TetherCable& src, std::vector<double>* ds,
                        std::vector<double>* rho) const;
  std::vector<double> adaptiveNodes(const TetherCable& reference) const;
  void adaptAtRunTime();
  bool solveAdaptive(const StaticSolveOptions& opt, StaticSolveReport* rep);
  // Nodes whose block enters the solve of (5.20): all but the fully prescribed end nodes. A
  // pinned end node is in it with its position rows prescribed (see assembleMass).
  bool pinned() const { return p_.end_condition == EndCondition::kPinned; }
  int firstFree() const { return pinned() ? 0 : 1; }
  int lastFree() const { return connected_ && !pinned() ? ne_ - 1 : ne_; }
  // Node k's block is in the solve but its position coordinates are prescribed.
  bool positionPrescribed(int k) const { return pinned() && (k == 0 || (k == ne_ && connected_)); }
  // Global indices of the free coordinates (the unknowns of the statics and of (5.20)).
  std::vector<int> freeCoordinates() const;
  int elementAt(double s) const;
  void checkStepStability();
  void checkReach(const Eigen::Vector3d& ship, const VehicleState& vehicle, const char* who) const;

  // Per-element tables, precomputed once (section 7.1.2: 5 Gauss points for (5.4), (5.13),
  // (5.16) and the axial part of (5.3), 3 for its bending part): shape functions (5.2) and
  // their derivatives at the Gauss points as columns, and the weighted transposes used to
  // integrate point loads back onto the 12 coordinates, so that one element's generalized
  // force is a few fixed-size products.
  struct ElementKernel {
    double l = 0.0;
    ElementQuadrature q5, q3;
    Eigen::Matrix<double, 4, 5> S5, SX5;      // s(x_p), s_x(x_p) at the 5 points
    Eigen::Matrix<double, 4, 3> SX3, SXX3;    // s_x, s_xx at the 3 points
    Eigen::Matrix<double, 5, 4> WS5t, WSX5t;  // w_p s(x_p)^T, w_p s_x(x_p)^T
    Eigen::Matrix<double, 3, 4> WSX3t, WSXX3t;
    Matrix4d m0;   // structural scalar mass (5.18)
    Matrix4d ma0;  // rho_w A C_a int s s^T dx: isotropic part of the added mass (5.16)
    EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  };

  TetherParams p_;
  int ne_;
  std::vector<double> len_;     // element lengths
  std::vector<double> s_node_;  // unstretched arc length of node j, s_node_[ne_] = L
  std::vector<ElementKernel, Eigen::aligned_allocator<ElementKernel>> el_;
  double max_frequency_rad_s_ = 0.0, max_growth_1_s_ = 0.0, max_growth_free_1_s_ = 0.0,
         max_growth_free_dt_1_s_ = 0.0;
  static constexpr int kMaxFreeSubsteps = 16;
  int free_substeps_ = 1;
  double cd_floor_ = 0.0;            // C_d(reynolds_floor) of (5.11)
  double imbalance_baseline_ = 1.0;  // meshImbalance() when the mesh was placed
  double next_check_t_ = 0.0;        // next run-time mesh check (adaptive_check_period_s)
  int remesh_count_ = 0;             // node moves (remesh() calls) at run time
  bool adapting_ = false;            // run time: moving towards the equidistributing nodes
  bool mass_constant_;               // C_a == 0: mass factorised once and reused
  bool mass_factored_ = false;
  int evals_since_mass_ = 0;
  Eigen::VectorXd qhs_;  // (5.4), precomputed

  Eigen::VectorXd e_, v_, a_;
  Eigen::VectorXd eh_, vh_, a1_, q_, zero_;  // work buffers, allocated once
  Eigen::VectorXd e_save_, v_save_;
  // Drag law inputs [r_x (x,y,z); V_R (x,y,z)] and outputs f_D (x,y,z) at the 5 n_e Gauss points,
  // structure of arrays (see dragForceBatch).
  mutable std::vector<double> drag_in_, drag_out_;  // state before a step() (restored on a blow-up)
  bool relax_static_ = false;  // relaxation: forces of the statics (see solveRelaxed)
  std::vector<Matrix6d, Eigen::aligned_allocator<Matrix6d>> diag_, off_;  // off_[k] = M(k,k+1)
  // Block-tridiagonal Cholesky M_ff = L L^T of the free coordinates: lsub_[k] = L(k+1,k) and
  // linv_[k] = L(k,k)^-1 (lower triangular), so that a solve is only 6x6 matrix-vector products.
  std::vector<Matrix6d, Eigen::aligned_allocator<Matrix6d>> lsub_, linv_;

  Eigen::Vector3d ship_ = Eigen::Vector3d::Zero();
  VehicleState vehicle_;
  EndKinematics end_now_;
  bool connected_ = true;
  bool initialized_ = false;
  double t_ = 0.0;
  Eigen::Vector3d f_vehicle_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_ship_ = Eigen::Vector3d::Zero();
};

}  // namespace hrov_tether
