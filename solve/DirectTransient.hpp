#pragma once
// Direct transient response of the full FE model (the report's NASTRAN "direct transient"
// reference, Figures 14, 18, 30, 33): M ü + C u̇ + K u = f(t) on the a-set of
// fem::applyConstraints, integrated by Newmark or HHT-α. docs/theory.md, "Direct transient".
//
// HHT-α (α in [-1/3, 0]; α = 0 is Newmark's constant average acceleration):
//   M a_{n+1} + (1+α)(C v_{n+1} + K u_{n+1}) - α (C v_n + K u_n) = (1+α) f_{n+1} - α f_n
//   u_{n+1} = u_n + Δt v_n + Δt² ((1/2 - β) a_n + β a_{n+1})
//   v_{n+1} = v_n + Δt ((1 - γ) a_n + γ a_{n+1}),   β = (1-α)²/4,  γ = 1/2 - α
// solved for Δu = u_{n+1} - u_n with K_eff = c0 M + (1+α) c1 C + (1+α) K, c0 = 1/(βΔt²),
// c1 = γ/(βΔt), and C = B + a_R M + b_R K (B: the CDAMP dampers, a-set Tᵀ B_g T). With
// Rayleigh damping alone (B = 0) this is a scaled shifted stiffness,
//   K_eff = s (K - σ M),   s = (1+α)(1 + c1 b_R),   σ = -(c0 + (1+α) c1 a_R)/s < 0,
// factorised once by CHOLMOD through eig::ShiftInvertOperator (supernodal LLᵀ). With B ≠ 0
// K_eff is formed and factorised as it stands (the same operator at σ = 0, s = 1).
//
// Loads act on grid components in the grid's CD frame, or on scalar points (component 0),
// f_a = Tᵀ f_g. Outputs at every `outputInterval`: grid motions (CD frames), scalar-point
// motions, CBAR/CBEAM end forces (solve/ElementForces.hpp) and SPC forces
// r_c = (K u + C u̇ + M ü)_c - f_c at the constrained g-set DOFs (u_g = T u_a), the force the
// constraint applies to the structure.
//
// The time loop allocates nothing: all vectors are preallocated, the factor solves into a
// preallocated buffer, output arrays are sized before the loop (TransientOptions::afterStep
// lets a test count allocations).
//
// Long runs stream: with TransientOptions::sink each output goes to the sink (a results file,
// solve/TransientResultsFile.hpp) instead of the result, which then holds no history. The run
// polls an interrupt flag after every step, hands the sink checkpoints of the integrator's state
// (u, v, a, the load of the last step and the counters) and continues from one bit for bit.

#include "fem/ConstrainedSystem.hpp"
#include "fem/Model.hpp"
#include "solve/ForceHistory.hpp"

#include <Eigen/Dense>
#include <csignal>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexdyn::solve {

/// Bad transient input: a load on a missing grid or a DOF without stiffness and mass, a bad
/// step or interval, an out-of-range HHT α, an unknown output grid or element.
class TransientInputError : public std::invalid_argument {
public:
  explicit TransientInputError(const std::string& what) : std::invalid_argument(what) {}
};

enum class Integrator { Newmark, HHT };
const char* toString(Integrator method);

/// A force history on one component (1..6) of a grid, in the grid's CD frame, or on a scalar
/// point (component 0).
struct NodalLoad {
  int grid = 0;
  int component = 0;
  ForceHistory history;
};

struct TransientProgress {
  long step = 0, steps = 0;
  double time = 0;
};

/// The integrator's state after `step` steps (time step·dt), with `outputs` outputs made: what
/// a run continues from bit for bit (TransientOptions::resume).
struct TransientState {
  long step = 0, outputs = 0;
  double time = 0;
  Eigen::VectorXd u, v, a; ///< a-set displacement, velocity, acceleration
  Eigen::VectorXd f;       ///< a-set load at `time` (HHT's f_n)
};

/// One output as a sink sees it: views of the solver's rows, valid during the call.
struct TransientOutput {
  long step = 0;
  double time = 0;
  const double* displacement = nullptr; ///< [n_grids, 6], CD frames; velocity, acceleration alike
  const double* velocity = nullptr;
  const double* acceleration = nullptr;
  const double* scalarDisplacement = nullptr; ///< [n_sp]; velocity, acceleration alike
  const double* scalarVelocity = nullptr;
  const double* scalarAcceleration = nullptr;
  const double* elementForces = nullptr; ///< [n_el, 12]
  const double* spcForces = nullptr;     ///< [n_spc]
  double kineticEnergy = 0, strainEnergy = 0;
};

struct TransientResult;

/// Where a streaming run puts its outputs (TransientOptions::sink), in order.
class TransientSink {
public:
  virtual ~TransientSink() = default;
  /// Once, before the first output: what the run outputs and its parameters (no rows).
  virtual void start(const TransientResult& run) = 0;
  /// Each output in turn.
  virtual void output(const TransientOutput& out) = 0;
  /// The state after the outputs given so far, to continue from.
  virtual void checkpoint(const TransientState& state) = 0;
};

struct TransientOptions {
  double dt = 0;       ///< time step (> 0)
  double duration = 0; ///< end time; ceil(duration/dt) steps from t = 0
  Integrator method = Integrator::Newmark;
  double beta = 0.25, gamma = 0.5; ///< Newmark parameters (HHT derives its own from alpha)
  double alpha = 0.0;              ///< HHT α in [-1/3, 0]
  double rayleighAlpha = 0.0;      ///< C = B + rayleighAlpha M + rayleighBeta K
  double rayleighBeta = 0.0;
  double outputInterval = 0.0; ///< 0: every step; else a whole number of steps
  std::vector<int> grids;      ///< grids to output (empty: all, ascending)
  std::vector<int> elements;   ///< CBAR/CBEAM to output (empty: all)
  bool includePreload = true;  ///< stiffness K + K_G of the deck's PRELOAD cards
  Eigen::VectorXd u0, v0;      ///< a-set initial conditions (empty: zero)
  std::function<void(const TransientProgress&)> progress; ///< every ~5% of the steps
  std::function<void(long step)> afterStep;               ///< after every step (diagnostics)
  /// Outputs go here instead of the result's history (which then stays empty).
  TransientSink* sink = nullptr;
  /// Set (non-zero) by a signal handler: the run stops after the step it is in, with status
  /// Interrupted and a checkpoint there.
  const volatile std::sig_atomic_t* interrupt = nullptr;
  /// A checkpoint to the sink every this much simulated time, rounded up to whole steps (0: only
  /// at an interruption).
  double checkpointInterval = 0;
  /// Continues from this state (same model, loads and options) instead of from t = 0: the outputs
  /// after it, as the run that made it would have made them.
  const TransientState* resume = nullptr;
};

enum class TransientStatus {
  Success,
  FactorizationFailed, ///< CHOLMOD could not factorise K_eff (message has the reason)
  NonFinite,           ///< NaN/Inf in the solution: stopped, message names step, time and DOF
  Interrupted,         ///< TransientOptions::interrupt was set: stopped after a step, checkpointed
};
const char* toString(TransientStatus status);

/// Histories, row-major: displacement[(i_t * n_grids + i_g) * 6 + c],
/// scalarDisplacement[i_t * n_spoints + i_s].
struct TransientResult {
  TransientStatus status = TransientStatus::Success;
  std::string message; ///< empty on success
  double stopTime = 0; ///< NonFinite, Interrupted: the time of the step that failed or was last

  std::vector<double> time; ///< [nt] output times (only steps completed before a failure; none
                            ///< with a sink)
  std::vector<int> gridIds;
  std::vector<double> displacement, velocity, acceleration; ///< [nt, n_grids, 6], CD frames
  std::vector<int> scalarPointIds; ///< every scalar point, ascending (empty without SPOINTs)
  std::vector<double> scalarDisplacement, scalarVelocity, scalarAcceleration; ///< [nt, n_sp]
  std::vector<int> elementIds;
  std::vector<double> elementForces; ///< [nt, n_el, 12]: [F V1 V2 T M1 M2] at A, then B
  std::vector<fem::Dof> spcDofs;     ///< constrained g-set DOFs (SPC, PS), g-set order
  std::vector<double> spcForces;     ///< [nt, n_spc]
  std::vector<double> kineticEnergy, strainEnergy; ///< [nt]: ½ vᵀMv, ½ uᵀKu (a-set)

  // What was done.
  long steps = 0;                        ///< steps integrated (from t = 0, a resumed run's too)
  long totalSteps = 0, totalOutputs = 0; ///< of the whole run, to its duration
  double beta = 0, gamma = 0, alpha = 0; ///< integrator parameters used
  double shift = 0, scale = 0;           ///< K_eff = scale (K - shift M); B ≠ 0: 0 and 1
  bool viscousDampers = false;           ///< B ≠ 0: K_eff formed with C = B + a_R M + b_R K
  bool exactInitialAcceleration = false; ///< M factorised; else regularised (see theory.md)
  int factorizations = 0;                ///< numeric factorisations of K_eff
  double factorSeconds = 0, loopSeconds = 0;
};

/// Integrates the constrained system `a` (from fem::applyConstraints on `g`). Throws
/// TransientInputError for bad input; numerical failures are reported in the status.
TransientResult solveDirectTransient(const fem::Model& model, const fem::StructuralMatrices& g,
                                     const fem::ConstrainedSystem& a,
                                     const std::vector<NodalLoad>& loads,
                                     const TransientOptions& options);

} // namespace flexdyn::solve
