#include "solve/SimulationSetup.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

namespace flexdyn::solve {

namespace {

bool hasGrid(const synth::ComponentModes& c, std::int64_t g) {
  for (std::int64_t id : c.nodes.id)
    if (id == g) return true;
  return false;
}

/// The appendage's section cuts, their grids checked against its component.
std::vector<SectionCut> sectionCuts(const AppendageSpec& a, const synth::ComponentModes& m) {
  std::vector<SectionCut> cuts;
  for (std::size_t c = 0; c < a.solver.cuts.size(); ++c) {
    const CutSpec& cut = a.solver.cuts[c];
    const std::string key = a.ref.section + ".cut[" + std::to_string(c + 1) + "]";
    if (!hasGrid(m, cut.grid))
      throw ScenarioError(cut.gridAt, key + ".grid",
                          "grid " + std::to_string(cut.grid) + " is not in appendage " + a.name);
    for (std::int64_t g : cut.outboard)
      if (!hasGrid(m, g))
        throw ScenarioError(cut.outboardAt, key + ".outboard",
                            "grid " + std::to_string(g) + " is not in appendage " + a.name);
    cuts.push_back({cut.name, cut.grid, cut.outboard});
  }
  return cuts;
}

/// One g for every mode, or one per mode.
std::optional<Eigen::VectorXd> dampingOf(const std::vector<double>& g, Eigen::Index n,
                                         const SourcePosition& at, const std::string& key) {
  if (g.empty()) return std::nullopt;
  if (g.size() == 1) return Eigen::VectorXd::Constant(n, g[0]);
  if (static_cast<Eigen::Index>(g.size()) != n)
    throw ScenarioError(at, key,
                        std::to_string(g.size()) + " values for " + std::to_string(n) +
                            " retained modes (give one value or one per mode)");
  return Eigen::Map<const Eigen::VectorXd>(g.data(), n);
}

void fill(Eigen::VectorXd& y, Eigen::Index offset, const std::vector<double>& v, Eigen::Index n,
          const SourcePosition& at, const std::string& key, const std::string& what) {
  if (v.empty()) return;
  if (static_cast<Eigen::Index>(v.size()) != n)
    throw ScenarioError(at, key,
                        std::to_string(v.size()) + " values for " + std::to_string(n) + " " + what);
  for (Eigen::Index i = 0; i < n; ++i) y[offset + i] = v[static_cast<std::size_t>(i)];
}

/// A station grid on a flexible station, none on a rigid one (`rigidHint`: what to give instead).
void checkStationGrid(const synth::ComponentModes* sc, Eigen::Index stationModes,
                      const std::optional<std::int64_t>& grid, const SourcePosition& at,
                      const std::string& key, const std::string& what,
                      const std::string& rigidHint) {
  if (grid) {
    if (!sc) throw ScenarioError(at, key, "the station is rigid and has no grids: " + rigidHint);
    if (!hasGrid(*sc, *grid))
      throw ScenarioError(
          at, key, "grid " + std::to_string(*grid) + " is not in station component " + sc->name);
  } else if (stationModes > 0) {
    throw ScenarioError(at, key, what + " on a flexible station must be at a grid");
  }
}

/// The structural [load] (a step) and every [[force]], on the station (`sc`: its component, null
/// for a rigid one).
std::vector<StationForce> buildForces(const Scenario& s, const synth::ComponentModes* sc,
                                      Eigen::Index stationModes, std::vector<std::string>& labels) {
  std::vector<StationForce> forces;
  auto checkGrid = [&](const std::optional<std::int64_t>& grid, const SourcePosition& at,
                       const std::string& key) {
    checkStationGrid(sc, stationModes, grid, at, key, "a force", "give point");
  };
  if (s.load) {
    const LoadSpec& l = *s.load;
    if (!l.appendage.empty())
      throw ScenarioError(l.at, "load.appendage",
                          "simulate applies forces at station grids only; move the load to the "
                          "station or use system-modes");
    checkGrid(l.grid, l.gridAt, l.grid ? "load.grid" : "load.point");
    StationForce f;
    f.grid = l.grid;
    f.point = l.point.value_or(Eigen::Vector3d::Zero());
    f.force = l.force();
    f.history = ForceHistory(StepForce{1.0, 0.0});
    forces.push_back(std::move(f));
    labels.push_back("load (step " + std::to_string(l.magnitude) + ")");
  }
  for (std::size_t k = 0; k < s.forces.size(); ++k) {
    const ForceSpec& fs = s.forces[k];
    const std::string key = "force[" + std::to_string(k + 1) + "]";
    checkGrid(fs.grid, fs.gridAt, key + (fs.grid ? ".grid" : ".point"));
    StationForce f;
    f.grid = fs.grid;
    f.point = fs.point.value_or(Eigen::Vector3d::Zero());
    f.inertialAxes = fs.inertialAxes;
    f.force = fs.force;
    f.torque = fs.torque;
    try {
      f.history = ForceHistory::parse(fs.history, s.file.parent_path());
    } catch (const ForceHistoryError& e) {
      throw ScenarioError(fs.historyAt, key + ".history", e.what());
    }
    forces.push_back(std::move(f));
    labels.push_back(key + " (" +
                     (fs.grid ? "grid " + std::to_string(*fs.grid) : std::string("point")) + ", " +
                     (fs.inertialAxes ? "inertial" : "station") + " axes, " + fs.history + ")");
  }

  return forces;
}

/// The index of the appendage named `name` (the scenario reader checked that there is one).
std::size_t appendageOf(const CoupledSystem& sys, const std::string& name) {
  std::size_t j = 0;
  while (sys.appendageName(j) != name) ++j;
  return j;
}

/// The structure's inertia about its centre of mass at rest, S axes: the rotational block of
/// M(restState) (about O_S) moved to the centre of mass.
Eigen::Matrix3d structureInertia(CoupledSystem& sys) {
  const Eigen::VectorXd y = sys.restState();
  const Eigen::Matrix3d about0 = sys.massMatrix(y).block<3, 3>(3, 3);
  const Eigen::Vector3d c = sys.centreOfMass(y); // R_o = 0, C_0 = I
  return about0 -
         sys.totalMass() * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
}

/// [orbit], [attitude_reference] and [control]'s systems around `sys` (docs/scenario.md
/// "Control systems"): the sun trackers first (the drives name them), then the jets, the CMGs
/// and the drives in file order.
std::unique_ptr<ControlLoop> buildControlLoop(const Scenario& s, CoupledSystem& sys,
                                              const synth::ComponentModes* sc) {
  Guidance g;
  if (s.orbit) {
    g.orbit.emplace(s.orbit->elements, s.orbit->earth);
    g.epochJulianDate = s.orbit->epochJulianDate;
  }
  if (s.attitudeReference) {
    if (s.attitudeReference->lvlh)
      g.reference = std::make_shared<control::LvlhHold>(*g.orbit);
    else
      g.reference = std::make_shared<control::InertialHold>(s.attitudeReference->orientation);
  }
  auto loop = std::make_unique<ControlLoop>(sys, std::move(g));
  const Eigen::Index ns = sys.stationModeCount();
  // The loop's and the structure's wiring errors (std::invalid_argument) at the section.
  const auto wire = [](const SourcePosition& at, const std::string& key, auto&& add) {
    try {
      add();
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(at, key, e.what());
    }
  };
  const auto sensorAt = [&](const std::optional<std::int64_t>& grid, const SourcePosition& at,
                            const std::string& key) {
    checkStationGrid(sc, ns, grid, at, key + ".sensor_grid", "an attitude sensor",
                     "leave out sensor_grid (the station's axes)");
    return AttitudeSensor{grid};
  };
  const ControlSpec& c = s.control;

  std::map<std::string, int> trackers;
  for (std::size_t i = 0; i < c.sunTrackers.size(); ++i) {
    const SunTrackerSpec& t = c.sunTrackers[i];
    wire(t.at, "control.sun_tracker[" + std::to_string(i + 1) + "]", [&] {
      trackers[t.name] =
          loop->addSunTracker(t.name, appendageOf(sys, t.appendage), t.arrayNormal, t.startPointed);
    });
  }
  for (std::size_t i = 0; i < c.reactionJets.size(); ++i) {
    const ReactionJetsSpec& r = c.reactionJets[i];
    const std::string key = "control.reaction_jets[" + std::to_string(i + 1) + "]";
    const AttitudeSensor sensor = sensorAt(r.sensorGrid, r.sensorGridAt, key);
    std::vector<JetMount> mounts;
    for (std::size_t k = 0; k < r.mounts.size(); ++k) {
      const JetMountSpec& m = r.mounts[k];
      const std::string jet = key + ".jet[" + std::to_string(k + 1) + "]";
      checkStationGrid(sc, ns, m.grid, m.gridAt, jet + (m.grid ? ".grid" : ".point"), "a jet",
                       "give point");
      mounts.push_back({m.grid, m.point, m.direction});
    }
    wire(r.at, key,
         [&] { loop->addReactionJets(r.name, r.parameters, sensor, mounts, r.samplePeriod); });
  }
  std::optional<Eigen::Matrix3d> inertia;
  for (std::size_t i = 0; i < c.cmgs.size(); ++i) {
    const CmgSpec& m = c.cmgs[i];
    const std::string key = "control.cmg[" + std::to_string(i + 1) + "]";
    const AttitudeSensor sensor = sensorAt(m.sensorGrid, m.sensorGridAt, key);
    checkStationGrid(sc, ns, m.grid, m.gridAt, key + ".grid", "the CMG's torque",
                     "leave out grid (the torque acts on the station as a whole)");
    control::SimplifiedCmgParameters p = m.parameters;
    for (std::size_t k = 0; k < p.channels.size(); ++k) {
      control::CmgChannel& ch = p.channels[k];
      if (ch.inertia > 0) continue;
      if (!inertia) inertia = structureInertia(sys);
      ch.inertia = (*inertia)(ch.axis, ch.axis);
      if (!(ch.inertia > 0))
        throw ScenarioError(m.channelAt[k], key + ".channel[" + std::to_string(k + 1) + "]",
                            "the structure has no inertia about this axis: give inertia");
    }
    wire(m.at, key, [&] { loop->addCmg(m.name, p, sensor, m.grid, m.samplePeriod); });
  }
  for (std::size_t i = 0; i < c.arrayDrives.size(); ++i) {
    const ArrayDriveSpec& d = c.arrayDrives[i];
    const std::string key = "control.array_drive[" + std::to_string(i + 1) + "]";
    DriveCommand command;
    if (!d.sunTracker.empty()) {
      command.tracker = trackers.at(d.sunTracker);
      command.trackerAxis = d.trackerAxis;
    } else if (d.commandAngle) {
      command.angle = ForceHistory(StepForce{*d.commandAngle, 0.0});
    } else {
      command.angle = ForceHistory::parse(d.command, s.file.parent_path()); // checked when read
    }
    const std::size_t j = appendageOf(sys, d.appendage);
    wire(d.at, key, [&] {
      if (d.onOff)
        loop->addOnOffDrive(d.name, d.onOffParameters, j, d.axis, std::move(command));
      else
        loop->addContinuousDrive(d.name, d.continuous, j, d.axis, std::move(command),
                                 d.samplePeriod);
    });
  }
  return loop;
}

std::vector<std::string> databasesOf(const Scenario& s) {
  std::set<std::string> dbs;
  if (s.station.flexible) dbs.insert(s.station.flexible->database.string());
  for (const AppendageSpec& a : s.appendages) dbs.insert(a.ref.database.string());
  return {dbs.begin(), dbs.end()};
}

/// [simulation]'s integration keys.
void integrationOptions(const Scenario& s, SimulationSetup& out) {
  const SimulationSpec& m = s.simulation;
  out.options.duration = m.duration;
  out.options.outputInterval = m.outputInterval;
  out.options.integrator = integratorFromString(m.integrator).value(); // checked by the reader
  out.options.step = m.step;
  out.options.rhoInfinity = m.rhoInfinity;
  out.options.rtol = m.rtol;
  out.options.atol = m.atol;
  out.options.maxStep = m.maxStep;
  out.options.massUpdateSteps = static_cast<int>(m.massUpdateSteps);
  out.summaryInterval = m.summaryInterval;
}

std::string number(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

/// The artificial-G case ([spin]): the checks of docs/scenario.md "Spinning station".
SimulationSetup buildSpinning(const Scenario& s) {
  const SpinSpec& spin = s.spin;
  const StationSpec& st = s.station;
  if (st.flexible)
    throw ScenarioError(st.flexible->databaseAt, "station.database",
                        "complex modes of a free-free station are not available yet: a spinning "
                        "station ([spin], line " +
                            std::to_string(spin.at.line) + ") is rigid (mass, cg, inertia)");
  if (!st.planar.empty() || st.rigidDofs != synth::kAllRigidDofs)
    throw ScenarioError(st.at, st.planar.empty() ? "station.rigid_dofs" : "station.planar",
                        "a spinning station moves in all six rigid coordinates");
  if (!st.damping.empty())
    throw ScenarioError(st.dampingAt, "station.damping", "a rigid station has no modes");
  if (!s.initial.at.file.empty()) {
    const InitialSpec& ic = s.initial;
    if (ic.rate != Eigen::Vector3d::Zero())
      throw ScenarioError(ic.at, "initial.rate",
                          "a spinning station starts in its steady spin ([spin] rate and axis): "
                          "perturb it with spin.initial_rate_perturbation");
    if (!ic.stationModes.empty() || !ic.stationModeRates.empty())
      throw ScenarioError(ic.stationModesAt, "initial.station_modes",
                          "a rigid station has no modes");
    if (!ic.appendages.empty())
      throw ScenarioError(ic.appendages.front().second.at, "initial." + ic.appendages.front().first,
                          "a spinning appendage starts at its steady deflection (Z1 = Z2 = 0)");
  }
  if (!s.internalLoads.empty())
    throw ScenarioError(s.internalLoads.front().at, "internal_loads[1]",
                        "eq. 25's X is the zero-G system's coordinates: not available with [spin]");

  SimulationSetup out;
  out.units = s.units;
  out.databases = databasesOf(s);
  out.spin = spin.omega();
  std::vector<StationForce> forces = buildForces(s, nullptr, 0, out.forceLabels);

  SpinningStation station;
  station.name = st.name;
  station.mass = st.rigid->mass;
  station.cg = st.rigid->cg;
  station.inertia = st.rigid->inertia;
  station.nominalSpin = spin.omega();

  const auto components = readAppendageComponents(s, &out.cache);
  std::vector<SpinningAppendage> appendages;
  for (std::size_t j = 0; j < s.appendages.size(); ++j) {
    const AppendageSpec& a = s.appendages[j];
    const std::string key = a.ref.section;
    if (!a.hingeAxes.empty())
      throw ScenarioError(a.hingeAxesAt, key + ".hinge_axes",
                          "a spinning station's appendages are fixed (hinges locked)");
    if (a.attachGrid)
      throw ScenarioError(a.attachAt, key + ".attach_grid",
                          "the station is rigid and has no grids: give attach_point");
    const synth::ComponentModes& c = *components[j];
    const std::string who = "component " + a.ref.component + " in " + a.ref.database.string();
    if (!c.complexModes)
      throw ScenarioError(a.ref.componentAt, key + ".component",
                          who + " has no complex modes: flexdyn modes DECK --interface GRID "
                                "--spin-rate W --spin-axis X,Y,Z (the spin in its axes)");
    const synth::ComplexModes& x = *c.complexModes;
    if (!x.interface || !x.interfaceGrid)
      throw ScenarioError(a.ref.componentAt, key + ".component",
                          who + ": its complex modes have no interface coefficients (a "
                                "cantilever's: flexdyn modes --interface GRID)");
    // Its spin, after the orientation, against [spin].
    const Eigen::Vector3d w = a.orientation * (x.spinRate * x.spinAxis);
    std::ostringstream have;
    have << "(" << w.x() << ", " << w.y() << ", " << w.z() << ")";
    if (std::abs(x.spinRate - spin.rate) > 1e-9 * spin.rate)
      throw ScenarioError(spin.rateAt, "spin.rate",
                          "appendage " + a.name + ": " + who + " has complex modes at " +
                              number(x.spinRate) + " rad/" + s.units.time +
                              ", the station spins at " + number(spin.rate) +
                              ": recompute them at the station's rate");
    if ((w - spin.omega()).norm() > 1e-9 * spin.rate)
      throw ScenarioError(spin.axisAt, "spin.axis",
                          "appendage " + a.name + ": " + who + " spins about " + have.str() +
                              " in station axes (its spin axis after its orientation), not "
                              "about [spin] axis: recompute its modes with that --spin-axis or "
                              "change its orientation");
    if (x.interface->steadyForce.size() == 0)
      throw ScenarioError(a.ref.componentAt, key + ".component",
                          who + ": its complex modes lack the steady force and deflection and "
                                "G, K_c (written by an older flexdyn modes): recompute them");
    SpinningAppendage in;
    in.name = a.name;
    in.component = c;
    in.cuts = sectionCuts(a, c);
    in.attach = a.attachPoint;
    in.Csj = a.orientation;
    const auto npairs = x.frequencyHz.size();
    switch (a.ref.modes.kind) {
    case ModeChoice::Kind::Selected:
      throw ScenarioError(a.ref.modes.at, key + ".modes",
                          "a spinning appendage retains pairs of complex modes: \"all\" or a "
                          "list of 1-based pair numbers (\"selected\" is a real-mode "
                          "selection)");
    case ModeChoice::Kind::All:
      for (Eigen::Index k = 0; k < npairs; ++k) in.pairs.push_back(k);
      break;
    case ModeChoice::Kind::List:
      for (std::int64_t k : a.ref.modes.numbers) {
        if (k > npairs)
          throw ScenarioError(a.ref.modes.at, key + ".modes",
                              "pair " + std::to_string(k) + " is not among the " +
                                  std::to_string(npairs) + " complex-mode pairs of " + who);
        in.pairs.push_back(k - 1);
      }
      break;
    }
    if (const auto g = dampingOf(a.solver.damping, static_cast<Eigen::Index>(in.pairs.size()),
                                 a.solver.dampingAt, key + ".damping"))
      for (std::size_t k = 0; k < in.pairs.size(); ++k)
        in.component.complexModes->damping[in.pairs[k]] = (*g)[static_cast<Eigen::Index>(k)];
    appendages.push_back(std::move(in));
  }

  std::optional<WobbleDamper> damper;
  if (const auto& w = spin.wobbleDamper)
    damper =
        WobbleDamper{w->momentum, w->gimbalInertia, w->spring, w->damping, w->momentumDirection};
  try {
    out.spinning = std::make_unique<ArtificialGravitySystem>(
        std::move(station), std::move(appendages), std::move(forces), damper);
  } catch (const CoupledSystemError& e) {
    // The class names the appendage: an axis that misses the system's centre of mass is the
    // attach point's (or the station's cg), a singular mass the station's.
    const std::string m = e.what();
    if (m.rfind("wobble damper:", 0) == 0)
      throw ScenarioError(spin.wobbleDamper->at, "spin.wobble_damper", m);
    for (const AppendageSpec& a : s.appendages)
      if (m.rfind("appendage " + a.name + ":", 0) == 0 ||
          m.rfind("appendage " + a.name + " ", 0) == 0)
        throw ScenarioError(a.attachAt, a.ref.section + ".attach_point", m);
    throw ScenarioError(st.at, "station.mass", m);
  }
  ArtificialGravitySystem& sys = *out.spinning;

  // The steady spin, perturbed; the centre of mass at initial.position, moving at
  // initial.velocity, the station at initial.attitude.
  const InitialSpec& ic = s.initial;
  Eigen::VectorXd y = sys.steadyState();
  const Eigen::Vector4d q = ic.attitude;
  y.segment<4>(3) = q;
  const Eigen::Matrix3d C0 = CoupledSystem::attitude(y.data());
  const Eigen::Vector3d omega = spin.omega() + spin.initialRatePerturbation;
  const Eigen::Vector3d c = sys.systemCentreOfMass();
  y.head<3>() = ic.position - C0 * c;
  y.segment<3>(7) = ic.velocity - C0 * omega.cross(c);
  y.segment<3>(10) = omega;
  if (spin.wobbleDamper) y[sys.damperOffset()] = spin.wobbleDamper->initialAngle;
  out.initialState = y;
  integrationOptions(s, out);
  return out;
}

} // namespace

/// y[i] of the zero-G state [q; u; the controllers' x] by name, for failure messages: q is
/// [R_o, quaternion, then one per speed after the six rigid ones], u the speeds.
std::string coordinateName(const CoupledSystem& sys, Eigen::Index i) {
  static const char* const xyz[] = {"x", "y", "z"};
  static const char* const wxyz[] = {"w", "x", "y", "z"};
  if (i >= sys.stateSize()) return "control state " + std::to_string(i - sys.stateSize() + 1);
  const bool rate = i >= sys.nq();
  Eigen::Index s = rate ? i - sys.nq() : i;
  if (!rate && s < 3) return std::string("position ") + xyz[s];
  if (!rate && s < 7) return std::string("attitude quaternion ") + wxyz[s - 3];
  if (rate && s < 6) return std::string(s < 3 ? "velocity " : "body rate ") + xyz[s % 3];
  if (!rate) --s; // the coordinate of speed s
  const std::string suffix = rate ? " rate" : "";
  const auto within = [s](Eigen::Index from, Eigen::Index n) { return s >= from && s < from + n; };
  if (within(6, sys.stationModeCount()))
    return sys.stationName() + " mode " + std::to_string(s - 5) + suffix;
  for (std::size_t j = 0; j < sys.appendageCount(); ++j) {
    if (within(sys.hingeOffset(j), sys.hingeCount(j)))
      return sys.appendageName(j) + " hinge axis " + std::to_string(s - sys.hingeOffset(j) + 1) +
             suffix;
    if (within(sys.modeOffset(j), sys.modeCount(j)))
      return sys.appendageName(j) + " mode " + std::to_string(s - sys.modeOffset(j) + 1) + suffix;
  }
  return "y[" + std::to_string(i) + "]";
}

namespace {

/// The fixed step's warning when it does not resolve the highest mode kept (fewer than 10 steps
/// per period): the mode, its frequency, the step that would, and what the trapezoidal rule does
/// to it (period lengthened to h omega / (2 atan(h omega / 2)) of itself).
std::string stepWarning(const synth::LinearAssembly& la, const SimulationOptions& o,
                        const synth::Units& u) {
  if (!fixedStep(o.integrator)) return "";
  double fMax = 0;
  std::string which;
  const auto consider = [&](const synth::ComponentModes* c, const std::vector<std::int64_t>& modes,
                            const std::string& name) {
    for (const std::int64_t m : modes)
      if (c && c->frequencyHz[m] > fMax) {
        fMax = c->frequencyHz[m];
        which = name + " mode " + std::to_string(m + 1);
      }
  };
  consider(la.station().component.get(), la.station().modes, la.station().name);
  for (std::size_t j = 0; j < la.appendageCount(); ++j)
    consider(la.appendage(j).component.get(), la.appendage(j).modes, la.appendage(j).name);
  if (!(fMax * o.step > 0.1)) return "";
  const double wh = 2 * M_PI * fMax * o.step;
  char text[400];
  std::snprintf(text, sizeof text,
                "simulation.step %g %s gives %.3g steps per period of the highest mode kept (%s, "
                "%.6g Hz): it is not resolved (its period lengthened %.3gx%s); step <= %.3g %s "
                "would resolve it (10 steps per period)",
                o.step, u.time.c_str(), 1.0 / (fMax * o.step), which.c_str(), fMax,
                wh / (2 * std::atan(wh / 2)),
                o.integrator == IntegratorKind::GeneralizedAlpha ? ", and damped" : "", 0.1 / fMax,
                u.time.c_str());
  return text;
}

/// A warning for each component whose extraction was interrupted (`flexdyn modes` stopped by a
/// signal): its modes are verified, but not all that were asked for.
void interruptedWarnings(const synth::LinearAssembly& la, std::vector<std::string>& out) {
  const auto check = [&](const synth::ComponentModes* c, const std::string& name) {
    if (c && c->interrupted())
      out.push_back(name + ": component " + c->name + " is from an interrupted extraction (" +
                    c->statusMessage + "); rerun flexdyn modes for the rest");
  };
  check(la.station().component.get(), la.station().name);
  for (std::size_t j = 0; j < la.appendageCount(); ++j)
    check(la.appendage(j).component.get(), la.appendage(j).name);
}

} // namespace

SimulationSetup buildSimulation(const Scenario& s) {
  if (!s.simulation.present)
    throw ScenarioError({s.file.string(), 1, 1}, "simulation",
                        "missing: a [simulation] table with at least duration");
  if (s.spin.present) return buildSpinning(s);
  Structure structure = buildStructure(s); // databases, components, grids, modes
  const synth::LinearAssembly& la = structure.assembly;
  const synth::StationModel& st = la.station();
  const synth::ComponentModes* sc = st.component.get();

  SimulationSetup out;
  out.units = s.units;
  out.databases = databasesOf(s);
  out.cache = std::move(structure.cache);

  std::vector<StationForce> forces = buildForces(s, sc, la.stationModeCount(), out.forceLabels);

  // Appendages: hinge axes, damping, cuts, hinge torques.
  std::vector<AppendageInput> inputs;
  std::vector<std::vector<ForceHistory>> torques;
  for (std::size_t j = 0; j < s.appendages.size(); ++j) {
    const AppendageSpec& a = s.appendages[j];
    const synth::AppendageModel& m = la.appendage(j);
    AppendageInput in{m, a.hingeAxes, std::nullopt, {}};
    in.damping = dampingOf(a.solver.damping, static_cast<Eigen::Index>(m.modes.size()),
                           a.solver.dampingAt, a.ref.section + ".damping");
    in.cuts = sectionCuts(a, *m.component);
    std::vector<ForceHistory> tq;
    for (const std::string& spec : a.solver.hingeTorque)
      tq.push_back(ForceHistory::parse(spec, s.file.parent_path()));
    torques.push_back(std::move(tq));
    inputs.push_back(std::move(in));
  }

  CoupledOptions co;
  co.motionDependentTerms = s.simulation.motionDependentTerms;
  co.spinStiffening = s.simulation.spinStiffening;
  if (co.spinStiffening)
    for (std::size_t j = 0; j < s.appendages.size(); ++j)
      if (!la.appendage(j).component->geometricStiffness)
        throw ScenarioError(s.simulation.spinStiffeningAt, "simulation.include_spin_stiffening",
                            "appendage " + s.appendages[j].name + ": component " +
                                la.appendage(j).component->name + " in " +
                                s.appendages[j].ref.database.string() +
                                " has no geometric_stiffness invariants; recompute its modes "
                                "with flexdyn modes (without --no-geometric-stiffness)");
  co.stationDamping =
      dampingOf(s.station.damping, la.stationModeCount(), s.station.dampingAt, "station.damping");
  try {
    out.system = std::make_unique<CoupledSystem>(st, std::move(inputs), std::move(forces),
                                                 std::move(torques), co);
  } catch (const CoupledSystemError& e) {
    throw ScenarioError(s.station.at, "station", e.what());
  }
  CoupledSystem& sys = *out.system;
  out.options.stateName = [&sys](Eigen::Index i) { return coordinateName(sys, i); };

  // Initial conditions.
  const InitialSpec& ic = s.initial;
  Eigen::VectorXd y = sys.restState();
  const Eigen::Index nq = sys.nq();
  y.head<3>() = ic.position;
  y.segment<4>(3) = ic.attitude;
  y.segment<3>(nq) = ic.velocity;
  y.segment<3>(nq + 3) = ic.rate;
  const Eigen::Matrix3d C0 = CoupledSystem::attitude(y.data());
  const Eigen::Vector3d vS = C0.transpose() * ic.velocity;
  for (int a = 0; a < 6; ++a)
    if (sys.rigidLocked(a) && std::abs(a < 3 ? vS[a] : ic.rate[a - 3]) > 0)
      throw ScenarioError(ic.at, a < 3 ? "initial.velocity" : "initial.rate",
                          std::string("the station's rigid coordinate ") + synth::rigidDofName(a) +
                              " is not retained (rigid_dofs/planar): its speed must be 0");
  fill(y, 7, ic.stationModes, sys.stationModeCount(), ic.stationModesAt, "initial.station_modes",
       "station modes");
  fill(y, nq + 6, ic.stationModeRates, sys.stationModeCount(), ic.stationModeRatesAt,
       "initial.station_mode_rates", "station modes");
  for (const auto& [name, ai] : ic.appendages) {
    const std::size_t j = appendageOf(sys, name);
    const std::string key = "initial." + name;
    for (std::size_t k = 0; k < ai.hingeAngles.size(); ++k)
      y[sys.hingeOffset(j) + 1 + static_cast<Eigen::Index>(k)] = ai.hingeAngles[k];
    for (std::size_t k = 0; k < ai.hingeRates.size(); ++k)
      y[nq + sys.hingeOffset(j) + static_cast<Eigen::Index>(k)] = ai.hingeRates[k];
    fill(y, sys.modeOffset(j) + 1, ai.modes, sys.modeCount(j), ai.at, key + ".modes",
         "retained modes of " + name);
    fill(y, nq + sys.modeOffset(j), ai.modeRates, sys.modeCount(j), ai.at, key + ".mode_rates",
         "retained modes of " + name);
  }
  if (s.hasControl()) out.loop = buildControlLoop(s, sys, sc);
  if (s.attitudeReference && s.attitudeReference->startAtReference) { // on the reference at 0
    const control::AttitudeState r = out.loop->reference(0.0);
    y.segment<4>(3) << r.orientation.w(), r.orientation.x(), r.orientation.y(), r.orientation.z();
    y.segment<3>(nq + 3) = r.angularVelocity;
  }
  out.initialState = y;

  integrationOptions(s, out);

  // Eq. 25 matrices.
  const Eigen::Index nf = 6 * static_cast<Eigen::Index>(sys.forceCount());
  static const char* names[5] = {"la", "lb", "lc", "ld", "le"};
  for (std::size_t k = 0; k < s.internalLoads.size(); ++k) {
    const InternalLoadsSpec& spec = s.internalLoads[k];
    const std::string key = "internal_loads[" + std::to_string(k + 1) + "]";
    std::array<Eigen::MatrixXd, 5> mats;
    Eigen::Index rows = -1;
    for (std::size_t i = 0; i < 5; ++i) {
      if (spec.files[i].empty()) continue;
      try {
        mats[i] = readMatrixCsv(spec.files[i]);
      } catch (const MatrixFileError& e) {
        throw ScenarioError(spec.fileAt[i], key + "." + names[i], e.what());
      }
      const Eigen::Index cols = i < 3 ? sys.nu() : (i == 3 ? nf : 1);
      if (mats[i].cols() != cols)
        throw ScenarioError(spec.fileAt[i], key + "." + names[i],
                            std::to_string(mats[i].cols()) + " columns; expected " +
                                std::to_string(cols) +
                                (i < 3    ? " (the coordinates X of eq. 15)"
                                 : i == 3 ? " (6 per applied force)"
                                          : " (a column)"));
      if (rows >= 0 && mats[i].rows() != rows)
        throw ScenarioError(spec.fileAt[i], key + "." + names[i],
                            std::to_string(mats[i].rows()) + " rows; the other matrices have " +
                                std::to_string(rows));
      rows = mats[i].rows();
    }
    InternalLoadModel lm;
    lm.name = spec.name;
    lm.LA = mats[0].size() ? mats[0] : Eigen::MatrixXd::Zero(rows, sys.nu());
    lm.LB = mats[1].size() ? mats[1] : Eigen::MatrixXd::Zero(rows, sys.nu());
    lm.LC = mats[2].size() ? mats[2] : Eigen::MatrixXd::Zero(rows, sys.nu());
    lm.LD = mats[3].size() ? mats[3] : Eigen::MatrixXd::Zero(rows, nf);
    lm.LE = mats[4].size() ? Eigen::VectorXd(mats[4].col(0)) : Eigen::VectorXd::Zero(rows);
    out.internalLoads.push_back(std::move(lm));
  }
  if (std::string w = stepWarning(la, out.options, out.units); !w.empty())
    out.warnings.push_back(std::move(w));
  interruptedWarnings(la, out.warnings);
  return out;
}

SimulationResult simulate(SimulationSetup& setup) {
  if (setup.spinning) return simulate(*setup.spinning, setup.initialState, setup.options);
  if (setup.loop)
    return simulate(*setup.loop, setup.loop->initialState(0, setup.initialState), setup.options);
  return simulate(*setup.system, setup.initialState, setup.options);
}

} // namespace flexdyn::solve
