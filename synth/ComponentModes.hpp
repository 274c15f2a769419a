#pragma once
// One component of the modal database in memory: geometry, DOF map, real modes, the discrete
// mass matrix, rigid-body properties and (optionally) participation and mode selection.
// The layout on file is described in docs/schema.md.

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <complex>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flexdyn::synth {

/// Boundary condition under which the modes were computed.
enum class Boundary { FreeFree, Cantilever, Constrained };

/// "free-free" | "cantilever" | "constrained".
std::string_view toString(Boundary b);
/// Inverse of toString; std::nullopt for any other text.
std::optional<Boundary> boundaryFromString(std::string_view s);

/// The four unit names a database is written in (consistent user units, e.g. ft, slug, s, lbf).
struct Units {
  std::string length, mass, time, force;
  bool operator==(const Units&) const = default;
};

/// One degree of freedom: grid id and component 1..6 (T1 T2 T3 R1 R2 R3, basic axes), or a
/// scalar point's id and component 0 (not among the nodes).
struct Dof {
  std::int64_t grid = 0;
  int component = 0;
  bool operator==(const Dof&) const = default;
};

/// Grid ids and their positions in the basic system (row i of xyz belongs to id[i]).
struct Nodes {
  std::vector<std::int64_t> id;
  Eigen::Matrix<double, Eigen::Dynamic, 3> xyz;
};

/// Rigid-body mass properties. `inertia` is the inertia tensor about the CG in component
/// (basic) axes: diagonal = moments, off-diagonal = -sum(m x y) (tensor sign, not Nastran's
/// product-of-inertia sign).
struct RigidProperties {
  double mass = 0;
  Eigen::Vector3d cg = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

/// Interface participation of each mode (report eq. 31, Table 2): one row per mode.
struct Participation {
  Eigen::Matrix<double, Eigen::Dynamic, 3> modalForce;    // V_i at the interface
  Eigen::Matrix<double, Eigen::Dynamic, 3> modalMoment;   // M_i about the interface
  Eigen::Matrix<double, Eigen::Dynamic, 6> effectiveMass; // V_i^2 / M_eq,i per direction
  Eigen::Matrix<double, Eigen::Dynamic, 6> mpf;           // effective mass / rigid total
};

/// Retained modes: 0-based column indices into `shapes`, and the criterion that chose them.
struct Selection {
  std::vector<std::int64_t> modes;
  std::string criterion; // e.g. "mpf", "nmodes", "fmax", "list"
  double target = 0;     // the criterion's requested value
  double achieved = 0;   // the value the retained set reaches
};

/// Gyroscopic modes of the component spinning steadily (report eq. 16-24), stored under
/// complex_modes/. Pair k has eigenvalue s_k = i omega_k (real part kept) and right shape x_k
/// over `dofs` (basic axes), q = sum_k 2 Re(x_k Y_k). Normalisation: the state vector
/// phi_k = [s_k x_k; x_k] of eq. 17 has phi_k^* D phi_k = i, i.e. (omega^2 x^H M x + x^H K' x) /
/// omega = 1, and the largest |component| of x_k is real positive. Left shapes y_k satisfy
/// y_k^T Q(s_k) = 0 (the conjugates of x_k for a conservative spinning structure).
/// Interface coefficients of a spinning cantilever's pairs, basic axes, force and moment about the
/// interface grid, per unit complex coordinate Y_k (q = sum 2 Re(x_k Y_k)): with D the rigid-body
/// vectors about the interface, `gyroscopic` = D^T G x_k, `softening` = D^T K_c x_k and
/// `reaction` = -(K + K_G) x_k at the interface grid (the load the appendage puts on its support);
/// `steadyLoad` = D^T (f_c - K_c u_s), the steady pull of the spinning appendage on its support
/// (the centrifugal load at its steadily deflected positions u_s). For section loads anywhere in
/// the appendage (solve), the matrices over the stored DOFs (basic axes): the Coriolis matrix G and
/// the softening matrix K_c (empty where that effect is off), the steady force f_c - K_c u_s and
/// the steady deflection u_s (zero without a static solve). A database written before these
/// existed has them empty (steadyForce of size 0).
struct ComplexInterface {
  Eigen::Matrix<std::complex<double>, 6, Eigen::Dynamic> gyroscopic, softening, reaction;
  Eigen::Matrix<double, 6, 1> steadyLoad = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::SparseMatrix<double> coriolisMatrix, softeningMatrix;
  Eigen::VectorXd steadyForce, steadyDisplacement;
};

struct ComplexModes {
  double spinRate = 0;                                       // rad per units_time
  Eigen::Vector3d spinAxis = Eigen::Vector3d::UnitZ();       // unit, basic
  Eigen::Vector3d spinPoint = Eigen::Vector3d::Zero();       // a point on the axis, basic
  bool coriolis = true, softening = true, stiffening = true; // spin effects in the model
  Eigen::VectorXd frequencyHz;                               // omega_k / 2 pi, ascending
  Eigen::Matrix<double, Eigen::Dynamic, 2> eigenvalues;      // (Re s_k, Im s_k), rad per time
  Eigen::MatrixXcd shapes;                                   // n_dof x n_pairs, right x_k
  Eigen::MatrixXcd leftShapes;                               // n_dof x n_pairs, left y_k
  Eigen::VectorXd damping;                                   // structural damping g per pair
  std::vector<std::int64_t> signature;                       // +1, or -1 if omega^2 m + k < 0
  std::optional<std::int64_t> sturmCount; // negatives of H(omega) at sturmFrequencyHz
  double sturmFrequencyHz = 0;
  std::optional<std::int64_t> interfaceGrid; // cantilever: the clamped grid of `interface`
  std::optional<ComplexInterface> interface;
};

/// Frequencies of the pairs against spin rate (a Campbell diagram): row r of `frequencyHz`
/// holds the lowest pairs at spinRates[r] (NaN where fewer were computed), columns tracked from
/// rate to rate by the shapes' correlation.
struct CampbellTable {
  Eigen::VectorXd spinRates; // rad per units_time
  Eigen::MatrixXd frequencyHz;
};

/// Modal geometric-stiffness invariants of a cantilever component for unit inertial loads
/// (docs/theory.md "Spin stiffening"; stored under geometric_stiffness/). Load p is the
/// d'Alembert load per unit lambda_p over the element mass interpolation, in the component's
/// (basic) axes about the interface point: p = 0..2 a unit translational acceleration of the
/// frame (f = -M D_t e_j), 3..5 a unit angular acceleration (f = -M D_r e_j), 6..11 the products
/// of the angular velocity b_x^2, b_y^2, b_z^2, b_x b_y, b_y b_z, b_z b_x (the centrifugal field
/// -M b~ b~ rho, symmetrised). Each is solved clamped, K u_p = f_p; its element axial forces
/// give K_G,p and invariants[p] = Psi^T K_G,p Psi over every stored mode.
struct GeometricStiffness {
  static constexpr int kLoads = 12;
  std::vector<Eigen::MatrixXd> invariants; // kLoads, each n_modes x n_modes (symmetric)
  Eigen::MatrixXd modalLoads;              // n_modes x kLoads: Psi^T f_p
  /// kLoads, each 6 x n_modes: the load of K_G,p Psi on the support, -(K_G,p Psi) at the
  /// interface grid (basic axes), so that the clamp reaction carries the tension's part.
  std::vector<Eigen::MatrixXd> reactions;
  Eigen::Vector3d point = Eigen::Vector3d::Zero(); // the interface grid (basic), rho's origin
};

/// "accel_x", ..., "alpha_x", ..., "bxbx", ...: the loads' names in storage order.
const std::vector<std::string>& geometricLoadNames();

/// Who wrote a component. `creator` is set by the caller; the database stamps the other two.
struct Provenance {
  std::string creator;     // e.g. "flexdyn 0.1.0 modes"
  std::string createdUtc;  // ISO 8601, set on write
  std::string hdf5Version; // HDF5 library that wrote the component, set on write
  std::string cacheKey;    // a scenario's deck cache entry (solve/ComponentCache.hpp), or empty
};

struct ComponentModes {
  std::string name; // letters, digits, '_', '-', '.', '+'; not starting with '.'
  Boundary boundary = Boundary::FreeFree;
  std::optional<std::int64_t> interfaceGrid; // required for cantilever
  double spinRate = 0;                       // rad per units_time
  Units units;
  Nodes nodes;
  std::vector<Dof> dofs;           // row order of `shapes` and of `mass`
  Eigen::VectorXd frequencyHz;     // ascending
  Eigen::VectorXd generalizedMass; // phi^T M phi of each stored shape
  Eigen::VectorXd damping;         // structural damping g per mode
  Eigen::MatrixXd shapes;          // n_dof x n_modes
  /// Modal viscous damping phi^T B phi of the stored shapes (n_modes x n_modes) when the deck
  /// has CDAMP dampers; absent otherwise (and in databases written without it).
  std::optional<Eigen::MatrixXd> viscousDamping;
  Eigen::SparseMatrix<double> mass; // n_dof x n_dof, the discrete mass matrix over `dofs`
  RigidProperties rigid;
  std::string sourceDeck;
  std::string normalization = "mass";     // "mass" | "max" | "grid:G,C"
  int rigidBodyModes = 0;                 // leading modes that are rigid-body modes
  std::optional<std::int64_t> sturmCount; // eigenvalues below the highest stored one (check)
  std::optional<Participation> participation;
  std::optional<Selection> selection;
  std::optional<ComplexModes> complexModes; // spinning: the gyroscopic modes at spinRate
  std::optional<CampbellTable> campbell;    // spinning: frequencies against spin rate
  std::optional<GeometricStiffness> geometricStiffness; // cantilever: spin-stiffening invariants
  Provenance provenance;
  /// "complete", or "interrupted": the extraction was stopped (SIGINT, SIGTERM) and holds what
  /// was verified by then; statusMessage says what is missing. Older databases: "complete".
  std::string status = "complete";
  std::string statusMessage;
  bool interrupted() const { return status == "interrupted"; }
};

/// Whether stored mode m (0-based) is elastic: not one of the leading `rigidBodyModes` (6 for a
/// free-free component, 0..6 for a constrained one, 0 for a cantilever) and not at zero
/// frequency (<= 1e-9 of the highest). Rigid coordinates carry the rigid-body motions; no
/// ranking, selection or scenario keeps those modes.
bool isElasticMode(const ComponentModes& c, std::int64_t m);

/// Rigid-body vectors about `point` over `dofs` (basic axes): columns tx ty tz rx ry rz,
/// u = t + theta x (x - point); a scalar point (component 0) has a zero row. Throws
/// std::invalid_argument for an unknown grid or component.
Eigen::MatrixXd rigidBodyVectors(const std::vector<Dof>& dofs, const Nodes& nodes,
                                 const Eigen::Vector3d& point);

/// Mass, CG and inertia about the CG of the mass matrix M over `dofs` (translations and
/// rotations in basic axes, grids located by `nodes`). With D the rigid-body modes about the
/// basic origin (u = t + theta x r), M_rr = D^T M D = [m I, -m S(c); m S(c), I_o], where S is
/// the cross-product matrix; then I_cg = I_o - m (|c|^2 I - c c^T) (parallel axes).
/// Throws std::invalid_argument if sizes disagree, a DOF's grid is unknown, or the mass is <= 0.
RigidProperties rigidBodyProperties(const Eigen::SparseMatrix<double>& M,
                                    const std::vector<Dof>& dofs, const Nodes& nodes);

} // namespace flexdyn::synth
