#include "solve/SimulationSetup.hpp"

#include <set>

namespace flexdyn::solve {

namespace {

bool hasGrid(const synth::ComponentModes& c, std::int64_t g) {
  for (std::int64_t id : c.nodes.id)
    if (id == g) return true;
  return false;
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

} // namespace

SimulationSetup buildSimulation(const Scenario& s) {
  if (!s.simulation.present)
    throw ScenarioError({s.file.string(), 1, 1}, "simulation",
                        "missing: a [simulation] table with at least duration");
  Structure structure = buildStructure(s); // databases, components, grids, modes
  const synth::LinearAssembly& la = structure.assembly;
  const synth::StationModel& st = la.station();
  const synth::ComponentModes* sc = st.component.get();

  SimulationSetup out;
  out.units = s.units;
  {
    std::set<std::string> dbs;
    if (s.station.flexible) dbs.insert(s.station.flexible->database.string());
    for (const AppendageSpec& a : s.appendages) dbs.insert(a.ref.database.string());
    out.databases.assign(dbs.begin(), dbs.end());
  }

  // Forces: the structural [load] (a step) and every [[force]].
  std::vector<StationForce> forces;
  auto checkGrid = [&](const std::optional<std::int64_t>& grid, const SourcePosition& at,
                       const std::string& key) {
    if (grid) {
      if (!sc) throw ScenarioError(at, key, "the station is rigid and has no grids: give point");
      if (!hasGrid(*sc, *grid))
        throw ScenarioError(
            at, key, "grid " + std::to_string(*grid) + " is not in station component " + sc->name);
    } else if (la.stationModeCount() > 0) {
      throw ScenarioError(at, key, "a force on a flexible station must be at a grid");
    }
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
    out.forceLabels.push_back("load (step " + std::to_string(l.magnitude) + ")");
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
    out.forceLabels.push_back(
        key + " (" + (fs.grid ? "grid " + std::to_string(*fs.grid) : std::string("point")) + ", " +
        (fs.inertialAxes ? "inertial" : "station") + " axes, " + fs.history + ")");
  }

  // Appendages: hinge axes, damping, cuts, hinge torques.
  std::vector<AppendageInput> inputs;
  std::vector<std::vector<ForceHistory>> torques;
  for (std::size_t j = 0; j < s.appendages.size(); ++j) {
    const AppendageSpec& a = s.appendages[j];
    const synth::AppendageModel& m = la.appendage(j);
    AppendageInput in{m, a.hingeAxes, std::nullopt, {}};
    in.damping = dampingOf(a.solver.damping, static_cast<Eigen::Index>(m.modes.size()),
                           a.solver.dampingAt, a.ref.section + ".damping");
    for (std::size_t c = 0; c < a.solver.cuts.size(); ++c) {
      const CutSpec& cut = a.solver.cuts[c];
      const std::string key = a.ref.section + ".cut[" + std::to_string(c + 1) + "]";
      if (!hasGrid(*m.component, cut.grid))
        throw ScenarioError(cut.gridAt, key + ".grid",
                            "grid " + std::to_string(cut.grid) + " is not in appendage " + a.name);
      for (std::int64_t g : cut.outboard)
        if (!hasGrid(*m.component, g))
          throw ScenarioError(cut.outboardAt, key + ".outboard",
                              "grid " + std::to_string(g) + " is not in appendage " + a.name);
      in.cuts.push_back({cut.name, cut.grid, cut.outboard});
    }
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
    std::size_t j = 0;
    while (sys.appendageName(j) != name) ++j;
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
  out.initialState = y;

  // Integration.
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
  return out;
}

} // namespace flexdyn::solve
