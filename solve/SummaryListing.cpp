#include "solve/SummaryListing.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace flexdyn::solve {

namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string row(const std::string& label, const Eigen::VectorXd& v) {
  std::string s = "  " + label;
  if (s.size() < 28) s.resize(28, ' ');
  for (Eigen::Index i = 0; i < v.size(); ++i) s += fmt(" %15.6E", v[i]);
  return s + "\n";
}

/// The block's head and the station's attitude (y = [R_o, quaternion, ...]).
void attitudeRows(std::ostream& out, const synth::Units& u, double t, const Eigen::VectorXd& y) {
  const double deg = 180.0 / M_PI;
  out << "\n"
      << std::string(100, '=') << "\n TIME = " << fmt("%.4f", t) << " " << u.time
      << "\n\n ATTITUDE INFORMATION\n";
  const Eigen::Matrix3d C = CoupledSystem::attitude(y.data());
  Eigen::VectorXd e(3);
  e << std::atan2(C(2, 1), C(2, 2)) * deg, std::asin(std::clamp(-C(2, 0), -1.0, 1.0)) * deg,
      std::atan2(C(1, 0), C(0, 0)) * deg;
  out << row("SPACECRAFT EULER 321 (DEG)", e) << row("SPACECRAFT QUATERNION", y.segment<4>(3));
}

/// Applied forces and the interaction loads by both methods (station axes); with control
/// systems their torque on the station first.
template <class Name>
void interactionRows(std::ostream& out, const Snapshot& s, Name&& name, bool control = false) {
  out << "\n TORQUES AND FORCES (STATION AXES)        FX/TX           FY/TY           FZ/TZ\n";
  if (control) out << row("CONTROL SYSTEM TORQUE", s.controlTorque);
  for (std::size_t f = 0; f < s.forces.size(); ++f)
    out << row("DSTURB FORCE " + std::to_string(f + 1), s.forces[f].force)
        << row("DSTURB TORQUE " + std::to_string(f + 1), s.forces[f].moment);
  out << " INTERACTION FORCES/TORQUES\n";
  for (std::size_t j = 0; j < s.modalAcceleration.size(); ++j) {
    const std::string n = name(j);
    out << row(n + " FORCE (MA)", s.modalAcceleration[j].force)
        << row(n + " TORQUE (MA)", s.modalAcceleration[j].moment)
        << row(n + " FORCE (MD)", s.modalDisplacement[j].force)
        << row(n + " TORQUE (MD)", s.modalDisplacement[j].moment);
  }
}

/// Section loads of every appendage's cuts (a system with cuts(j) and appendageName(j)).
template <class System> void sectionRows(std::ostream& out, const Snapshot& s, const System& sys) {
  bool sections = false;
  for (std::size_t j = 0; j < sys.appendageCount(); ++j)
    for (std::size_t c = 0; c < sys.cuts(j).size(); ++c) {
      if (!sections) out << " SECTION LOADS (APPENDAGE AXES, ABOUT THE CUT)\n";
      sections = true;
      const std::string n = sys.appendageName(j) + "/" + sys.cuts(j)[c].name;
      out << row(n + " FORCE (MA)", s.sections[j][c].force)
          << row(n + " TORQUE (MA)", s.sections[j][c].moment)
          << row(n + " FORCE (MD)", s.sectionsModalDisplacement[j][c].force)
          << row(n + " TORQUE (MD)", s.sectionsModalDisplacement[j][c].moment);
    }
}

/// The artificial-G run: y = [R_o, q, v_o, omega, {Z1, Z2}...].
void writeSpinningListing(std::ostream& out, const SimulationSetup& setup,
                          const SimulationResult& r, double interval) {
  const ArtificialGravitySystem& sys = *setup.spinning;
  const synth::Units& u = setup.units;
  const double deg = 180.0 / M_PI;
  for (std::size_t k = 0; k < r.time.size(); ++k) {
    if (!summaryListed(setup.options, r.time[k], interval)) continue;
    const Eigen::VectorXd& y = r.states[k];
    const Snapshot& s = r.snapshots[k];
    attitudeRows(out, u, r.time[k], y);
    out << "\n BODY RATE (DEG/" << u.time << ")\n"
        << row("SPACECRAFT (STATION AXES)", y.segment<3>(10) * deg)
        << row("RATE - NOMINAL SPIN", (y.segment<3>(10) - setup.spin) * deg);
    out << "\n INERTIAL\n"
        << row("POSITION (" + u.length + ")", y.head<3>()) << row("VELOCITY", y.segment<3>(7))
        << row("ACC", s.acceleration.head<3>());
    out << "\n MODAL RESPONSE (SPINNING) PAIR              Z1              Z2\n";
    for (std::size_t j = 0; j < sys.appendageCount(); ++j) {
      const Eigen::Index off = sys.modalOffset(j), n = sys.pairCount(j);
      for (Eigen::Index i = 0; i < n; ++i) {
        Eigen::VectorXd v(2);
        v << y[off + i], y[off + n + i];
        out << row(sys.appendageName(j) + fmt(" %4.0f", static_cast<double>(i + 1)), v);
      }
    }
    if (const Eigen::Index d = sys.damperOffset(); d >= 0) {
      Eigen::VectorXd v(2);
      v << y[d] * deg, y[d + 1] * deg;
      out << "\n WOBBLE DAMPER                     ANGLE (DEG)  RATE (DEG/" << u.time << ")\n"
          << row("GIMBAL", v) << row("CONTROL SYSTEM TORQUE", s.controlTorque);
    }
    interactionRows(out, s, [&](std::size_t j) { return sys.appendageName(j); });
    sectionRows(out, s, sys);
  }
}

} // namespace

bool summaryListed(const SimulationOptions& o, double t, double interval) {
  if (t == 0) return true;
  if (!(interval > 0)) return false;
  const double dt = printInterval(o);
  return std::abs(t - interval * std::round(t / interval)) <= 0.5 * dt;
}

void writeSummaryListing(std::ostream& out, const SimulationSetup& setup, const SimulationResult& r,
                         double interval) {
  if (setup.spinning) {
    writeSpinningListing(out, setup, r, interval);
    return;
  }
  const CoupledSystem& sys = *setup.system;
  const synth::Units& u = setup.units;
  const double deg = 180.0 / M_PI;
  const Eigen::Index nq = sys.nq();
  for (std::size_t k = 0; k < r.time.size(); ++k) {
    if (!summaryListed(setup.options, r.time[k], interval)) continue;
    const Eigen::VectorXd& y = r.states[k];
    const Snapshot& s = r.snapshots[k];
    attitudeRows(out, u, r.time[k], y);
    for (std::size_t j = 0; j < sys.appendageCount(); ++j)
      if (sys.hingeCount(j) > 0)
        out << row(sys.appendageName(j) + " HINGE (DEG)",
                   y.segment(sys.hingeOffset(j) + 1, sys.hingeCount(j)) * deg);
    out << "\n BODY RATE (DEG/" << u.time << ")\n"
        << row("SPACECRAFT (STATION AXES)", y.segment<3>(nq + 3) * deg);
    for (std::size_t j = 0; j < sys.appendageCount(); ++j)
      if (sys.hingeCount(j) > 0)
        out << row(sys.appendageName(j) + " HINGE RATE",
                   y.segment(nq + sys.hingeOffset(j), sys.hingeCount(j)) * deg);
    out << "\n INERTIAL\n"
        << row("POSITION (" + u.length + ")", y.head<3>()) << row("VELOCITY", y.segment<3>(nq))
        << row("ACC", s.acceleration.head<3>());
    out << "\n MODAL RESPONSE            MODE             ETA          ETADOT         ETADDOT\n";
    auto modes = [&](const std::string& who, Eigen::Index off, Eigen::Index n) {
      for (Eigen::Index i = 0; i < n; ++i) {
        Eigen::VectorXd v(3);
        v << y[off + 1 + i], y[nq + off + i], s.acceleration[off + i];
        out << row(who + fmt(" %4.0f", static_cast<double>(i + 1)), v);
      }
    };
    modes(sys.stationName(), 6, sys.stationModeCount());
    for (std::size_t j = 0; j < sys.appendageCount(); ++j)
      modes(sys.appendageName(j), sys.modeOffset(j), sys.modeCount(j));
    interactionRows(
        out, s, [&](std::size_t j) { return sys.appendageName(j); }, setup.loop != nullptr);
    sectionRows(out, s, sys);
    bool drives = false; // hinge torques: histories, drive outputs and held hinges' constraints
    for (std::size_t j = 0; j < sys.appendageCount(); ++j)
      if (sys.hingeCount(j) > 0) {
        if (!drives) out << " DRIVER CONTROL TORQUE (HINGE AXES)\n";
        drives = true;
        out << row(sys.appendageName(j), s.hingeTorques[j]);
      }
  }
}

} // namespace flexdyn::solve
