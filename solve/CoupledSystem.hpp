#pragma once
// The coupled rigid + flexible equations of motion, zero G (FORMULATION.md; docs/theory.md
// "Coupled equations of motion"; report eq. 1-15, Figures 3 and 5).
//
// Coordinates q and speeds u (eq. 15, with a quaternion instead of Euler angles):
//   q = [R_o (3, N), quaternion (w x y z, S -> N, 4), xi_s, {theta_J, xi_J} ...]
//   u = [v_o (3, N),  omega_o (3, S),                 xi_s', {theta_J', xi_J'} ...]
// so every entry after the attitude has offset(q) = offset(u) + 1.
//
// The kinetic energy is T = 1/2 u^T M(theta) u (station axes for v inside), summed from the
// invariants of each body (solve/AppendageInvariants.hpp): appendage J's frame A_J = C_SJ
// C_J(theta) moves with z_J = [a; b; xi_J'] = Z_J(theta) u,
//   a = A^T (v_S + omega x h_J + Phi_t(g_J) xi_s'),  b = A^T (omega + Phi_r(g_J) xi_s') + G theta',
// and M = M_station + sum Z_J^T Mz_J Z_J (Figure 3: never a loop over mass points). The equations
// are Lagrange's (Boltzmann-Hamel for v, omega):
//   M u' = f_ext + f_control - f_vel(q, u) - K q_e - D u_e,
//   f_vel = M' u - dT/dtheta (hinge rows) + [omega x p_v; omega x p_w + v_S x p_v] (rigid rows),
// with p = M u. This is the report's level (invariants at the undeformed geometry, [G] and [B]
// of eq. 9 absent); it conserves energy, linear momentum and angular momentum exactly.
// With motionDependentTerms the appendage modal rows gain eq. 12's [G] xi and [B] xi' terms
// (centrifugal softening and Coriolis coupling from the appendage's angular velocity b) and
// their zeroth-order counterpart, the inertial load of the undeformed positions,
// Psi^T M (b~ a + b~ b~ rho). With spinStiffening (needs motionDependentTerms) they also gain
// the geometric stiffness of the inertial loads, sum_p lambda_p K_hat_p xi, from the component's
// unit-load invariants (synth/GeometricStiffnessInvariants.hpp): lambda = (frame acceleration,
// angular acceleration, b_j b_k); the accelerations are those of the same evaluation solved
// without their own stiffening term, then the accelerations are solved once more (explicit, no
// loop: the error is second order in xi). docs/theory.md "Spin stiffening".
//
// M(theta) is never refactorised in derivatives(). All of its hinge-angle dependence is in a
// small block per hinged appendage: with w_J = E_J u = [B_J u_S; theta_J'; xi_J'] (E_J constant)
// and T_J(theta) = [R^T, [0; G], 0; 0, 0, I] (R = diag(A, A)),
//   M(theta) = M_c + sum_J E_J^T dQ_J(theta) E_J,  dQ_J = T_J^T Mz_J T_J - (same at theta = 0),
// where M_c = M(0) (station, fixed appendages, modal blocks: constant) is factorised and inverted
// once by the constructor, with H = M_c^-1 E^T and C = E M_c^-1 E^T. Each evaluation forms the
// dQ_J (6 + nh + n square) and solves by Woodbury, u' = M_c^-1 r - H (I + dQ C)^-1 dQ E M_c^-1 r,
// the capacitance I + dQ C (sum over hinged appendages of 6 + nh + n) by the LU of a nearby
// configuration and iterative refinement to round-off (the LU renewed when refinement slows,
// singularity checked at every renewal). With no hinged
// appendage M is constant and u' = M_c^-1 r. (If M(0) is singular the constructor keeps the
// direct path: M rebuilt and factorised by an in-place Cholesky, Eigen::LLT<Ref>.) All storage is
// allocated by the constructor: derivatives() allocates nothing (tests/solve/CoupledSystemTest.cpp
// counts malloc calls to check it).

#include "solve/AppendageInvariants.hpp"
#include "solve/ForceHistory.hpp"
#include "synth/LinearAssembly.hpp"

#include <Eigen/Dense>
#include <array>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexdyn::solve {

/// Bad coupled-system input (sizes, axes, grids).
class CoupledSystemError : public std::invalid_argument {
public:
  explicit CoupledSystemError(const std::string& what) : std::invalid_argument(what) {}
};

/// The points of an appendage outboard of a section cut, and the cut's location (a grid).
struct SectionCut {
  std::string name;
  std::int64_t grid = 0;
  std::vector<std::int64_t> outboard;
};

/// Appendage input: the linear assembly's model plus hinge axes (0-3, unit, attachment frame),
/// damping override and section cuts.
struct AppendageInput {
  synth::AppendageModel model;
  std::vector<Eigen::Vector3d> hingeAxes;
  std::optional<Eigen::VectorXd> damping; // g per retained mode
  std::vector<SectionCut> cuts;
};

/// A force and torque at a station grid (flexible station) or station point (rigid station),
/// scaled by a history: F(t) = history(t) force, T(t) = history(t) torque.
struct StationForce {
  std::optional<std::int64_t> grid;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  bool inertialAxes = false; // force and torque given in N (else in S)
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  ForceHistory history;
};

struct CoupledOptions {
  bool motionDependentTerms = false; // eq. 9/12 [G], [B] on appendage modes
  bool spinStiffening = false;       // sum lambda_p K_hat_p xi (needs motionDependentTerms)
  std::optional<Eigen::VectorXd> stationDamping; // g per retained station mode
};

/// Numerical outcome of an evaluation.
enum class EvaluationStatus { Ok, SingularMass, NonFinite };

/// Load in S axes (moment about the interface point).
struct Wrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
};

/// The force and torque of `f` at time t in S axes (rotated by C_0^T when given in N).
Wrench appliedWrench(const StationForce& f, double t, const Eigen::Matrix3d& C0);

/// Everything the outputs need at one time.
struct Snapshot {
  Eigen::VectorXd acceleration;              // u' (v_o' in N)
  std::vector<Wrench> modalAcceleration;     // per appendage, S axes (Figure 5)
  std::vector<Wrench> modalDisplacement;     // per appendage, S axes
  std::vector<std::vector<Wrench>> sections; // per appendage and cut, appendage axes, about the cut
  std::vector<std::vector<Wrench>> sectionsModalDisplacement; // the same by modal displacement
  std::vector<Wrench> forces;                                 // each StationForce at t, S axes
  std::vector<Eigen::VectorXd> hingeTorques;                  // per appendage
  Eigen::Vector3d controlTorque = Eigen::Vector3d::Zero();    // control systems' on the station, S
  std::vector<Eigen::VectorXd> controlSignals; // per control system (solve/ControlLoop.hpp)
};

/// Where a sensor or an actuator sits on the station: its position (S) and the retained station
/// modes' translations (rows 0-2) and rotations (rows 3-5) there (6 x ns; 0 columns if rigid).
struct StationPoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::MatrixXd shapes;
};

class CoupledSystem {
public:
  /// Throws CoupledSystemError (and synth::AssemblyError from the invariants) for bad input.
  CoupledSystem(synth::StationModel station, std::vector<AppendageInput> appendages,
                std::vector<StationForce> forces, std::vector<std::vector<ForceHistory>> hinge,
                CoupledOptions options = {});
  CoupledSystem(const CoupledSystem&) = delete; // llt_ refers to F_'s storage
  CoupledSystem& operator=(const CoupledSystem&) = delete;

  Eigen::Index nq() const { return nq_; }
  Eigen::Index nu() const { return nu_; }
  Eigen::Index stateSize() const { return nq_ + nu_; }
  Eigen::Index stationModeCount() const { return ns_; }
  std::size_t appendageCount() const { return parts_.size(); }
  const std::string& appendageName(std::size_t j) const { return parts_.at(j).name; }
  Eigen::Index hingeOffset(std::size_t j) const { return parts_.at(j).hU; } // in u
  Eigen::Index hingeCount(std::size_t j) const { return parts_.at(j).nh; }
  Eigen::Index modeOffset(std::size_t j) const { return parts_.at(j).mU; } // in u
  /// Hinge axis k of appendage j (unit, attachment frame) and C_SJ.
  const Eigen::Vector3d& hingeAxis(std::size_t j, Eigen::Index k) const {
    return parts_.at(j).axes.at(static_cast<std::size_t>(k));
  }
  const Eigen::Matrix3d& appendageOrientation(std::size_t j) const { return parts_.at(j).Csj; }
  Eigen::Index modeCount(std::size_t j) const { return parts_.at(j).n; }
  const std::vector<SectionCut>& cuts(std::size_t j) const { return parts_.at(j).cuts; }
  const std::string& stationName() const { return stationName_; }
  const std::vector<std::int64_t>& stationModes() const { return stationModes_; }
  const std::vector<std::int64_t>& appendageModes(std::size_t j) const {
    return parts_.at(j).modes;
  }
  std::size_t forceCount() const { return forces_.size(); }
  /// Times at which an applied force or a hinge torque jumps (steps), sorted, without repeats.
  std::vector<double> forceJumps() const;
  /// Times at which an applied force or a hinge torque, or its slope, is discontinuous
  /// (ForceHistory::breakpoints), sorted, without repeats.
  std::vector<double> forceBreakpoints() const;
  /// A station grid (flexible station) or point (rigid station, S) as a StationPoint; `who`
  /// names the user of it in the CoupledSystemError for an unknown grid or a missing one.
  StationPoint stationPoint(std::optional<std::int64_t> grid, const Eigen::Vector3d& point,
                            const std::string& who) const;
  /// Generalized forces of the control systems, one per speed (v rows in S axes, moments about
  /// O_S), added to the right-hand side of every evaluation until changed; zero at first.
  Eigen::VectorXd& controlForce() { return control_; }
  /// Adds a force f and a moment m (S axes) acting at `at` to the generalized forces g:
  /// f, h x f + m, Phi_t^T f + Phi_r^T m.
  static void addWrench(const StationPoint& at, const Eigen::Vector3d& f, const Eigen::Vector3d& m,
                        Eigen::VectorXd& g);
  /// Holds hinge k of appendage j at rest relative to the station by a constraint (theta_k'' = 0
  /// by a Lagrange multiplier: the held torque), or releases it. Its speed should be zero when
  /// held. Allocates: call at mode changes, not in evaluations.
  void holdHinge(std::size_t j, Eigen::Index k, bool held);
  bool hingeHeld(std::size_t j, Eigen::Index k) const;
  /// The constraint torque on held hinge k of appendage j at the last evaluation (on the
  /// appendage, in the sense of theta); 0 if it is not held.
  double holdingTorque(std::size_t j, Eigen::Index k) const;
  /// Sets that torque as a checkpoint saved it (the sensors read it before the next evaluation
  /// computes it); CoupledSystemError if the hinge is not held.
  void restoreHoldingTorque(std::size_t j, Eigen::Index k, double torque);
  /// Rigid speeds held at zero (the station's rigid_dofs / planar mask), 0..5.
  bool rigidLocked(int axis) const { return locked_[static_cast<std::size_t>(axis)]; }

  /// The state at rest with identity attitude; callers then set entries.
  Eigen::VectorXd restState() const;

  /// y' = F(t, y); returns the status (no heap allocation). ydot is left unchanged on failure.
  EvaluationStatus derivatives(double t, const double* y, double* ydot);
  /// Keeps the last factorised mass matrix (report: update every k steps) while frozen.
  void freezeMass(bool frozen) { frozen_ = frozen; }
  /// What evaluations depend on besides their arguments: the capacitance factor of a nearby
  /// configuration (the top of this file), factorStateSize() values that saveFactor appends and
  /// restoreFactor reads back, the factor formed again bit for bit (none without a hinged
  /// appendage). For checkpoints (NewmarkIntegrator::save).
  std::size_t factorStateSize() const;
  void saveFactor(std::vector<double>& out) const;
  void restoreFactor(const double* at);

  /// Accelerations and loads at (t, y). Returns the status.
  EvaluationStatus snapshot(double t, const Eigen::VectorXd& y, Snapshot& out);

  /// Mass matrix in the speeds u as FORMULATION.md writes it (v_o in N), at y.
  Eigen::MatrixXd massMatrix(const Eigen::VectorXd& y);
  /// The same into out (nu x nu, sized by the caller): no heap allocation.
  void massMatrix(const double* y, Eigen::MatrixXd& out);
  /// Modal stiffness and viscous damping per speed (K_i q_(i+1), D_i u_i; zero for the rigid
  /// and hinge speeds): the linear part of the forces, for an implicit integrator's matrix.
  Eigen::VectorXd speedStiffness() const;
  Eigen::VectorXd speedDamping() const;
  /// Kinetic plus modal strain energy (FORMULATION.md "Invariants").
  double energy(const Eigen::VectorXd& y);
  /// Total linear momentum sum m r' in N.
  Eigen::Vector3d linearMomentum(const Eigen::VectorXd& y);
  /// Angular momentum about the point c (N) of every mass point and rotary inertia, with the
  /// lever arms at the undeformed positions (the model's level of approximation).
  Eigen::Vector3d angularMomentum(const Eigen::VectorXd& y, const Eigen::Vector3d& c);
  /// The three of them at once (one M(q)), angular momentum about the centre of mass.
  struct Invariants {
    double energy = 0;
    Eigen::Vector3d linearMomentum, angularMomentumCm;
  };
  Invariants invariants(const Eigen::VectorXd& y);
  /// Total mass and centre of mass (N, undeformed geometry).
  double totalMass() const { return totalMass_; }
  Eigen::Vector3d centreOfMass(const Eigen::VectorXd& y);
  /// Unit-quaternion DCM C_0 (S -> N, eq. 4) of the state's attitude.
  static Eigen::Matrix3d attitude(const double* y);

private:
  /// A load's terms of first order in xi (motion-dependent terms) for a set of points (the
  /// appendage, or a cut's outboard points; M_p their rows of M): D^T M_p e~_a Psi (6 x n,
  /// a = x, y, z: momentum of b x w) and h_kc = sum_g Psi_k,g x (M_p D_c)_g (3 x 6n: the moment
  /// arm w of the rigid velocity's momentum).
  struct FirstOrderMomentum {
    std::array<Eigen::MatrixXd, 3> cross;
    Eigen::MatrixXd arm;
  };
  struct Part {
    std::string name;
    std::vector<std::int64_t> modes;
    Eigen::Index n = 0, nh = 0, hU = 0, mU = 0;
    Eigen::Vector3d h = Eigen::Vector3d::Zero(); // attachment point, S
    Eigen::Matrix3d Csj = Eigen::Matrix3d::Identity();
    std::vector<Eigen::Vector3d> axes;
    BodyInvariants inv;
    Matrix6d Mrr;         // rigid block of Mz
    Eigen::MatrixXd Lm;   // n x 6
    Eigen::VectorXd K, D; // modal stiffness and viscous damping
    Eigen::MatrixXd B;    // 6 x (6 + ns): interface motion of the station speeds
    std::vector<BodyInvariants> cutInv;
    std::vector<Eigen::Vector3d> cutPoint; // appendage axes, from the interface
    std::vector<SectionCut> cuts;
    std::vector<ForceHistory> torque; // per hinge axis
    // [G], [B] invariants: sum m Psi^T e~_a Psi (3), sum m Psi^T e~_a e~_b Psi (9), n x n.
    std::vector<Eigen::MatrixXd> gyro, centrifugal;
    FirstOrderMomentum momentum;                 // of the whole appendage
    std::vector<FirstOrderMomentum> cutMomentum; // of each cut's outboard points
    // Inertial load of the undeformed positions per b_j b_k (n x 6, loads 6..11 of
    // synth::GeometricStiffness) and the 12 geometric-stiffness invariants (spinStiffening).
    Eigen::MatrixXd fc;
    std::vector<Eigen::MatrixXd> kg;
    std::vector<Eigen::MatrixXd> kgReaction; // 6 x n per load: the tension's clamp reaction
    Eigen::VectorXd kgXi;                    // work: K_hat_p xi
    // Work storage (sized once).
    Eigen::Matrix3d A;             // A_J = C_SJ C_J(theta), appendage -> S
    Eigen::Matrix<double, 3, 3> g; // hinge axes in appendage axes (columns, nh used)
    Eigen::Vector3d Omega, Gdot;   // G theta', G' theta'
    Eigen::MatrixXd W, X, Y;       // A^T B (6 x S), Mrr W, Lm W (addAppendageMass)
    Vector6d z, p, zdv;            // [a; b], [f; tau], (Z' u)_ab
    // Woodbury form (hinged parts): rows of E, Q(theta) = T^T Mz T and Q(0).
    Eigen::Index wRow = 0, nw = 0;
    Eigen::MatrixXd Q, Q0;
  };

  void kinematics(Part& p, const double* q, const double* u);
  /// W x = [A^T (B x)_t; A^T (B x)_r]: the interface motion of the station speeds x (first S).
  Vector6d interfaceMotion(const Part& p, const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// C_0, the S-frame speeds uS_ and the kinematics of every part at y.
  void kinematicsAll(const double* y);
  /// w = E x, part by part (B_J and selections; E is mostly zeros and ones).
  void applyE(const Eigen::VectorXd& x, Eigen::VectorXd& w) const;
  /// s = dQ w, block by block.
  void applyBlocks(const Eigen::VectorXd& w, Eigen::VectorXd& s) const;
  void addAppendageMass(const Part& p, Eigen::MatrixXd& M) const;
  /// With M_, uS_ and C0_ at y (massAt): kinetic plus strain energy, angular momentum about c.
  double energyOfMass(const Eigen::VectorXd& y) const;
  Eigen::Vector3d angularMomentumOfMass(const Eigen::VectorXd& y, const Eigen::Vector3d& c) const;
  /// Q = T^T Mz T of a hinged part at its current kinematics (w_J coordinates).
  void hingeBlock(Part& p) const;
  /// Sets up the Woodbury form (M_c, E, H, C) at the rest state; false if M(0) is singular.
  bool setUpLowRank();
  /// "station core rz", "array_1 hinge 2", "array_1 mode 3": speed i for messages.
  std::string speedName(Eigen::Index i) const;
  /// dQ(theta) (unless frozen), and the factor of the capacitance I + dQ C when it has none or
  /// the factor has gone stale.
  EvaluationStatus prepareLowRank(const double* y, bool allowFrozen);
  /// LU of I + dQ C at the current dQ; SingularMass if a pivot vanishes.
  EvaluationStatus factorCapacitance();
  /// The LU of Cap_ as it is.
  EvaluationStatus luCapacitance();
  /// x = (I + dQ C)^-1 s by the factor and iterative refinement (no heap allocation).
  EvaluationStatus solveCapacitance(const Eigen::VectorXd& s, Eigen::VectorXd& x);
  /// C_0, S-frame speeds, kinematics of every part and (unless frozen) M and its factor.
  EvaluationStatus prepare(const double* y, bool allowFrozen);
  /// M_ = M(q) at the kinematics of kinematicsAll (station-axes speeds).
  void buildMass();
  /// Kinematics and M_ at y, without a factorisation (the invariants and massMatrix).
  void massAt(const double* y);
  /// u_S' for (t, y) into udS_.
  EvaluationStatus evaluate(double t, const double* y);
  /// udS_ = M^-1 rhs_ (locked rows of rhs_ zeroed first), by Woodbury or the direct factor, then
  /// the held hinges' constraint torques added so that their accelerations are zero.
  EvaluationStatus solveAccelerations();
  /// out = M^-1 r (r's locked rows zero) by Woodbury or the direct factor.
  EvaluationStatus solveMass(const Eigen::VectorXd& r, Eigen::VectorXd& out);
  /// The acceleration part of the spin stiffening, -sum_{p<6} lambda_p K_hat_p xi, into rhs_
  /// from the accelerations udS_ of the first solve (y: the state).
  void addAccelerationStiffening(const double* y);
  /// Inertial wrench -[F; T] (appendage axes, about the interface) of the points in `inv`.
  /// With the motion-dependent terms on, `m` gives their first-order terms for those points.
  Wrench modalAcceleration(const Part& p, const BodyInvariants& inv, const FirstOrderMomentum* m,
                           const double* y) const;
  /// The FirstOrderMomentum of the points whose rows of M are Mp (shapes Psi, e~_a Psi in EP, D
  /// the rigid-body vectors about the interface).
  static FirstOrderMomentum firstOrderMomentum(const synth::ComponentModes& c,
                                               const Eigen::SparseMatrix<double>& Mp,
                                               const Eigen::MatrixXd& Psi,
                                               const std::array<Eigen::MatrixXd, 3>& EP,
                                               const Eigen::MatrixXd& D);
  /// ForceHistory::jumps or ForceHistory::breakpoints.
  using HistoryTimes = std::vector<double> (ForceHistory::*)() const;
  /// The union of `of` over the forces' and hinge torques' histories, sorted, without repeats.
  std::vector<double> forceTimes(HistoryTimes of) const;

  std::string stationName_;
  std::vector<std::int64_t> stationModes_;
  Eigen::Index ns_ = 0, nq_ = 0, nu_ = 0, S_ = 0;
  std::array<bool, 6> locked_{};
  bool motionDependent_ = false, spinStiffening_ = false, frozen_ = false, factored_ = false;
  bool loadKinematics_ = false; // snapshot: kinematics of the fixed parts too
  Eigen::MatrixXd Mst_;         // station Mz (6 + ns) about O_B
  Eigen::VectorXd Ks_, Ds_;
  std::vector<Part> parts_;
  struct Force {
    StationForce spec;
    Eigen::Vector3d h;
    Eigen::MatrixXd P; // 6 x ns
  };
  std::vector<Force> forces_;
  double totalMass_ = 0;

  // Work storage (sized once).
  Eigen::MatrixXd Mfixed_, M_, F_;
  std::optional<Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>>> llt_; // factors F_ in place
  // Woodbury form: M(theta) = Mc + E^T dQ E (see the top of this file).
  bool lowRank_ = false, capFactored_ = false, capStale_ = false;
  Eigen::Index nw_ = 0;
  Eigen::MatrixXd McFull_, Efull_;    // M(0) and E as they are (momenta)
  Eigen::MatrixXd McInv_, E_, H_, C_; // locked rigid speeds: rows/columns of Mc identity, of E 0
  Eigen::MatrixXd dQ_, Cap_;          // nw x nw
  Eigen::MatrixXd capFormed_;         // Cap_ as formed for its factor (checkpoints)
  std::optional<Eigen::PartialPivLU<Eigen::Ref<Eigen::MatrixXd>>> capLu_; // factors Cap_
  Eigen::VectorXd wv_, sv_, capT_, capR_;
  Eigen::VectorXd uS_, rhs_, udS_;
  Eigen::MatrixXd rows3_; // 3 x nu (massMatrix's axis change)
  std::shared_ptr<const synth::ComponentModes> stationComponent_;
  Eigen::VectorXd control_;               // control systems' generalized forces
  std::vector<Eigen::Index> held_;        // held hinge speeds, ascending
  Eigen::VectorXd holding_;               // their constraint torques
  Eigen::MatrixXd heldY_, heldA_;         // M^-1 e_h (nu x m), E_h^T M^-1 E_h (m x m)
  Eigen::VectorXd heldR_, heldE_, heldU_; // work: -E_h^T M^-1 r, e_h, M^-1 e_h
  std::optional<Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>>> heldLlt_; // factors heldA_
  Eigen::Matrix3d C0_;
};

} // namespace flexdyn::solve
