#pragma once
// Time integration of the coupled system (report: "a numerical integration algorithm ... with a
// specified integration time interval"). By SUNDIALS CVODE: Adams-Moulton with fixed-point
// iteration (non-stiff) by default, BDF with Newton and a dense linear solver as an option; error
// control by relative and absolute tolerances, an optional maximum step, output at a fixed print
// interval from CVODE's dense output (CV_NORMAL, stop time at the end); a stop and a restart
// (CVodeReInit) at each breakpoint of the forces (FirstOrderSystem::breakpoints). Or fixed-step
// Newmark or generalized-alpha (solve/NewmarkIntegrator.hpp, the report's fixed interval): the
// step is the given one shortened so that a whole number of steps fills each print interval, cut
// at the forces' jumps; rtol/atol set its Newton test.
// The spinning station (solve/ArtificialGravitySystem.hpp) is integrated by the same CVODE
// driver, over FirstOrderSystem; its snapshots fill Snapshot's rigid accelerations, interface
// loads and forces.
// Switching events (FirstOrderSystem::events: jets on and off, stick and slip) are located by
// CVODE's root-finding; at each the system changes its mode (onEvent) and CVODE restarts there.
// Numerical failures come back as a status with the time and a message; no result ever holds
// non-finite values.

#include "solve/ArtificialGravitySystem.hpp"
#include "solve/ControlLoop.hpp"
#include "solve/CoupledSystem.hpp"

#include <Eigen/Dense>
#include <csignal>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flexdyn::solve {

enum class IntegratorKind { Adams, BDF, Newmark, GeneralizedAlpha };
const char* toString(IntegratorKind k);
/// "adams", "bdf", "newmark" or "generalized-alpha" (toString's names); nothing for any other.
std::optional<IntegratorKind> integratorFromString(std::string_view s);
/// Newmark and generalized-alpha: a fixed step (NewmarkIntegrator); else CVODE.
bool fixedStep(IntegratorKind k);

/// Bounds that keep a run finite: print intervals and fixed steps per duration.
constexpr double kMaxOutputs = 1e7, kMaxSteps = 1e12;

/// A located switching event: the time, the switching function and the direction of its crossing
/// (+1 rising, -1 falling).
struct SimulationEvent {
  double time = 0;
  int function = 0;
  int direction = 0;
};

/// The full state of a run just after one of its outputs: enough to continue it
/// (SimulationOptions::resume) as if it had not stopped, bit for bit with the fixed-step
/// integrators (but for mass_update_steps, whose held mass matrix is refreshed at the first step),
/// within the tolerances with CVODE (it restarts there with a new multistep history). With
/// control systems, their discrete state too (ControlLoop::saveDiscrete).
struct Checkpoint {
  double time = 0;
  long output = 0;                // the output's index among the print times (0: t = 0)
  Eigen::VectorXd state;          // y
  std::vector<double> integrator; // NewmarkIntegrator::save(); empty with CVODE
  long steps = 0, rhsEvaluations = 0, failedSteps = 0, restarts = 0;
  std::vector<SimulationEvent> events; // located so far
  std::vector<double> control;         // FirstOrderSystem::saveDiscrete(); empty without control
};

struct SimulationOptions {
  double duration = 0;       // end time (from t = 0)
  double outputInterval = 0; // print interval; 0: 100 intervals
  IntegratorKind integrator = IntegratorKind::Adams;
  double rtol = 1e-8, atol = 1e-10;
  double maxStep = 0;      // 0: no limit (CVODE)
  double step = 0;         // Newmark, generalized-alpha: the fixed step (> 0)
  double rhoInfinity = 1;  // generalized-alpha: spectral radius at h omega -> infinity, [0, 1]
  int massUpdateSteps = 0; // 0: M(q) at every evaluation; k: refactor every k steps
  /// Called at each output time with the fraction done (progress reports).
  std::function<void(double t, double fraction)> progress;
  /// Streaming: receives each output (from t = 0) instead of SimulationResult's time, states and
  /// snapshots, which then stay empty. Returns "" to go on, or why the output cannot be kept (a
  /// non-finite load, say): the run then stops there with NonFinite and that message.
  std::function<std::string(double t, const Eigen::VectorXd& y, const Snapshot& s)> output;
  /// Nonzero (a signal's number, set by its handler) stops the run after the next output, with
  /// status Interrupted (and a checkpoint there, when `checkpoint` is set).
  const volatile std::sig_atomic_t* interrupt = nullptr;
  /// Checkpoints: `checkpoint` receives one after the first output at least checkpointInterval
  /// after the last (0: only at an interruption).
  double checkpointInterval = 0;
  std::function<void(const Checkpoint&)> checkpoint;
  /// Continues from this checkpoint instead of starting at t = 0: the outputs after its own
  /// follow (the same print times, forces and breakpoints as the run that made it).
  std::optional<Checkpoint> resume;
  /// Names state y[i] in failure messages ("appendage right mode 3 rate"); "y[i]" without it.
  std::function<std::string(Eigen::Index i)> stateName;
};

/// The print interval: outputInterval, or a hundredth of the duration when it is 0.
inline double printInterval(const SimulationOptions& o) {
  return o.outputInterval > 0 ? o.outputInterval : o.duration / 100.0;
}

enum class SimulationStatus { Success, IntegratorFailure, SingularMass, NonFinite, Interrupted };
const char* toString(SimulationStatus s);

struct SimulationResult {
  SimulationStatus status = SimulationStatus::Success;
  std::string message; // failures and interruptions: what and when
  double failureTime = 0;
  long outputs = 0; // outputs taken (also when streamed)
  std::vector<double> time;
  std::vector<Eigen::VectorXd> states; // y at each output time
  std::vector<Snapshot> snapshots;     // accelerations and loads at each output time
  long steps = 0, rhsEvaluations = 0, failedSteps = 0;
  long restarts = 0; // CVODE restarts at the histories' breakpoints (fixed step: 0)
  std::vector<SimulationEvent> events; // in time order; CVODE restarts at each too
  double wallSeconds = 0;
};

/// A first-order system y' = F(t, y) as the CVODE driver sees it.
class FirstOrderSystem {
public:
  virtual ~FirstOrderSystem() = default;
  virtual Eigen::Index stateSize() const = 0;
  /// y' = F(t, y); no heap allocation.
  virtual EvaluationStatus derivatives(double t, const double* y, double* ydot) = 0;
  /// Times at which F is not smooth in t (the applied histories' breakpoints), sorted: CVODE
  /// stops and restarts at each.
  virtual std::vector<double> breakpoints() const { return {}; }
  /// Accelerations and loads at an output time.
  virtual EvaluationStatus snapshot(double t, const Eigen::VectorXd& y, Snapshot& out) = 0;
  /// mass_update_steps: hold the mass matrix (true) or refresh it at the next evaluation.
  virtual void holdMass(bool) {}
  /// Switching functions g(t, y), smooth between events; an event where one crosses zero.
  virtual int eventCount() const { return 0; }
  virtual EvaluationStatus events(double /*t*/, const double* /*y*/, double* /*g*/) {
    return EvaluationStatus::Ok;
  }
  /// At an event: crossed[i] is +1 (g_i rising through zero), -1 (falling) or 0. Changes the
  /// mode, and may reset y.
  virtual void onEvent(double /*t*/, Eigen::VectorXd& /*y*/, const std::vector<int>& /*crossed*/) {}
  /// At a breakpoint, before the restart there (a discrete controller's sample); may reset y.
  virtual void atBreakpoint(double /*t*/, Eigen::VectorXd& /*y*/) {}
  /// The state outside y that the run depends on (Checkpoint::control), and the system set back
  /// to it; std::invalid_argument if it does not fit (here: anything but none).
  virtual std::vector<double> saveDiscrete() const { return {}; }
  virtual void restoreDiscrete(const std::vector<double>& saved);
};

/// Any first-order system by CVODE (Adams or BDF; std::invalid_argument for a fixed-step
/// integrator), with its breakpoints and events.
SimulationResult simulate(FirstOrderSystem& system, const Eigen::VectorXd& y0,
                          const SimulationOptions& options);

/// Integrates from y0 at t = 0. Throws std::invalid_argument for bad options or a bad y0.
SimulationResult simulate(CoupledSystem& system, const Eigen::VectorXd& y0,
                          const SimulationOptions& options);
/// The structure with its control systems, from y0 = loop.initialState(...): by CVODE (events
/// by root-finding, sample times as breakpoints) or by the fixed-step integrators, whose steps
/// are cut at the sample times and the forces' jumps and split at each switching event: the
/// step is retried to end on the event (regula falsi with the Illinois rule on the crossing
/// switching function, to 1e-10 of the time, relative), the mode changed there and the
/// integration restarted (NewmarkIntegrator::start). Events go to SimulationResult::events.
SimulationResult simulate(ControlLoop& loop, const Eigen::VectorXd& y0,
                          const SimulationOptions& options);
/// The spinning station by CVODE (Adams or BDF; std::invalid_argument for a fixed-step
/// integrator). Snapshot: acceleration = [v_o' (N); omega' (S)], interface loads by both
/// methods, forces; no sections or hinge torques.
SimulationResult simulate(ArtificialGravitySystem& system, const Eigen::VectorXd& y0,
                          const SimulationOptions& options);

} // namespace flexdyn::solve
