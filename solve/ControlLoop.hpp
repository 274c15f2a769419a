#pragma once
// The control systems closed around the zero-G coupled system (docs/theory.md, "Control systems
// in the loop"; report Figures 7-9, eq. 26-27). The state is y = [y_s; x]: the structure's
// (CoupledSystem) then each control block's states in the order the systems were added.
//
// Sensors. An attitude controller reads, per controlled axis, the attitude error and the rate
// at its sensor grid: e = rotation vector of C_SB (the commanded axes B in the station axes S,
// from the guidance's AttitudeReference) minus the grid's rotation Phi_r xi_s, and
// omega + Phi_r xi_s' - omega_ref (flexible station; a rigid station: the station's axes). An
// array drive reads its hinge's angle and rate (relative to the station) and its command: an
// angle history, or a sun tracker's angle for the hinge's first or second axis.
// Actuators enter as generalized forces (CoupledSystem::controlForce), as the report does:
//   a jet: its thrust F d at its grid or point, CoupledSystem::addWrench (F, h x F, Phi_t^T F);
//   the CMG: its torque on the station at its grid (T, Phi_r^T T);
//   a drive: its torque on the hinge's row; the hinge is a relative coordinate, so the
//            torque's reaction on the station is in the equations already (virtual work
//            T (dtheta_array - dtheta_station) = T dtheta).
// A stuck on-off drive (its `locked` output) holds its hinge by CoupledSystem::holdHinge: its
// torque is then the constraint's, which the drive reads back as its holding torque T_h. Held
// hinges change only at events (onEvent), their speed set to exactly zero there.
//
// Guidance. The attitude reference (inertial hold, or LVLH hold from the orbit) at t; with an
// orbit and an epoch, the Sun (control::sunPosition at the epoch's Julian date + t) seen from
// the orbit position, in station axes of the reference attitude, for the sun trackers (nearest
// the hinge's present angles, so the command is continuous); the Earth's shadow is flagged.
//
// Discrete controllers (sample period > 0, control::SampledBlock): their sample times are
// breakpoints (the integrators stop there and call atBreakpoint).
//
// Work. Each drive carries the work of its torque on the hinge as states, integrated with the
// rest: motor_work = int T theta' dt (continuous drive: the array torque; on-off: the motor's)
// and, on-off, friction_work = int T_f theta' dt (zero while stuck), for energy bookkeeping.
//
// Checkpoints. What a run depends on outside y is the loop's discrete state (saveDiscrete): each
// block's (its mode, held samples: ControlBlock::saveDiscrete), each on-off drive's hinge held or
// not and its holding torque as last evaluated, and each tracker's root of the second angle.
//
// Signals recorded per system (snapshot's controlSignals, signalNames): sensed errors and rates,
// the block's states, the work states and the block's outputs, the command (drives), the sun
// direction, pointing error and shadow (trackers), and the orbit position. Nothing in derivatives()
// or events() allocates.

#include "control/AttitudeReference.hpp"
#include "control/BrouwerLyddane.hpp"
#include "control/ContinuousArrayDrive.hpp"
#include "control/ControlBlock.hpp"
#include "control/OnOffArrayDrive.hpp"
#include "control/ReactionJetControl.hpp"
#include "control/SimplifiedCmg.hpp"
#include "control/SunTracking.hpp"
#include "solve/CoupledSystem.hpp"
#include "solve/ForceHistory.hpp"

#include <Eigen/Dense>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace flexdyn::solve {

/// Bad control-system wiring (grids, hinges, trackers); the message names the system.
class ControlLoopError : public std::invalid_argument {
public:
  explicit ControlLoopError(const std::string& what) : std::invalid_argument(what) {}
};

/// Where an attitude controller senses: a station grid, or the station's axes (rigid station).
struct AttitudeSensor {
  std::optional<std::int64_t> grid;
};

/// Where a reaction jet sits (a station grid, or a point in S) and the direction of its thrust
/// (S axes; normalised).
struct JetMount {
  std::optional<std::int64_t> grid;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
};

/// An array drive's command: an angle history (rad) or a sun tracker's angle.
struct DriveCommand {
  ForceHistory angle;  ///< used when tracker < 0
  int tracker = -1;    ///< ControlLoop::addSunTracker's index
  int trackerAxis = 0; ///< 0: the tracker's theta1, 1: theta2
};

/// The station's attitude reference and the orbit (for LVLH, the Sun and the shadow).
struct Guidance {
  std::shared_ptr<const control::AttitudeReference> reference; ///< null: inertial hold, identity
  std::optional<control::BrouwerLyddane> orbit;
  double epochJulianDate = 2451545.0; ///< t = 0 (TT), for the Sun
  double timeScale = 1;               ///< seconds per time unit of the run
};

/// Physical kind of a recorded signal (units from the run's unit system).
enum class SignalKind {
  Angle,
  AngularRate,
  Torque,
  TorqueRate,
  Force,
  Impulse,
  AngularMomentum,
  Energy,
  Length,
  Dimensionless
};

struct SignalInfo {
  std::string name;
  SignalKind kind = SignalKind::Dimensionless;
};

class ControlLoop {
public:
  /// The loop around `structure` (which must outlive it).
  ControlLoop(CoupledSystem& structure, Guidance guidance);
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;
  ~ControlLoop();

  /// Reaction jets (eq. 26-27): mounts in the parameters' jet order. samplePeriod > 0: discrete.
  void addReactionJets(std::string name, control::ReactionJetParameters parameters,
                       AttitudeSensor sensor, std::vector<JetMount> mounts,
                       double samplePeriod = 0);
  /// The simplified CMG (Figure 9), its torque on the station at `grid` (flexible station).
  void addCmg(std::string name, control::SimplifiedCmgParameters parameters, AttitudeSensor sensor,
              std::optional<std::int64_t> grid, double samplePeriod = 0);
  /// The continuous drive (Figure 7) of hinge axis `axis` (0-based) of appendage `appendage`.
  void addContinuousDrive(std::string name, control::ContinuousDriveParameters parameters,
                          std::size_t appendage, Eigen::Index axis, DriveCommand command,
                          double samplePeriod = 0);
  /// The on-off drive with Coulomb friction (Figure 8); continuous only (friction is physics).
  void addOnOffDrive(std::string name, control::OnOffDriveParameters parameters,
                     std::size_t appendage, Eigen::Index axis, DriveCommand command);
  /// A sun tracker for appendage `appendage`'s first two hinge axes, with the array normal n0
  /// in the appendage's axes; needs the guidance's orbit. Returns its index for DriveCommand.
  /// startPointed: initialState puts the hinges on the command at t0 (angles and rates).
  int addSunTracker(std::string name, std::size_t appendage, const Eigen::Vector3d& arrayNormal,
                    bool startPointed = false);

  CoupledSystem& structure() { return sys_; }
  /// The attitude reference at t (rates per time unit of the run).
  control::AttitudeState reference(double t) const;
  Eigen::Index structureSize() const { return ny_; }
  Eigen::Index stateSize() const { return ny_ + nx_; }
  std::size_t systemCount() const;
  const std::string& systemName(std::size_t i) const;
  const std::vector<SignalInfo>& signals(std::size_t i) const;
  std::size_t trackerCount() const;
  const std::string& trackerName(std::size_t i) const;
  const std::vector<SignalInfo>& trackerSignals(std::size_t i) const;
  /// The orbit's recorded signals (its position), after the systems' and trackers'; none without
  /// an orbit.
  const std::vector<SignalInfo>& orbitSignals() const { return orbitSignals_; }

  /// y = [ys; x(t0)]: every block initialised from the sensors at (t0, ys), hinges held where a
  /// drive starts stuck (their speeds zeroed in the returned state).
  Eigen::VectorXd initialState(double t0, const Eigen::VectorXd& ys);
  /// y' = F(t, y), the controllers' outputs applied; no heap allocation.
  EvaluationStatus derivatives(double t, const double* y, double* ydot);
  int eventCount() const { return ng_; }
  /// "<system>.<k>": switching function k of that system's block (its header lists them).
  std::string eventName(int function) const;
  EvaluationStatus events(double t, const double* y, double* g);
  /// Each block's mode change at an event; a hinge that sticks is held (its speed zeroed) and
  /// one that slips released.
  void onEvent(double t, Eigen::VectorXd& y, const std::vector<int>& crossed);
  /// The drives' command-history breakpoints and the discrete blocks' sample times up to
  /// `duration`, sorted, without repeats.
  std::vector<double> controlBreakpoints(double duration) const;
  /// The structure's force breakpoints and the controlBreakpoints.
  std::vector<double> breakpoints(double duration) const;
  /// At a breakpoint: the discrete blocks whose sample time it is take their sample.
  void atBreakpoint(double t, Eigen::VectorXd& y);
  /// The structure's snapshot, with controlSignals (signals' order: systems, trackers, orbit) and
  /// controlTorque (the control systems' torque on the station about its centre of mass, S).
  EvaluationStatus snapshot(double t, const Eigen::VectorXd& y, Snapshot& out);
  /// The discrete state's size (the header's "Checkpoints"), its values, and the loop set back to
  /// them after initialState; ControlLoopError naming the system if they do not fit.
  std::size_t discreteSize() const;
  std::vector<double> saveDiscrete() const;
  void restoreDiscrete(const std::vector<double>& saved);
  /// The fixed-step integrators' Newton blocks at (t, y), by differences: J = dx'/dx (nx x nx),
  /// B = dQ/dx (nu x nx: the actuators' generalized forces, CoupledSystem::controlForce) and
  /// F = dx'/du + c dx'/dq (nx x nu: the coordinates move with the speeds as q = q0 + c u over a
  /// step). Leaves the loop's signals and the control force at y.
  void jacobians(double t, const double* y, double c, Eigen::MatrixXd& J, Eigen::MatrixXd& B,
                 Eigen::MatrixXd& F);

private:
  struct System;
  struct Tracker;
  /// Attitude command and guidance at t (reference state, sun), into the work storage.
  void guide(double t, const double* y);
  /// The inputs of every block at (t, y); T_h from the structure's held hinges.
  void sense(double t, const double* y);
  /// Actuator outputs into the structure's generalized forces.
  void actuate(double t, const double* y);
  /// The on-off drives' holding-torque inputs from the structure's last evaluation.
  void readHoldingTorques();
  /// The blocks' state rates and the drives' work rates (nx values) at the present inputs.
  void blockRates(double t, const double* y, double* xdot) const;
  void addSystem(std::unique_ptr<System> s);
  /// A drive's hinge, command (checked against the trackers) and sensed signals.
  void wireDrive(System& s, std::size_t appendage, Eigen::Index axis, DriveCommand command,
                 const std::string& who) const;

  CoupledSystem& sys_;
  Guidance guidance_;
  Eigen::Index ny_ = 0, nx_ = 0;
  int ng_ = 0;
  std::vector<std::unique_ptr<System>> systems_;
  std::vector<std::unique_ptr<Tracker>> trackers_;
  std::vector<SignalInfo> orbitSignals_;
  // Work storage.
  control::AttitudeState reference_;
  double guidedTime_ = std::numeric_limits<double>::quiet_NaN(); // guide()'s last t
  Eigen::Vector3d sunInertial_ = Eigen::Vector3d::UnitX(), sunRateInertial_, sunPosition_;
  Eigen::Vector3d position_;
  bool needsHolding_ = false;
  Eigen::VectorXd ydWork_, yWork_, jf0_, jf1_, q0_, q1_;
  std::vector<double> gWork_;
};

} // namespace flexdyn::solve
