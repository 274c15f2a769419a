#include "solve/SimulationResults.hpp"

#include "solve/ResultsFile.hpp"
#include "solve/ResultsReader.hpp"
#include "solve/ScenarioInputs.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace flexdyn::solve {

namespace {

std::vector<std::string> numbered(const std::string& stem, Eigen::Index n) {
  std::vector<std::string> c;
  for (Eigen::Index i = 0; i < n; ++i) c.push_back(stem + std::to_string(i + 1));
  return c;
}

std::string per(const std::string& a, const std::string& b) {
  return a + "/" + b;
}

std::string joined(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

/// Units of a control signal in the run's unit system (the orbit's lengths are SI).
std::string unitsOf(SignalKind kind, const synth::Units& u) {
  const std::string torque = u.force + "*" + u.length;
  switch (kind) {
  case SignalKind::Angle:
    return "rad";
  case SignalKind::AngularRate:
    return "rad/" + u.time;
  case SignalKind::Torque:
  case SignalKind::Energy:
    return torque;
  case SignalKind::TorqueRate:
    return torque + "/" + u.time;
  case SignalKind::Force:
    return u.force;
  case SignalKind::Impulse:
    return u.force + "*" + u.time;
  case SignalKind::AngularMomentum:
    return torque + "*" + u.time;
  case SignalKind::Length:
    return "m";
  case SignalKind::Dimensionless:
    break;
  }
  return "1";
}

using Row = std::function<void(const Eigen::VectorXd& y, const Snapshot& s, double* row)>;
using Value = std::function<double(const Eigen::VectorXd& y, const Snapshot& s, Eigen::Index c)>;

/// The series definitions, each a row function of one output.
struct SeriesBuilder {
  std::vector<SeriesDefinition> out;
  void addRow(std::string path, std::vector<std::string> cols, std::string units, Row row) {
    out.push_back({std::move(path), std::move(cols), std::move(units), std::move(row)});
  }
  void add(std::string path, std::vector<std::string> cols, std::string units, Value value) {
    const auto n = static_cast<Eigen::Index>(cols.size());
    addRow(std::move(path), std::move(cols), std::move(units),
           [n, value = std::move(value)](const Eigen::VectorXd& y, const Snapshot& s, double* row) {
             for (Eigen::Index c = 0; c < n; ++c) row[c] = value(y, s, c);
           });
  }

  /// Position, attitude, velocity (at nv in y), rate (nv + 3) and the rigid accelerations.
  void rigid(const synth::Units& u, Eigen::Index nv) {
    const std::string L = u.length, T = u.time;
    const std::vector<std::string> xyz{"x", "y", "z"};
    add("/states/position", xyz, L, [](auto& y, auto&, auto c) { return y[c]; });
    add("/states/attitude", {"w", "x", "y", "z"}, "1",
        [](auto& y, auto&, auto c) { return y[3 + c]; });
    addRow("/states/attitude_euler_321_deg", {"roll", "pitch", "yaw"}, "deg",
           [](const Eigen::VectorXd& y, const Snapshot&, double* row) {
             const Eigen::Matrix3d C =
                 CoupledSystem::attitude(y.data()); // Rz(yaw) Ry(pitch) Rx(roll)
             row[0] = std::atan2(C(2, 1), C(2, 2)) * 180.0 / M_PI;
             row[1] = std::asin(std::clamp(-C(2, 0), -1.0, 1.0)) * 180.0 / M_PI;
             row[2] = std::atan2(C(1, 0), C(0, 0)) * 180.0 / M_PI;
           });
    add("/states/velocity", xyz, L + "/" + T, [nv](auto& y, auto&, auto c) { return y[nv + c]; });
    add("/states/rate", xyz, "rad/" + T, [nv](auto& y, auto&, auto c) { return y[nv + 3 + c]; });
    add("/accelerations/linear", xyz, L + "/" + T + "^2",
        [](auto&, auto& s, auto c) { return s.acceleration[c]; });
    add("/accelerations/angular", xyz, "rad/" + T + "^2",
        [](auto&, auto& s, auto c) { return s.acceleration[3 + c]; });
  }

  /// Appendage j's interaction loads by both methods, S axes (Figure 5).
  void interaction(const synth::Units& u, const std::string& name, std::size_t j) {
    const std::string F = u.force, Mo = u.force + "*" + u.length;
    const std::vector<std::string> xyz{"x", "y", "z"};
    const std::string base = "/loads/" + name;
    add(base + "/modal_acceleration/force", xyz, F,
        [j](auto&, auto& s, auto c) { return s.modalAcceleration[j].force[c]; });
    add(base + "/modal_acceleration/moment", xyz, Mo,
        [j](auto&, auto& s, auto c) { return s.modalAcceleration[j].moment[c]; });
    add(base + "/modal_displacement/force", xyz, F,
        [j](auto&, auto& s, auto c) { return s.modalDisplacement[j].force[c]; });
    add(base + "/modal_displacement/moment", xyz, Mo,
        [j](auto&, auto& s, auto c) { return s.modalDisplacement[j].moment[c]; });
  }

  /// Appendage j's section loads by both methods (appendage axes, about each cut).
  void sections(const synth::Units& u, const std::string& name, std::size_t j,
                const std::vector<SectionCut>& cuts) {
    const std::string F = u.force, Mo = u.force + "*" + u.length;
    const std::vector<std::string> xyz{"x", "y", "z"};
    for (std::size_t c = 0; c < cuts.size(); ++c) {
      const std::string cb = "/loads/" + name + "/sections/" + cuts[c].name;
      add(cb + "/force", xyz, F,
          [j, c](auto&, auto& s, auto i) { return s.sections[j][c].force[i]; });
      add(cb + "/moment", xyz, Mo,
          [j, c](auto&, auto& s, auto i) { return s.sections[j][c].moment[i]; });
      add(cb + "/modal_displacement/force", xyz, F,
          [j, c](auto&, auto& s, auto i) { return s.sectionsModalDisplacement[j][c].force[i]; });
      add(cb + "/modal_displacement/moment", xyz, Mo,
          [j, c](auto&, auto& s, auto i) { return s.sectionsModalDisplacement[j][c].moment[i]; });
    }
  }

  /// The applied forces at t, S axes.
  void forces(const synth::Units& u, std::size_t n) {
    const std::vector<std::string> xyz{"x", "y", "z"};
    for (std::size_t f = 0; f < n; ++f) {
      const std::string b = "/forces/" + std::to_string(f + 1);
      add(b + "/force", xyz, u.force, [f](auto&, auto& s, auto c) { return s.forces[f].force[c]; });
      add(b + "/moment", xyz, u.force + "*" + u.length,
          [f](auto&, auto& s, auto c) { return s.forces[f].moment[c]; });
    }
  }

  /// The control loop's signals, /control/<system>/<signal> (one column each), its torque on
  /// the station and the orbit's position.
  void control(const synth::Units& u, const ControlLoop& loop) {
    std::size_t i = 0; // index in controlSignals: systems, trackers, orbit
    const auto group = [&](const std::string& name, const std::vector<SignalInfo>& signals) {
      for (std::size_t k = 0; k < signals.size(); ++k) {
        const std::string& n = signals[k].name; // unique within a system (ControlLoop.hpp)
        add("/control/" + name + "/" + n, {n}, unitsOf(signals[k].kind, u),
            [i, k](auto&, auto& s, auto) {
              return s.controlSignals[i][static_cast<Eigen::Index>(k)];
            });
      }
      ++i;
    };
    for (std::size_t k = 0; k < loop.systemCount(); ++k) group(loop.systemName(k), loop.signals(k));
    for (std::size_t k = 0; k < loop.trackerCount(); ++k)
      group(loop.trackerName(k), loop.trackerSignals(k));
    if (!loop.orbitSignals().empty()) group("orbit", loop.orbitSignals());
    add("/control/torque", {"x", "y", "z"}, u.force + "*" + u.length,
        [](auto&, auto& s, auto c) { return s.controlTorque[c]; });
  }
};

/// The artificial-G run: rigid states, each appendage's Z1, Z2 and its interface loads.
std::vector<SeriesDefinition> spinningSeries(const SimulationSetup& setup) {
  const ArtificialGravitySystem& sys = *setup.spinning;
  const synth::Units& u = setup.units;
  SeriesBuilder b;
  b.rigid(u, 7);
  // Z has the units of q / x: x is scaled so that (w^2 m + k) / w = 1, [x] = sqrt(time/mass).
  const std::string Z = u.length + "*sqrt(" + u.mass + "/" + u.time + ")";
  for (std::size_t j = 0; j < sys.appendageCount(); ++j) {
    const std::string name = sys.appendageName(j);
    const Eigen::Index off = sys.modalOffset(j), n = sys.pairCount(j);
    if (n > 0) {
      b.add(per("/states/" + name, "modal_z1"), numbered("pair", n), Z,
            [off](auto& y, auto&, auto c) { return y[off + c]; });
      b.add(per("/states/" + name, "modal_z2"), numbered("pair", n), Z,
            [off, n](auto& y, auto&, auto c) { return y[off + n + c]; });
    }
    b.interaction(u, name, j);
    b.sections(u, name, j, sys.cuts(j));
  }
  if (const Eigen::Index d = sys.damperOffset(); d >= 0) { // eq. 28-29
    const std::string w = "/control/wobble_damper/";
    b.add(w + "gimbal_angle", {"angle"}, "rad", [d](auto& y, auto&, auto) { return y[d]; });
    b.add(w + "gimbal_rate", {"rate"}, "rad/" + u.time,
          [d](auto& y, auto&, auto) { return y[d + 1]; });
    b.add(w + "torque", {"x", "y", "z"}, u.force + "*" + u.length,
          [](auto&, auto& s, auto c) { return s.controlTorque[c]; });
  }
  b.forces(u, setup.forceLabels.size());
  return std::move(b.out);
}

} // namespace

std::vector<SeriesDefinition> simulationSeriesDefinitions(const SimulationSetup& setup) {
  if (setup.spinning) return spinningSeries(setup);
  const CoupledSystem& sys = *setup.system;
  const synth::Units& u = setup.units;
  const Eigen::Index nq = sys.nq();
  const std::string L = u.length, T = u.time, F = u.force, Mo = u.force + "*" + u.length;
  SeriesBuilder b;
  const std::vector<std::string> xyz{"x", "y", "z"};
  b.rigid(u, nq);
  auto modal = [&](const std::string& body, Eigen::Index off, Eigen::Index n) {
    if (n == 0) return;
    b.add(per("/states/" + body, "modes"), numbered("mode", n), L,
          [off](auto& y, auto&, auto c) { return y[off + 1 + c]; });
    b.add(per("/states/" + body, "mode_rates"), numbered("mode", n), L + "/" + T,
          [nq, off](auto& y, auto&, auto c) { return y[nq + off + c]; });
    b.add(per("/accelerations/" + body, "modes"), numbered("mode", n), L + "/" + T + "^2",
          [off](auto&, auto& s, auto c) { return s.acceleration[off + c]; });
  };
  modal(sys.stationName(), 6, sys.stationModeCount());
  for (std::size_t j = 0; j < sys.appendageCount(); ++j) {
    const std::string name = sys.appendageName(j);
    const Eigen::Index h = sys.hingeOffset(j), nh = sys.hingeCount(j);
    if (nh > 0) {
      b.add(per("/states/" + name, "hinge_angles"), numbered("axis", nh), "rad",
            [h](auto& y, auto&, auto c) { return y[h + 1 + c]; });
      b.add(per("/states/" + name, "hinge_rates"), numbered("axis", nh), "rad/" + T,
            [nq, h](auto& y, auto&, auto c) { return y[nq + h + c]; });
      b.add(per("/accelerations/" + name, "hinge"), numbered("axis", nh), "rad/" + T + "^2",
            [h](auto&, auto& s, auto c) { return s.acceleration[h + c]; });
      b.add(per("/loads/" + name, "hinge_torque"), numbered("axis", nh), Mo,
            [j](auto&, auto& s, auto c) { return s.hingeTorques[j][c]; });
    }
    modal(name, sys.modeOffset(j), sys.modeCount(j));
    b.interaction(u, name, j);
    b.sections(u, name, j, sys.cuts(j));
  }
  b.forces(u, sys.forceCount());
  for (const InternalLoadModel& m : setup.internalLoads)
    b.addRow("/internal_loads/" + m.name, numbered("load", m.rows()), "",
             [&sys, &m, nq](const Eigen::VectorXd& y, const Snapshot& s, double* row) {
               Eigen::Map<Eigen::VectorXd>(row, m.rows()) =
                   internalLoads(m, generalizedCoordinates(sys, y), y.segment(nq, sys.nu()),
                                 s.acceleration, appliedForces(s));
             });
  if (setup.loop) b.control(u, *setup.loop);
  // The invariants re-evaluate M: once per output, by the energy's row (evaluated first), for
  // the momenta after it.
  auto inv = std::make_shared<CoupledSystem::Invariants>();
  CoupledSystem& mut = const_cast<CoupledSystem&>(sys);
  b.addRow("/invariants/energy", {"energy"}, F + "*" + L,
           [&mut, inv](const Eigen::VectorXd& y, const Snapshot&, double* row) {
             *inv = mut.invariants(y.head(mut.stateSize()));
             row[0] = inv->energy;
           });
  b.addRow("/invariants/linear_momentum", xyz, u.mass + "*" + L + "/" + T,
           [inv](const Eigen::VectorXd&, const Snapshot&, double* row) {
             Eigen::Vector3d::Map(row) = inv->linearMomentum;
           });
  b.addRow("/invariants/angular_momentum_cm", xyz, u.mass + "*" + L + "^2/" + T,
           [inv](const Eigen::VectorXd&, const Snapshot&, double* row) {
             Eigen::Vector3d::Map(row) = inv->angularMomentumCm;
           });
  return std::move(b.out);
}

std::vector<SeriesTable> simulationSeries(const SimulationSetup& setup, const SimulationResult& r) {
  std::vector<SeriesTable> out;
  const std::vector<SeriesDefinition> defs = simulationSeriesDefinitions(setup);
  for (const SeriesDefinition& d : defs)
    out.push_back({d.path, d.columns, d.units,
                   Eigen::MatrixXd(static_cast<Eigen::Index>(r.time.size()),
                                   static_cast<Eigen::Index>(d.columns.size()))});
  Eigen::VectorXd row;
  for (std::size_t k = 0; k < r.time.size(); ++k)
    for (std::size_t i = 0; i < defs.size(); ++i) {
      row.resize(out[i].values.cols());
      defs[i].row(r.states[k], r.snapshots[k], row.data());
      out[i].values.row(static_cast<Eigen::Index>(k)) = row.transpose();
    }
  for (const SeriesTable& s : out)
    if (!s.values.allFinite())
      throw std::invalid_argument(s.path + ": non-finite values (not written)");
  return out;
}

namespace {

/// The results file's `status` for a run's.
const char* statusName(SimulationStatus s) {
  if (s == SimulationStatus::Success) return "complete";
  return s == SimulationStatus::Interrupted ? "interrupted" : "failed";
}

} // namespace

struct SimulationResultsFile::Impl {
  const SimulationSetup& setup;
  ResultsWriter w;
  std::vector<SeriesDefinition> defs;
  std::size_t timeId = 0;
  std::vector<std::size_t> ids;              // each series' growing dataset
  std::vector<std::vector<double>> buffered; // each series' rows not yet written
  std::vector<double> times;                 // their times
  std::vector<double> row;                   // work

  Impl(const std::filesystem::path& file, const SimulationSetup& s, bool append = false)
      : setup(s), w(file.string(), file, append), defs(simulationSeriesDefinitions(s)) {}

  void flushRows() {
    w.appendRows(timeId, times.data(), times.size());
    for (std::size_t i = 0; i < defs.size(); ++i) {
      w.appendRows(ids[i], buffered[i].data(), times.size());
      buffered[i].clear();
    }
    times.clear();
    w.flush();
  }
};

SimulationResultsFile::SimulationResultsFile(const std::filesystem::path& file,
                                             const Scenario& scenario, const SimulationSetup& setup,
                                             const SimulateRunInfo& info)
    : impl_(std::make_unique<Impl>(file, setup)) {
  ResultsWriter& w = impl_->w;
  const SimulationOptions& o = setup.options;
  const double dt = printInterval(o);
  const auto chunk =
      static_cast<std::size_t>(std::clamp(o.duration / dt + 2.0, 1.0, double(kFlushRows)));
  impl_->timeId = w.growingDataset("/time", 0, chunk, setup.units.time);
  for (const SeriesDefinition& d : impl_->defs) {
    impl_->ids.push_back(w.growingDataset(d.path, d.columns.size(), chunk, d.units));
    w.attribute(d.path, "columns", joined(d.columns, " "));
  }
  impl_->buffered.resize(impl_->defs.size());
  w.attribute("/", "format", std::string("flexdyn-results"));
  w.attribute("/", "kind", std::string("simulate"));
  w.attribute("/", "schema_version", std::int64_t{1});
  w.attribute("/", "status", std::string("running"));
  w.attribute("/", "tool_version", info.toolVersion);
  w.attribute("/", "command", info.command);
  w.attribute("/", "scenario", scenario.text);
  w.attribute("/", "scenario_file", scenario.file.string());
  w.attribute("/", "databases", joined(setup.databases, ";"));
  w.attribute("/", "input_files", ScenarioInputDigest{}.listing(scenario)); // what resume checks
  if (!setup.cache.empty()) {
    std::vector<std::string> used; // one line per entry: section;deck;cache;component;key
    for (const CacheEntry& e : setup.cache)
      used.push_back(e.section + ";" + e.deck.string() + ";" + e.cache.string() + ";" +
                     e.component + ";" + e.key);
    w.attribute("/", "cache_entries", joined(used, "\n"));
  }
  w.attribute("/", "units_length", setup.units.length);
  w.attribute("/", "units_mass", setup.units.mass);
  w.attribute("/", "units_time", setup.units.time);
  w.attribute("/", "units_force", setup.units.force);
  w.attribute("/", "analysis", std::string(setup.spinning ? "artificial-g" : "zero-g"));
  if (setup.spinning) {
    const double rate = setup.spin.norm();
    const Eigen::Vector3d axis = setup.spin / rate;
    w.attribute("/", "spin_rate", rate);
    std::ostringstream a;
    a.precision(17);
    a << axis.x() << " " << axis.y() << " " << axis.z();
    w.attribute("/", "spin_axis", a.str()); // unit, station axes
  }
  w.attribute("/", "integrator", std::string(toString(o.integrator)));
  w.attribute("/", "rtol", o.rtol);
  w.attribute("/", "atol", o.atol);
  if (fixedStep(o.integrator))
    w.attribute("/", "step", o.step); // as given: shortened to fill print intervals
  if (o.integrator == IntegratorKind::GeneralizedAlpha)
    w.attribute("/", "rho_infinity", o.rhoInfinity);
  w.attribute("/", "forces", joined(setup.forceLabels, "; "));
  w.attribute("/", "load_axes",
              std::string("interface loads: station axes, moment about the "
                          "interface point, load of the appendage on the "
                          "station; sections: appendage axes, about the cut"));
  w.flush(); // a valid file, "running", from the start
}

SimulationResultsFile::SimulationResultsFile(const std::filesystem::path& file,
                                             const SimulationSetup& setup, const Checkpoint& from)
    : impl_(std::make_unique<Impl>(file, setup, true)) {
  Impl& m = *impl_;
  const auto rows = static_cast<std::size_t>(from.output) + 1;
  m.timeId = m.w.reopenGrowing("/time", rows);
  for (const SeriesDefinition& d : m.defs) m.ids.push_back(m.w.reopenGrowing(d.path, rows));
  m.buffered.resize(m.defs.size());
  m.w.remove("/control/events"); // written again, whole, at the end
  for (const char* stale : {"status_message", "failure_time"}) m.w.removeRootAttribute(stale);
  m.w.attribute("/", "status", std::string("running"));
  m.w.attribute("/", "resumed_at", from.time);
  m.w.flush();
}

SimulationResultsFile::~SimulationResultsFile() = default;

void SimulationResultsFile::checkpoint(const Checkpoint& c) {
  Impl& m = *impl_;
  m.flushRows();
  if (rows() != static_cast<std::size_t>(c.output) + 1)
    throw std::logic_error("checkpoint at output " + std::to_string(c.output) + " with " +
                           std::to_string(rows()) + " outputs written");
  ResultsWriter& w = m.w;
  w.overwrite("/checkpoint/counters",
              {c.time, static_cast<double>(c.output), static_cast<double>(c.steps),
               static_cast<double>(c.rhsEvaluations), static_cast<double>(c.failedSteps),
               static_cast<double>(c.restarts)},
              {6});
  w.attribute("/checkpoint/counters", "columns",
              std::string("time output steps rhs_evaluations failed_steps restarts"));
  w.overwrite("/checkpoint/state", {c.state.data(), c.state.data() + c.state.size()},
              {static_cast<std::uint64_t>(c.state.size())});
  if (!c.integrator.empty())
    w.overwrite("/checkpoint/integrator", c.integrator, {c.integrator.size()});
  std::vector<double> events;
  for (const SimulationEvent& e : c.events)
    events.insert(events.end(),
                  {e.time, static_cast<double>(e.function), static_cast<double>(e.direction)});
  if (events.empty())
    w.remove("/checkpoint/events");
  else
    w.overwrite("/checkpoint/events", events, {c.events.size(), 3});
  if (c.control.empty())
    w.remove("/checkpoint/control");
  else
    w.overwrite("/checkpoint/control", c.control, {c.control.size()});
  w.flush();
}

Checkpoint readCheckpoint(const std::filesystem::path& file) {
  const ResultsReader r(file);
  if (!r.hasDataset("/checkpoint/counters"))
    throw ResultsReadError(file.string() + ": has no checkpoint to resume from (/checkpoint)");
  const ResultsSeries counters = r.read("/checkpoint/counters");
  const ResultsSeries state = r.read("/checkpoint/state");
  if (counters.values.size() != 6 || state.dims.size() != 1)
    throw ResultsReadError(file.string() + ": /checkpoint: counters or state of the wrong shape");
  Checkpoint c;
  c.time = counters.values[0];
  c.output = static_cast<long>(counters.values[1]);
  c.steps = static_cast<long>(counters.values[2]);
  c.rhsEvaluations = static_cast<long>(counters.values[3]);
  c.failedSteps = static_cast<long>(counters.values[4]);
  c.restarts = static_cast<long>(counters.values[5]);
  c.state = Eigen::Map<const Eigen::VectorXd>(state.values.data(),
                                              static_cast<Eigen::Index>(state.values.size()));
  if (r.hasDataset("/checkpoint/integrator"))
    c.integrator = r.read("/checkpoint/integrator").values;
  if (r.hasDataset("/checkpoint/events")) {
    const std::vector<double> e = r.read("/checkpoint/events").values;
    for (std::size_t i = 0; i + 2 < e.size(); i += 3)
      c.events.push_back({e[i], static_cast<int>(e[i + 1]), static_cast<int>(e[i + 2])});
  }
  if (r.hasDataset("/checkpoint/control")) { // absent: a run without control systems
    const ResultsSeries control = r.read("/checkpoint/control");
    if (control.dims.size() != 1)
      throw ResultsReadError(file.string() + ": /checkpoint/control is not one-dimensional");
    c.control = control.values;
  }
  if (c.output < 0 || static_cast<std::size_t>(c.output) >= r.time().size() ||
      r.time()[static_cast<std::size_t>(c.output)] != c.time)
    throw ResultsReadError(file.string() + ": /checkpoint: output " + std::to_string(c.output) +
                           " at t = " + std::to_string(c.time) + " is not among the results");
  return c;
}

std::size_t SimulationResultsFile::rows() const {
  return impl_->w.rowCount(impl_->timeId) + impl_->times.size();
}

std::string SimulationResultsFile::append(double t, const Eigen::VectorXd& y, const Snapshot& s) {
  Impl& m = *impl_;
  for (std::size_t i = 0; i < m.defs.size(); ++i) {
    const SeriesDefinition& d = m.defs[i];
    m.row.resize(d.columns.size());
    d.row(y, s, m.row.data());
    for (std::size_t c = 0; c < m.row.size(); ++c)
      if (!std::isfinite(m.row[c])) {
        for (std::size_t k = 0; k < i; ++k) // this output is not kept
          m.buffered[k].resize(m.buffered[k].size() - m.defs[k].columns.size());
        return d.path + " (" + d.columns[c] + ") is not finite";
      }
    m.buffered[i].insert(m.buffered[i].end(), m.row.begin(), m.row.end());
  }
  m.times.push_back(t);
  if (m.times.size() >= kFlushRows) m.flushRows();
  return "";
}

void SimulationResultsFile::finish(const SimulationResult& r) {
  Impl& m = *impl_;
  ResultsWriter& w = m.w;
  m.flushRows();
  if (!r.events.empty()) { // not a series: one row per located switching event
    std::vector<double> v;
    for (const SimulationEvent& e : r.events)
      v.insert(v.end(),
               {e.time, static_cast<double>(e.function), static_cast<double>(e.direction)});
    w.dataset("/control/events", v, {r.events.size(), 3}, m.setup.units.time);
    w.attribute("/control/events", "columns", std::string("time function direction"));
    if (m.setup.loop) { // what each function index is: "<system>.<k>", space-separated
      std::vector<std::string> names;
      for (int i = 0; i < m.setup.loop->eventCount(); ++i)
        names.push_back(m.setup.loop->eventName(i));
      w.attribute("/control/events", "functions", joined(names, " "));
    }
  }
  w.attribute("/", "steps", static_cast<std::int64_t>(r.steps));
  w.attribute("/", "restarts", static_cast<std::int64_t>(r.restarts));
  w.attribute("/", "rhs_evaluations", static_cast<std::int64_t>(r.rhsEvaluations));
  if (r.status != SimulationStatus::Success) {
    w.attribute("/", "status_message", r.message);
    w.attribute("/", "failure_time", r.failureTime);
  }
  if (r.status == SimulationStatus::Success) w.remove("/checkpoint"); // nothing left to resume
  w.attribute("/", "status", std::string(statusName(r.status)));
  w.close();
}

void writeSimulationResults(const std::filesystem::path& file, const Scenario& scenario,
                            const SimulationSetup& setup, const SimulationResult& r,
                            const SimulateRunInfo& info) {
  SimulationResultsFile f(file, scenario, setup, info);
  for (std::size_t k = 0; k < r.time.size(); ++k) {
    const std::string why = f.append(r.time[k], r.states[k], r.snapshots[k]);
    if (!why.empty()) throw std::invalid_argument(why + " at t = " + std::to_string(r.time[k]));
  }
  f.finish(r);
}

void writeSimulationCsv(const std::filesystem::path& dir, const std::vector<double>& time,
                        const std::vector<SeriesTable>& series) {
  std::filesystem::create_directories(dir);
  for (const SeriesTable& s : series) {
    std::string name = s.path.substr(1);
    for (char& ch : name)
      if (ch == '/') ch = '_';
    const std::filesystem::path p = dir / (name + ".csv");
    std::ofstream out(p);
    if (!out) throw ResultsFileError(p.string() + ": cannot write");
    out.precision(12);
    out << "time";
    for (const std::string& c : s.columns) out << ',' << c;
    out << '\n';
    for (Eigen::Index k = 0; k < s.values.rows(); ++k) {
      out << time[static_cast<std::size_t>(k)];
      for (Eigen::Index c = 0; c < s.values.cols(); ++c) out << ',' << s.values(k, c);
      out << '\n';
    }
    if (!out) throw ResultsFileError(p.string() + ": write failed");
  }
}

} // namespace flexdyn::solve
