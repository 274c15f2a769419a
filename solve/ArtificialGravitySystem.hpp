#pragma once
// The spinning station, artificial G (report eq. 16-24 with the rigid-body eq. 1-2; docs/theory.md
// "Spinning station"): a rigid station spinning nominally at omega_n about the system's centre of
// mass, with flexible appendages fixed to it, each described by the complex modes of its
// cantilever spinning at omega_n (synth::ComplexModes with its interface coefficients), in the
// real coordinates Z1, Z2 of eq. 21-23.
//
// State y = [R_o (3, N), quaternion (w x y z, S -> N, 4), v_o (3, N), omega (3, S),
//            {Z1_J, Z2_J} (2 N_J) ...].
//
// Appendage J (frame A = C_SJ, interface at h_J) sees, relative to the steady spin, the
// interface acceleration da = alpha - alpha_s (alpha = [a_int; b'] in A axes) and the change of
// the centrifugal field Sigma = b~b~ - b_s~b_s~ (b = C_SJ^T omega), so eq. 16's load is
//   L = -M (D da + D_Sigma sigma),   sigma = the six entries of Sigma,
// and each pair obeys (eq. 22-23, c_k = x_k^H L)
//   Z1' = w Z2 + Im c,   Z2' = -w Z1 - g w Z2 + Re c.
// Its load on the station (modal acceleration, Figure 5: minus the inertial force of its points)
//   W = -M_rr alpha - D^T M D_Sigma sigma_tot - D^T (M q'' + G q' + K_c q) + [0; sum q x f_s],
// with q, q', q'' from the modal expansion (q'' = sum 2 Re(i w x Y'), which carries the direct
// term sum 2 w Re(x x^H) L: the appendage's inertia that the retained pairs make flexible), and
// f_s = f_c - K_c u_s the steady centrifugal force of each point: its moment about the
// displacements, first order in q (the clamp reaction carries it through K_G).
// Every term is linear in the rigid accelerations u' = [a_o; omega'] (S axes), so
//   (M_station + sum E_J^T (M_rr - Lambda_J) E_J) u' = forces,
// Lambda_J = 2 Re(Gamma^H diag(w) Gamma), Gamma = X^H M D: a constant matrix, factorised once.
// The modal displacement load is the clamp reaction, steady + sum 2 Re(R_k Y_k). The level of
// approximation is the report's: rigid motion exact, elastic coordinates linear about the steady
// spin (products of the spin's perturbation with the elastic motion dropped).
// Section loads: the same two sums over the points outboard of a cut (their rows S of M, G, K_c
// and of the steady force), about the cut grid; by modal displacement the elastic load through
// the cut, S (K + K_G) x_k = -S (s_k^2 M + s_k G + K_c) x_k from the pair's own equation (force
// summation, exact for the pair; docs/theory.md "Spinning station").
// derivatives() allocates nothing.

#include "solve/CoupledSystem.hpp"
#include "synth/ComponentModes.hpp"

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

namespace flexdyn::solve {

/// The rigid station: mass, centre of mass from O_B and inertia about it (S axes), nominal spin.
struct SpinningStation {
  std::string name = "station";
  double mass = 0;
  Eigen::Vector3d cg = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();     // about the centre of mass
  Eigen::Vector3d nominalSpin = Eigen::Vector3d::Zero(); // omega_n, S axes, rad per time unit
};

/// A fixed appendage: its component (complex modes with interface coefficients), attachment
/// point (S) and orientation C_SJ (component axes -> S), the pairs kept (0-based; empty: all).
struct SpinningAppendage {
  std::string name;
  synth::ComponentModes component;
  Eigen::Vector3d attach = Eigen::Vector3d::Zero();
  Eigen::Matrix3d Csj = Eigen::Matrix3d::Identity();
  std::vector<Eigen::Index> pairs;
  std::vector<SectionCut> cuts; // section loads (the modes need G, K_c and the steady force)
};

/// Wobble damper (report eq. 28-29, Figure 10): a single-gimbal control moment gyro on the
/// station whose gimbal axis is the nominal spin axis n; its wheel's momentum h (magnitude
/// `momentum`) is normal to n, along `momentumDirection` (S axes) at gimbal angle 0. The gimbal
/// (inertia J about n) is held by a torsion spring k and a viscous damper c. With
/// h(alpha) = |h| (cos alpha e1 + sin alpha e2), e2 = n x e1, the gimbal obeys
///   J (alpha'' + n . omega') = -k alpha - c alpha' - n . (omega x h)
/// and the station receives minus the rate of change of the damper's momentum H = h + J (n .
/// omega + alpha') n:
///   T = -(omega + alpha' n) x h - J (n . omega + alpha') omega x n + (k alpha + c alpha'
///       + n . (omega x h)) n,
/// eq. 28's -(omega_s + alpha') x h with its spin-up part, eq. 29's -omega_T x h. The gimbal's
/// mass is the station's (its mass properties include it). State: alpha, alpha' after the Z.
struct WobbleDamper {
  double momentum = 0;      // |h|, angular momentum
  double gimbalInertia = 0; // J about the gimbal axis, > 0
  double spring = 0;        // k >= 0, torque per radian
  double damping = 0;       // c >= 0, torque per radian per time unit
  Eigen::Vector3d momentumDirection = Eigen::Vector3d::UnitX(); // h at alpha = 0, S axes
};

/// Accelerations and loads at one time (S axes; moments about each interface point).
struct SpinningSnapshot {
  Eigen::Matrix<double, 6, 1> acceleration; // [v_o' (N); omega' (S)]
  std::vector<Wrench> modalAcceleration, modalDisplacement;
  // Per appendage and cut: the load of the outboard part on the inboard part, appendage axes,
  // about the cut grid.
  std::vector<std::vector<Wrench>> sections, sectionsModalDisplacement;
  std::vector<Wrench> forces;
  Eigen::Vector3d damperTorque = Eigen::Vector3d::Zero(); // on the station, S axes
};

class ArtificialGravitySystem {
public:
  /// Throws CoupledSystemError naming the appendage when its modes were computed at another
  /// spin (rate, axis, or an axis that does not pass through the system's centre of mass), have
  /// no interface coefficients, or the coupled mass matrix is singular; naming the cut when a
  /// cut's grids are not in the component or its modes lack the matrices for section loads.
  ArtificialGravitySystem(SpinningStation station, std::vector<SpinningAppendage> appendages,
                          std::vector<StationForce> forces,
                          std::optional<WobbleDamper> damper = std::nullopt);

  Eigen::Index stateSize() const { return n_; }
  std::size_t appendageCount() const { return parts_.size(); }
  const std::string& appendageName(std::size_t j) const { return parts_.at(j).name; }
  Eigen::Index pairCount(std::size_t j) const { return parts_.at(j).N; }
  /// Offset of appendage j's Z1 in the state (its Z2 follow the N Z1).
  Eigen::Index modalOffset(std::size_t j) const { return parts_.at(j).z; }
  const std::vector<SectionCut>& cuts(std::size_t j) const { return parts_.at(j).cuts; }
  /// Steady spin about the system's centre of mass, which is at the origin of N at rest: identity
  /// attitude, omega = omega_n, Z = 0.
  Eigen::VectorXd steadyState() const;
  /// Offset of the wobble damper's gimbal angle (its rate follows); -1 without a damper.
  Eigen::Index damperOffset() const { return damper_ ? n_ - 2 : -1; }
  /// Centre of mass of the whole system from O_B (S axes, undeformed).
  const Eigen::Vector3d& systemCentreOfMass() const { return cSys_; }

  /// Times at which an applied force's history has a corner or a jump, sorted, without repeats.
  std::vector<double> forceBreakpoints() const;

  /// y' = F(t, y); no heap allocation.
  EvaluationStatus derivatives(double t, const double* y, double* ydot);
  EvaluationStatus snapshot(double t, const Eigen::VectorXd& y, SpinningSnapshot& out);

private:
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
  /// The load of a set of the appendage's points (all: on the station; those outboard of a cut:
  /// on the inboard part) about a point, A axes, with A = (S D_p)^T the points' rigid-body
  /// vectors about that point:
  ///   modal acceleration  -Mrr alpha - Psig sigma_tot + Lambda da + Lsig sigma + WZ Z + deflected
  ///   modal displacement  steady + RZ Z
  struct Loads {
    Matrix6d Mrr, Lambda, Psig, Lsig; // A M D, 2 Re(mu w Gamma), A M D_Sigma, 2 Re(mu w G_Sigma)
    Eigen::Matrix<double, 6, Eigen::Dynamic> WZ, RZ; // per [Z1; Z2]: modal acc., modal disp.
    Vector6d steady;    // the steady load (the centrifugal load at the deflected positions)
    Vector6d deflected; // its part from the steady deflection (not in the Z)
  };
  struct Part {
    std::string name;
    Eigen::Index N = 0, z = 0; // pairs, offset of Z1 in y
    Eigen::Matrix3d Csj;
    Eigen::Vector3d h;
    Matrix6d E;                   // alpha = E u' + e(omega)
    Loads iface;                  // on the station, about the interface point
    std::vector<SectionCut> cuts; // and through each cut, about its grid
    std::vector<Loads> sections;
    Vector6d alphaS;                 // steady interface acceleration (A axes)
    Eigen::Vector3d bS;              // steady spin, A axes
    Eigen::VectorXd w, g;            // frequencies (rad per time unit), damping
    Eigen::MatrixXcd GammaD, GammaS; // N x 6: x^H M D, x^H M D_Sigma
    Eigen::Vector3d spinPoint;       // a point of its modes' spin axis, S axes
    double size = 0;                 // largest distance of its grids from the interface
    // Work storage.
    Vector6d alpha, da, e, w0, sigma, sigmaTot;
    Eigen::VectorXd cRe, cIm;
  };

  /// Rigid accelerations and every part's alpha (work storage) at (t, y).
  EvaluationStatus evaluate(double t, const double* y);
  static Eigen::Matrix<double, 6, 1> sigmaOf(const Eigen::Matrix3d& S);
  /// Lambda, L_sigma, WZ and RZ of a part's Loads from mu = A M x, A G x and A K_c x (6 x N),
  /// the moment of the steady force about each pair's displacements `arm` (3 x N) and the modal
  /// displacement per pair `reaction` (empty: force summation, -psi_k, with the arm if
  /// `armInReaction`).
  static void modalTerms(const Part& p, const Eigen::MatrixXcd& mu, const Eigen::MatrixXcd& gyro,
                         const Eigen::MatrixXcd& soft, const Eigen::MatrixXcd& arm,
                         bool armInReaction, const Eigen::MatrixXcd& reaction, Loads& l);
  /// A part's fields over the component's DOFs: its pairs X and M X, G X, K_c X, and M D,
  /// M D_Sigma about the interface.
  struct Fields {
    Eigen::MatrixXcd X, MX, GX, KX;
    Eigen::MatrixXd MD, MDs;
  };
  /// Every cut's Loads of part p.
  static void sectionLoads(Part& p, const SpinningAppendage& in, const std::string& who,
                           const Fields& f);
  /// The Wrench pair (modal acceleration, modal displacement) of `l` at the part's state.
  static void loadsAt(const Part& p, const Loads& l, const double* Z, Vector6d& wa, Vector6d& wd);

  std::string stationName_;
  Eigen::Index n_ = 13;
  double massS_ = 0;
  Eigen::Vector3d cS_, omegaN_, cSys_;
  Eigen::Matrix3d Io_; // station inertia about O_B
  Matrix6d Meff_;
  Eigen::LDLT<Matrix6d> meffLdlt_;
  std::vector<Part> parts_;
  struct Force {
    StationForce spec;
  };
  std::vector<Force> forces_;
  std::optional<WobbleDamper> damper_;
  Eigen::Vector3d axisN_, e1_, e2_; // the damper's gimbal axis and h at alpha = 0, 90 deg
  /// The damper's torque on the station and its momentum h at the state (damper present).
  Eigen::Vector3d damperTorque(const double* y, Eigen::Vector3d& h) const;
  // Work storage.
  Eigen::Matrix3d C0_;
  Vector6d ud_, rhs_;
  Eigen::Vector3d omega_;
};

} // namespace flexdyn::solve
