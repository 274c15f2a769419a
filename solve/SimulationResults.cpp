#include "solve/SimulationResults.hpp"

#include "solve/ResultsFile.hpp"

#include <fstream>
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

/// Series built column by column from the results at each output time.
struct SeriesBuilder {
  const SimulationResult& r;
  std::vector<SeriesTable> out;
  void add(std::string path, std::vector<std::string> cols, std::string units,
           const std::function<double(Eigen::Index, Eigen::Index)>& value) {
    const auto nt = static_cast<Eigen::Index>(r.time.size());
    SeriesTable s{std::move(path), std::move(cols), std::move(units), {}};
    s.values.resize(nt, static_cast<Eigen::Index>(s.columns.size()));
    for (Eigen::Index k = 0; k < nt; ++k)
      for (Eigen::Index c = 0; c < s.values.cols(); ++c) s.values(k, c) = value(k, c);
    out.push_back(std::move(s));
  }
  const Eigen::VectorXd& y(Eigen::Index k) const { return r.states[static_cast<std::size_t>(k)]; }
  const Snapshot& snap(Eigen::Index k) const { return r.snapshots[static_cast<std::size_t>(k)]; }

  /// Position, attitude, velocity (at nv in y), rate (nv + 3) and the rigid accelerations.
  void rigid(const synth::Units& u, Eigen::Index nv) {
    const std::string L = u.length, T = u.time;
    const std::vector<std::string> xyz{"x", "y", "z"};
    add("/states/position", xyz, L, [&](auto k, auto c) { return y(k)[c]; });
    add("/states/attitude", {"w", "x", "y", "z"}, "1", [&](auto k, auto c) { return y(k)[3 + c]; });
    add("/states/attitude_euler_321_deg", {"roll", "pitch", "yaw"}, "deg", [&](auto k, auto c) {
      const Eigen::Matrix3d C =
          CoupledSystem::attitude(y(k).data()); // C = Rz(yaw) Ry(pitch) Rx(roll)
      const double e[3] = {std::atan2(C(2, 1), C(2, 2)), std::asin(std::clamp(-C(2, 0), -1.0, 1.0)),
                           std::atan2(C(1, 0), C(0, 0))};
      return e[c] * 180.0 / M_PI;
    });
    add("/states/velocity", xyz, L + "/" + T, [&](auto k, auto c) { return y(k)[nv + c]; });
    add("/states/rate", xyz, "rad/" + T, [&](auto k, auto c) { return y(k)[nv + 3 + c]; });
    add("/accelerations/linear", xyz, L + "/" + T + "^2",
        [&](auto k, auto c) { return snap(k).acceleration[c]; });
    add("/accelerations/angular", xyz, "rad/" + T + "^2",
        [&](auto k, auto c) { return snap(k).acceleration[3 + c]; });
  }

  /// Appendage j's interaction loads by both methods, S axes (Figure 5).
  void interaction(const synth::Units& u, const std::string& name, std::size_t j) {
    const std::string F = u.force, Mo = u.force + "*" + u.length;
    const std::vector<std::string> xyz{"x", "y", "z"};
    const std::string base = "/loads/" + name;
    add(base + "/modal_acceleration/force", xyz, F,
        [&, j](auto k, auto c) { return snap(k).modalAcceleration[j].force[c]; });
    add(base + "/modal_acceleration/moment", xyz, Mo,
        [&, j](auto k, auto c) { return snap(k).modalAcceleration[j].moment[c]; });
    add(base + "/modal_displacement/force", xyz, F,
        [&, j](auto k, auto c) { return snap(k).modalDisplacement[j].force[c]; });
    add(base + "/modal_displacement/moment", xyz, Mo,
        [&, j](auto k, auto c) { return snap(k).modalDisplacement[j].moment[c]; });
  }

  /// Appendage j's section loads by both methods (appendage axes, about each cut).
  void sections(const synth::Units& u, const std::string& name, std::size_t j,
                const std::vector<SectionCut>& cuts) {
    const std::string F = u.force, Mo = u.force + "*" + u.length;
    const std::vector<std::string> xyz{"x", "y", "z"};
    for (std::size_t c = 0; c < cuts.size(); ++c) {
      const std::string cb = "/loads/" + name + "/sections/" + cuts[c].name;
      add(cb + "/force", xyz, F,
          [&, j, c](auto k, auto i) { return snap(k).sections[j][c].force[i]; });
      add(cb + "/moment", xyz, Mo,
          [&, j, c](auto k, auto i) { return snap(k).sections[j][c].moment[i]; });
      add(cb + "/modal_displacement/force", xyz, F,
          [&, j, c](auto k, auto i) { return snap(k).sectionsModalDisplacement[j][c].force[i]; });
      add(cb + "/modal_displacement/moment", xyz, Mo,
          [&, j, c](auto k, auto i) { return snap(k).sectionsModalDisplacement[j][c].moment[i]; });
    }
  }

  /// The applied forces at t, S axes.
  void forces(const synth::Units& u, std::size_t n) {
    const std::vector<std::string> xyz{"x", "y", "z"};
    for (std::size_t f = 0; f < n; ++f) {
      const std::string b = "/forces/" + std::to_string(f + 1);
      add(b + "/force", xyz, u.force,
          [&, f](auto k, auto c) { return snap(k).forces[f].force[c]; });
      add(b + "/moment", xyz, u.force + "*" + u.length,
          [&, f](auto k, auto c) { return snap(k).forces[f].moment[c]; });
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
            [this, i, k](auto t, auto) {
              return snap(t).controlSignals[i][static_cast<Eigen::Index>(k)];
            });
      }
      ++i;
    };
    for (std::size_t k = 0; k < loop.systemCount(); ++k) group(loop.systemName(k), loop.signals(k));
    for (std::size_t k = 0; k < loop.trackerCount(); ++k)
      group(loop.trackerName(k), loop.trackerSignals(k));
    if (!loop.orbitSignals().empty()) group("orbit", loop.orbitSignals());
    add("/control/torque", {"x", "y", "z"}, u.force + "*" + u.length,
        [this](auto t, auto c) { return snap(t).controlTorque[c]; });
  }

  std::vector<SeriesTable> finish() {
    for (const SeriesTable& s : out)
      if (!s.values.allFinite())
        throw std::invalid_argument(s.path + ": non-finite values (not written)");
    return std::move(out);
  }
};

/// The artificial-G run: rigid states, each appendage's Z1, Z2 and its interface loads.
std::vector<SeriesTable> spinningSeries(const SimulationSetup& setup, const SimulationResult& r) {
  const ArtificialGravitySystem& sys = *setup.spinning;
  const synth::Units& u = setup.units;
  SeriesBuilder b{r, {}};
  b.rigid(u, 7);
  // Z has the units of q / x: x is scaled so that (w^2 m + k) / w = 1, [x] = sqrt(time/mass).
  const std::string Z = u.length + "*sqrt(" + u.mass + "/" + u.time + ")";
  for (std::size_t j = 0; j < sys.appendageCount(); ++j) {
    const std::string name = sys.appendageName(j);
    const Eigen::Index off = sys.modalOffset(j), n = sys.pairCount(j);
    if (n > 0) {
      b.add(per("/states/" + name, "modal_z1"), numbered("pair", n), Z,
            [&b, off](auto k, auto c) { return b.y(k)[off + c]; });
      b.add(per("/states/" + name, "modal_z2"), numbered("pair", n), Z,
            [&b, off, n](auto k, auto c) { return b.y(k)[off + n + c]; });
    }
    b.interaction(u, name, j);
    b.sections(u, name, j, sys.cuts(j));
  }
  if (const Eigen::Index d = sys.damperOffset(); d >= 0) { // eq. 28-29
    const std::string w = "/control/wobble_damper/";
    b.add(w + "gimbal_angle", {"angle"}, "rad", [&b, d](auto k, auto) { return b.y(k)[d]; });
    b.add(w + "gimbal_rate", {"rate"}, "rad/" + u.time,
          [&b, d](auto k, auto) { return b.y(k)[d + 1]; });
    b.add(w + "torque", {"x", "y", "z"}, u.force + "*" + u.length,
          [&b](auto k, auto c) { return b.snap(k).controlTorque[c]; });
  }
  b.forces(u, setup.forceLabels.size());
  return b.finish();
}

} // namespace

std::vector<SeriesTable> simulationSeries(const SimulationSetup& setup, const SimulationResult& r) {
  if (setup.spinning) return spinningSeries(setup, r);
  const CoupledSystem& sys = *setup.system;
  const synth::Units& u = setup.units;
  const auto nt = static_cast<Eigen::Index>(r.time.size());
  const Eigen::Index nq = sys.nq();
  const std::string L = u.length, T = u.time, F = u.force, Mo = u.force + "*" + u.length;
  SeriesBuilder b{r, {}};
  auto add = [&](std::string path, std::vector<std::string> cols, std::string units,
                 const std::function<double(Eigen::Index, Eigen::Index)>& value) {
    b.add(std::move(path), std::move(cols), std::move(units), value);
  };
  auto y = [&](Eigen::Index k) -> const Eigen::VectorXd& { return b.y(k); };
  auto snap = [&](Eigen::Index k) -> const Snapshot& { return b.snap(k); };
  const std::vector<std::string> xyz{"x", "y", "z"};
  b.rigid(u, nq);
  auto modal = [&](const std::string& body, Eigen::Index off, Eigen::Index n) {
    if (n == 0) return;
    add(per("/states/" + body, "modes"), numbered("mode", n), L,
        [&, off](auto k, auto c) { return y(k)[off + 1 + c]; });
    add(per("/states/" + body, "mode_rates"), numbered("mode", n), L + "/" + T,
        [&, off](auto k, auto c) { return y(k)[nq + off + c]; });
    add(per("/accelerations/" + body, "modes"), numbered("mode", n), L + "/" + T + "^2",
        [&, off](auto k, auto c) { return snap(k).acceleration[off + c]; });
  };
  modal(sys.stationName(), 6, sys.stationModeCount());
  for (std::size_t j = 0; j < sys.appendageCount(); ++j) {
    const std::string name = sys.appendageName(j);
    const Eigen::Index h = sys.hingeOffset(j), nh = sys.hingeCount(j);
    if (nh > 0) {
      add(per("/states/" + name, "hinge_angles"), numbered("axis", nh), "rad",
          [&, h](auto k, auto c) { return y(k)[h + 1 + c]; });
      add(per("/states/" + name, "hinge_rates"), numbered("axis", nh), "rad/" + T,
          [&, h](auto k, auto c) { return y(k)[nq + h + c]; });
      add(per("/accelerations/" + name, "hinge"), numbered("axis", nh), "rad/" + T + "^2",
          [&, h](auto k, auto c) { return snap(k).acceleration[h + c]; });
      add(per("/loads/" + name, "hinge_torque"), numbered("axis", nh), Mo,
          [&, j](auto k, auto c) { return snap(k).hingeTorques[j][c]; });
    }
    modal(name, sys.modeOffset(j), sys.modeCount(j));
    b.interaction(u, name, j);
    b.sections(u, name, j, sys.cuts(j));
  }
  b.forces(u, sys.forceCount());
  for (const InternalLoadModel& m : setup.internalLoads) {
    Eigen::MatrixXd v(nt, m.rows());
    for (Eigen::Index k = 0; k < nt; ++k) {
      const Eigen::VectorXd X = generalizedCoordinates(sys, y(k));
      v.row(k) = internalLoads(m, X, y(k).segment(nq, sys.nu()), snap(k).acceleration,
                               appliedForces(snap(k)))
                     .transpose();
    }
    add("/internal_loads/" + m.name, numbered("load", m.rows()), "",
        [&](auto k, auto c) { return v(k, c); });
  }
  if (setup.loop) b.control(u, *setup.loop);
  CoupledSystem& mut = const_cast<CoupledSystem&>(sys); // the invariants re-evaluate M
  Eigen::MatrixXd inv(nt, 7);
  for (Eigen::Index k = 0; k < nt; ++k) {
    const CoupledSystem::Invariants i = mut.invariants(y(k).head(sys.stateSize()));
    inv.row(k) << i.energy, i.linearMomentum.transpose(), i.angularMomentumCm.transpose();
  }
  add("/invariants/energy", {"energy"}, F + "*" + L, [&](auto k, auto) { return inv(k, 0); });
  add("/invariants/linear_momentum", xyz, u.mass + "*" + L + "/" + T,
      [&](auto k, auto c) { return inv(k, 1 + c); });
  add("/invariants/angular_momentum_cm", xyz, u.mass + "*" + L + "^2/" + T,
      [&](auto k, auto c) { return inv(k, 4 + c); });
  return b.finish();
}

void writeSimulationResults(const std::filesystem::path& file, const Scenario& scenario,
                            const SimulationSetup& setup, const SimulationResult& r,
                            const SimulateRunInfo& info) {
  if (r.status != SimulationStatus::Success)
    throw std::invalid_argument("not writing the results of a failed run: " + r.message);
  const std::vector<SeriesTable> series = simulationSeries(setup, r);
  ResultsWriter w(file.string());
  w.dataset("/time", r.time, {r.time.size()}, setup.units.time);
  for (const SeriesTable& s : series) {
    std::vector<double> v(static_cast<std::size_t>(s.values.size()));
    for (Eigen::Index k = 0; k < s.values.rows(); ++k)
      for (Eigen::Index c = 0; c < s.values.cols(); ++c)
        v[static_cast<std::size_t>(k * s.values.cols() + c)] = s.values(k, c);
    w.dataset(
        s.path, v,
        {static_cast<std::uint64_t>(s.values.rows()), static_cast<std::uint64_t>(s.values.cols())},
        s.units);
    w.attribute(s.path, "columns", joined(s.columns, " "));
  }
  if (!r.events.empty()) { // not a series: one row per located switching event
    std::vector<double> v;
    for (const SimulationEvent& e : r.events)
      v.insert(v.end(),
               {e.time, static_cast<double>(e.function), static_cast<double>(e.direction)});
    w.dataset("/control/events", v, {r.events.size(), 3}, setup.units.time);
    w.attribute("/control/events", "columns", std::string("time function direction"));
    if (setup.loop) { // what each function index is: "<system>.<k>", space-separated
      std::vector<std::string> names;
      for (int i = 0; i < setup.loop->eventCount(); ++i) names.push_back(setup.loop->eventName(i));
      w.attribute("/control/events", "functions", joined(names, " "));
    }
  }
  w.attribute("/", "format", std::string("flexdyn-results"));
  w.attribute("/", "kind", std::string("simulate"));
  w.attribute("/", "schema_version", std::int64_t{1});
  w.attribute("/", "tool_version", info.toolVersion);
  w.attribute("/", "command", info.command);
  w.attribute("/", "scenario", scenario.text);
  w.attribute("/", "scenario_file", scenario.file.string());
  w.attribute("/", "databases", joined(setup.databases, ";"));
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
  w.attribute("/", "integrator", std::string(toString(setup.options.integrator)));
  w.attribute("/", "rtol", setup.options.rtol);
  w.attribute("/", "atol", setup.options.atol);
  if (fixedStep(setup.options.integrator))
    w.attribute("/", "step", setup.options.step); // as given: shortened to fill print intervals
  if (setup.options.integrator == IntegratorKind::GeneralizedAlpha)
    w.attribute("/", "rho_infinity", setup.options.rhoInfinity);
  w.attribute("/", "steps", static_cast<std::int64_t>(r.steps));
  w.attribute("/", "restarts", static_cast<std::int64_t>(r.restarts));
  w.attribute("/", "rhs_evaluations", static_cast<std::int64_t>(r.rhsEvaluations));
  w.attribute("/", "forces", joined(setup.forceLabels, "; "));
  w.attribute("/", "load_axes",
              std::string("interface loads: station axes, moment about the "
                          "interface point, load of the appendage on the "
                          "station; sections: appendage axes, about the cut"));
  w.save(file);
}

void writeSimulationCsv(const std::filesystem::path& dir, const SimulationResult& r,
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
      out << r.time[static_cast<std::size_t>(k)];
      for (Eigen::Index c = 0; c < s.values.cols(); ++c) out << ',' << s.values(k, c);
      out << '\n';
    }
    if (!out) throw ResultsFileError(p.string() + ": write failed");
  }
}

} // namespace flexdyn::solve
