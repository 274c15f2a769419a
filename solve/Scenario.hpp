#pragma once
// The scenario file (TOML, docs/scenario.md): the structural part — [units], [station],
// [[appendage]] and the step [load] of `flexdyn system-modes --initial-response`.
//
// Reading is in two steps, so that later solver sections (integration, control, orbit) extend
// the same file and struct without touching the structural checks:
//   readScenario / parseScenario  syntax, types, values and unknown keys (no file access);
//   buildStructure                opens the databases, checks units, components, grids and
//                                 modes, and assembles the linear system (synth::LinearAssembly).
// Every error is a ScenarioError carrying file, line, column and the key, e.g.
//   "case.toml:12:15: appendage[2].attach_grid: grid 99 is not in station component core".

#include "control/BrouwerLyddane.hpp"
#include "control/ContinuousArrayDrive.hpp"
#include "control/OnOffArrayDrive.hpp"
#include "control/ReactionJetControl.hpp"
#include "control/SimplifiedCmg.hpp"
#include "synth/ComponentModes.hpp"
#include "synth/LinearAssembly.hpp"
#include "synth/ModeSelection.hpp"

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace flexdyn::solve {

/// Where a value is in the scenario file (1-based line and column; 0 when unknown).
struct SourcePosition {
  std::string file;
  int line = 0, column = 0;
};

/// Bad scenario input. what() = "<file>:<line>:<column>: <key>: <message>".
class ScenarioError : public std::runtime_error {
public:
  ScenarioError(const SourcePosition& where, std::string key, std::string message);

  const std::string& file() const { return where_.file; }
  int line() const { return where_.line; }
  int column() const { return where_.column; }
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

private:
  SourcePosition where_;
  std::string key_, message_;
};

// ---------------------------------------------------------------------------------------------
// Solver keys (docs/scenario.md "Simulation"): read with the structural part, checked against
// the model by solve/SimulationSetup.hpp.

/// A section cut of an appendage: the cut's grid and the grids outboard of it.
struct CutSpec {
  std::string name;
  std::int64_t grid = 0;
  std::vector<std::int64_t> outboard;
  SourcePosition at, gridAt, outboardAt;
};

/// [[appendage]] keys of the solver.
struct AppendageSolverSpec {
  std::vector<std::string> hingeTorque; // one force-history spec per hinge axis
  SourcePosition hingeTorqueAt;
  std::vector<double> damping; // g: one value or one per mode
  SourcePosition dampingAt;
  std::vector<CutSpec> cuts;
};

/// [simulation]
struct SimulationSpec {
  bool present = false;
  double duration = 0, outputInterval = 0;
  std::string integrator = "adams"; // "adams" | "bdf" | "newmark" | "generalized-alpha"
  SourcePosition integratorAt;
  double rtol = 1e-8, atol = 1e-10, maxStep = 0, step = 0;
  double rhoInfinity = 0.8; // generalized-alpha
  std::int64_t massUpdateSteps = 0;
  bool motionDependentTerms = false;
  bool spinStiffening = false; // include_spin_stiffening (needs motionDependentTerms)
  SourcePosition spinStiffeningAt;
  double summaryInterval = 0;
  SourcePosition at, durationAt;
};

/// [spin]: the artificial-G case (solve/ArtificialGravitySystem.hpp): a rigid station spinning
/// steadily at rate about axis (S axes, through the system's centre of mass) with its appendages
/// fixed, each described by its complex modes at that spin.
/// [spin.wobble_damper]: the single-gimbal CMG of eq. 28-29 (solve::WobbleDamper).
struct WobbleDamperSpec {
  double momentum = 0, gimbalInertia = 0, spring = 0, damping = 0;
  Eigen::Vector3d momentumDirection = Eigen::Vector3d::UnitX(); // S axes, at gimbal angle 0
  double initialAngle = 0;                                      // rad
  SourcePosition at;
};

struct SpinSpec {
  bool present = false;
  double rate = 0;                                                   // rad per time unit, > 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();                   // unit, S axes
  Eigen::Vector3d initialRatePerturbation = Eigen::Vector3d::Zero(); // added to omega, S axes
  std::optional<WobbleDamperSpec> wobbleDamper;
  SourcePosition at, rateAt, axisAt;
  Eigen::Vector3d omega() const { return rate * axis; }
};

/// [[force]]: force and/or torque at a station grid or point, scaled by a history.
struct ForceSpec {
  std::optional<std::int64_t> grid;
  std::optional<Eigen::Vector3d> point;
  bool inertialAxes = false;
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  std::string history = "step:1";
  SourcePosition at, gridAt, historyAt;
};

/// [initial.<appendage>]
struct AppendageInitialSpec {
  std::vector<double> hingeAngles, hingeRates, modes, modeRates;
  SourcePosition at;
};

/// [initial]
struct InitialSpec {
  Eigen::Vector3d position = Eigen::Vector3d::Zero(), velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();
  Eigen::Vector4d attitude{1, 0, 0, 0}; // unit quaternion w, x, y, z (S -> N)
  std::vector<double> stationModes, stationModeRates;
  std::vector<std::pair<std::string, AppendageInitialSpec>> appendages;
  SourcePosition at, stationModesAt, stationModeRatesAt;
};

/// [[internal_loads]]: eq. 25, LOADS = LA X'' + LB X' + LC X + LD f + LE, matrices from CSV.
struct InternalLoadsSpec {
  std::string name;
  std::array<std::filesystem::path, 5> files; // LA..LE, empty when not given
  std::array<SourcePosition, 5> fileAt;
  SourcePosition at;
};

// ---------------------------------------------------------------------------------------------
// Control keys (docs/scenario.md "Control systems"): the zero-G station's control systems
// (solve/ControlLoop.hpp), read with the rest, checked against the model by the set-up.

/// [orbit]: Brouwer mean elements at the epoch (SI, radians), the epoch and the zonal field.
struct OrbitSpec {
  control::OrbitalElements elements;
  control::EarthZonalModel earth;
  double epochJulianDate = 0;
  SourcePosition at;
};

/// [attitude_reference]: inertial hold (I onto the held axes) or LVLH hold along the orbit.
struct AttitudeReferenceSpec {
  bool lvlh = false;
  bool startAtReference = false; // the station starts on it: attitude and rate at t = 0
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  SourcePosition at;
};

/// [[control.reaction_jets.jet]]: where the jet sits (station grid or point) and its thrust's
/// direction (S axes, normalised).
struct JetMountSpec {
  std::optional<std::int64_t> grid;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  SourcePosition gridAt;
};

/// An attitude controller's name, sensor (a station grid, or the rigid station's axes) and
/// sample period (0: continuous).
struct AttitudeControllerSpec {
  std::string name;
  std::optional<std::int64_t> sensorGrid;
  double samplePeriod = 0;
  SourcePosition at, sensorGridAt;
};

/// [[control.reaction_jets]]
struct ReactionJetsSpec : AttitudeControllerSpec {
  control::ReactionJetParameters parameters;
  std::vector<JetMountSpec> mounts; // one per parameters.jets
};

/// [[control.cmg]]; a channel's inertia 0 stands for the structure's (the set-up computes it).
struct CmgSpec : AttitudeControllerSpec {
  std::optional<std::int64_t> grid;
  control::SimplifiedCmgParameters parameters;
  std::vector<SourcePosition> channelAt;
  SourcePosition gridAt;
};

/// [[control.sun_tracker]]
struct SunTrackerSpec {
  std::string name, appendage;
  Eigen::Vector3d arrayNormal = Eigen::Vector3d::UnitZ(); // appendage axes
  bool startPointed = false; // the hinges start on the command at t = 0
  SourcePosition at;
};

/// [[control.array_drive]]: its hinge, its type's constants and its command (an angle history,
/// or a sun tracker's angle).
struct ArrayDriveSpec {
  std::string name, appendage;
  Eigen::Index axis = 0; // 0-based hinge axis
  bool onOff = false;
  std::string command;                // force-history spec (rad), or
  std::optional<double> commandAngle; // a constant (rad), or
  std::string sunTracker;             // a sun tracker's angle
  int trackerAxis = 0;                // 0-based
  control::ContinuousDriveParameters continuous;
  control::OnOffDriveParameters onOffParameters;
  double samplePeriod = 0;
  SourcePosition at;
};

/// [control]
struct ControlSpec {
  std::vector<ReactionJetsSpec> reactionJets;
  std::vector<CmgSpec> cmgs;
  std::vector<SunTrackerSpec> sunTrackers;
  std::vector<ArrayDriveSpec> arrayDrives;
  SourcePosition at;
  bool empty() const {
    return reactionJets.empty() && cmgs.empty() && sunTrackers.empty() && arrayDrives.empty();
  }
};

/// Which modes of a component to retain: its stored selection, all of them, or a list of
/// 1-based mode numbers.
struct ModeChoice {
  enum class Kind { Selected, All, List };
  Kind kind = Kind::All;
  std::vector<std::int64_t> numbers; // 1-based, Kind::List
  SourcePosition at;
};

/// select = { ... } of a deck: `flexdyn select`'s criteria (synth/ModeSelection.hpp) on the
/// MPF ranking (target, threshold) or the frequencies (fmax, modes, nmodes).
struct DeckSelection {
  synth::SelectionRequest request;
  std::vector<synth::Direction> directions;  // target, threshold; empty: every participating one
  std::optional<std::int64_t> interfaceGrid; // default: the cantilever's interface grid
  SourcePosition at;
};

/// A component built from a deck on the way (`flexdyn modes`' options and defaults) into the
/// scenario's cache database (solve/ComponentCache.hpp).
struct DeckSource {
  std::filesystem::path deck; // as resolved against the scenario's folder
  std::optional<int> nmodes;
  std::optional<double> fmax;
  std::optional<std::pair<double, double>> band;
  std::optional<int> spc, mpc, interfaceGrid;
  std::string normalize = "mass";
  double damping = 0; // g of every mode: the section's damping when it is one number
  std::optional<DeckSelection> select;
  SourcePosition deckAt;
};

/// A database component named in the scenario (paths are relative to the scenario's folder).
/// With `deck`, database and component name its entry in the cache database.
struct ComponentRef {
  std::string section;            // "station" or "appendage[2]": the key path in messages
  std::filesystem::path database; // as resolved against the scenario's folder
  std::string component;
  ModeChoice modes;
  SourcePosition databaseAt, componentAt;
  std::optional<DeckSource> deck;
};

/// A deck-based component as the scenario's cache holds it (solve/ComponentCache.hpp).
struct CacheEntry {
  std::string section; // "station" or "appendage[2]"
  std::filesystem::path deck, cache;
  std::string component, key;
  bool built = false; // false: reused
};

struct StationSpec {
  std::string name = "station";
  std::optional<ComponentRef> flexible;        // free-free component, S = its basic axes
  std::optional<synth::RigidProperties> rigid; // mass (may be 0), cg and inertia about the cg
  std::string planar;                          // "", "xy", "yz" or "zx"
  synth::RigidDofMask rigidDofs = synth::kAllRigidDofs;
  SourcePosition at;
  std::vector<double> damping; // solver: structural damping g, one value or one per mode
  SourcePosition dampingAt;
};

struct AppendageSpec {
  std::string name;
  ComponentRef ref;
  std::optional<std::int64_t> attachGrid; // station grid
  Eigen::Vector3d attachPoint = Eigen::Vector3d::Zero();
  Eigen::Matrix3d orientation = Eigen::Matrix3d::Identity(); // C_SJ: appendage axes -> S
  std::vector<Eigen::Vector3d> hingeAxes; // unit vectors in the attachment frame (0-3)
  SourcePosition at, attachAt, hingeAxesAt;
  AppendageSolverSpec solver;
};

/// A step force (magnitude along a unit direction, S axes) at a station grid, a station point
/// or an appendage grid.
struct LoadSpec {
  std::optional<std::int64_t> grid;
  std::optional<Eigen::Vector3d> point;
  std::string appendage; // empty: on the station
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  double magnitude = 0;
  SourcePosition at, gridAt;
  Eigen::Vector3d force() const { return magnitude * direction; }
};

struct Scenario {
  std::filesystem::path file;
  std::string text; // the file as read (recorded in results)
  synth::Units units;
  SourcePosition unitsAt;
  StationSpec station;
  std::vector<AppendageSpec> appendages;
  std::optional<LoadSpec> load;
  // Solver sections
  SimulationSpec simulation;
  SpinSpec spin;
  std::vector<ForceSpec> forces;
  InitialSpec initial;
  std::vector<InternalLoadsSpec> internalLoads;
  // Control sections
  std::optional<OrbitSpec> orbit;
  std::optional<AttitudeReferenceSpec> attitudeReference;
  ControlSpec control;
  /// Any of [orbit], [attitude_reference], [control]: the run closes a ControlLoop.
  bool hasControl() const { return orbit || attitudeReference || !control.empty(); }
};

/// Reads and checks a scenario file (no database is opened). Throws ScenarioError.
Scenario readScenario(const std::filesystem::path& file);
/// Same, from text; `file` names it in messages and anchors relative database paths.
Scenario parseScenario(std::string_view text, const std::filesystem::path& file);

/// Every appendage's component from its database (units checked, each database opened once),
/// without building the linear assembly (the spinning station takes complex modes). Throws
/// ScenarioError as buildStructure does.
/// Deck-based components are built or reused first (updateComponentCache); `cache`, when given,
/// receives their entries.
std::vector<std::shared_ptr<const synth::ComponentModes>>
readAppendageComponents(const Scenario& scenario, std::vector<CacheEntry>* cache = nullptr);

/// The structural model of a scenario: the linear assembly and, when the scenario has a
/// [load], its generalized force vector.
struct Structure {
  synth::LinearAssembly assembly;
  std::optional<Eigen::VectorXd> load;
  std::vector<CacheEntry> cache; // the deck-based components, built or reused on the way
};

/// Builds or reuses the deck-based components (updateComponentCache), opens every database and
/// builds the linear assembly. Throws ScenarioError for a missing
/// database or component, units that disagree, a grid that is not there, a mode choice the
/// component cannot satisfy, or a system the assembly rejects.
Structure buildStructure(const Scenario& scenario);

} // namespace flexdyn::solve
