#include "solve/ControlLoop.hpp"

#include "control/SampledBlock.hpp"
#include "control/SunEphemeris.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flexdyn::solve {

namespace {

constexpr const char* kAxis[3] = {"x", "y", "z"};

/// Units of a block's state or output by its name (control/*.hpp list them).
SignalKind kindOf(const std::string& name) {
  const auto has = [&name](const char* s) { return name.find(s) != std::string::npos; };
  if (has("torque_rate")) return SignalKind::TorqueRate;
  if (has("torque")) return SignalKind::Torque;
  if (has("impulse")) return SignalKind::Impulse;
  if (has("momentum")) return SignalKind::AngularMomentum;
  if (has("error") || has("leadlag")) return SignalKind::Angle;
  return SignalKind::Dimensionless; // jet on states, firing, locked, the drive signal (V)
}

std::unique_ptr<control::ControlBlock> sampled(std::unique_ptr<control::ControlBlock> b,
                                               double period, const std::string& name) {
  if (period == 0) return b;
  if (!(period > 0) || !std::isfinite(period))
    throw ControlLoopError("control system " + name + ": sample_period must be > 0");
  return std::make_unique<control::SampledBlock>(std::move(b), period);
}

} // namespace

struct ControlLoop::System {
  enum class Kind { Jets, Cmg, ContinuousDrive, OnOffDrive };
  Kind kind = Kind::Jets;
  std::string name;
  std::unique_ptr<control::ControlBlock> block;
  Eigen::Index x0 = 0; // offset of its states in y: the block's, then the drives' work
  int nx = 0, nb = 0, g0 = 0, ng = 0;
  std::vector<double> u, out;
  std::vector<int> crossed;
  std::vector<SignalInfo> signals;
  // Attitude control: the channels' axes, the sensor, the actuators.
  std::vector<int> axes;
  StationPoint sensor, actuator;
  bool cmgLoop = false;
  std::vector<StationPoint> jetAt;
  std::vector<Eigen::Vector3d> jetForce; // thrust times direction, S
  Eigen::Vector3d error = Eigen::Vector3d::Zero(), rate = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero(); // on the station about O_S
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // the jets' resultant, S
  // Array drives.
  std::size_t appendage = 0;
  Eigen::Index axis = 0, hinge = 0; // hinge: the speed's index in u
  DriveCommand command;
  double commanded = 0;
  bool locked() const {
    return kind == Kind::OnOffDrive && out[control::OnOffArrayDrive::Locked] > 0.5;
  }
};

struct ControlLoop::Tracker {
  explicit Tracker(control::SunTracker t) : tracker(std::move(t)) {}
  std::string name;
  std::size_t appendage = 0;
  Eigen::Index hinge = 0; // first hinge speed
  control::SunTracker tracker;
  control::TrackingCommand command;
  control::Illumination light;
  Eigen::Vector3d sun = Eigen::Vector3d::UnitX(); // station axes
  double pointing = 0;                            // actual normal to the Sun, rad
  double branch = 0;                              // the second angle's root, chosen at the start
  bool startPointed = false;
  std::vector<SignalInfo> signals;
};

ControlLoop::ControlLoop(CoupledSystem& structure, Guidance guidance)
    : sys_(structure), guidance_(std::move(guidance)), ny_(structure.stateSize()) {
  if (!guidance_.reference)
    guidance_.reference = std::make_shared<control::InertialHold>(Eigen::Quaterniond::Identity());
  if (!(guidance_.timeScale > 0) || !std::isfinite(guidance_.timeScale))
    throw ControlLoopError("guidance: the time scale must be > 0");
  if (guidance_.orbit)
    for (int a = 0; a < 3; ++a)
      orbitSignals_.push_back({std::string("position_") + kAxis[a], SignalKind::Length});
  position_.setZero();
  sunRateInertial_.setZero();
  sunPosition_ = Eigen::Vector3d::UnitX();
  ydWork_ = Eigen::VectorXd::Zero(ny_);
}

ControlLoop::~ControlLoop() = default;

std::size_t ControlLoop::systemCount() const {
  return systems_.size();
}
const std::string& ControlLoop::systemName(std::size_t i) const {
  return systems_.at(i)->name;
}
std::string ControlLoop::eventName(int function) const {
  for (const auto& s : systems_)
    if (function >= s->g0 && function < s->g0 + s->ng)
      return s->name + "." + std::to_string(function - s->g0);
  return std::to_string(function);
}

const std::vector<SignalInfo>& ControlLoop::signals(std::size_t i) const {
  return systems_.at(i)->signals;
}
std::size_t ControlLoop::trackerCount() const {
  return trackers_.size();
}
const std::string& ControlLoop::trackerName(std::size_t i) const {
  return trackers_.at(i)->name;
}
const std::vector<SignalInfo>& ControlLoop::trackerSignals(std::size_t i) const {
  return trackers_.at(i)->signals;
}

void ControlLoop::addSystem(std::unique_ptr<System> s) {
  for (const auto& o : systems_)
    if (o->name == s->name) throw ControlLoopError("control system " + s->name + ": defined twice");
  s->x0 = ny_ + nx_;
  s->nb = s->block->stateCount();
  const bool drive =
      s->kind == System::Kind::ContinuousDrive || s->kind == System::Kind::OnOffDrive;
  s->nx = s->nb + (s->kind == System::Kind::OnOffDrive ? 2 : drive ? 1 : 0);
  s->g0 = ng_;
  s->ng = s->block->switchCount();
  s->u.assign(static_cast<std::size_t>(s->block->inputCount()), 0.0);
  s->out.assign(static_cast<std::size_t>(s->block->outputCount()), 0.0);
  s->crossed.assign(static_cast<std::size_t>(s->ng), 0);
  for (const std::string& n : s->block->stateNames()) s->signals.push_back({n, kindOf(n)});
  if (drive) s->signals.push_back({"motor_work", SignalKind::Energy});
  if (s->kind == System::Kind::OnOffDrive)
    s->signals.push_back({"friction_work", SignalKind::Energy});
  for (const std::string& n : s->block->outputNames()) s->signals.push_back({n, kindOf(n)});
  for (std::size_t i = 0; i < s->signals.size(); ++i) // the results' dataset names
    for (std::size_t j = 0; j < i; ++j)
      if (s->signals[i].name == s->signals[j].name)
        throw std::logic_error("control system " + s->name + ": two signals named " +
                               s->signals[i].name);
  nx_ += s->nx;
  ng_ += s->ng;
  gWork_.assign(static_cast<std::size_t>(ng_), 0.0);
  jf0_ = jf1_ = Eigen::VectorXd::Zero(nx_);
  q0_ = q1_ = Eigen::VectorXd::Zero(sys_.nu());
  yWork_ = Eigen::VectorXd::Zero(ny_ + nx_);
  systems_.push_back(std::move(s));
}

void ControlLoop::addReactionJets(std::string name, control::ReactionJetParameters parameters,
                                  AttitudeSensor sensor, std::vector<JetMount> mounts,
                                  double samplePeriod) {
  auto s = std::make_unique<System>();
  s->kind = System::Kind::Jets;
  s->name = std::move(name);
  const std::string who = "control system " + s->name;
  if (mounts.size() != parameters.jets.size())
    throw ControlLoopError(who + ": " + std::to_string(mounts.size()) + " jet mounts for " +
                           std::to_string(parameters.jets.size()) + " jets");
  for (std::size_t j = 0; j < mounts.size(); ++j) {
    const JetMount& m = mounts[j];
    const std::string jw = who + " jet " + std::to_string(j + 1);
    if (!(m.direction.norm() > 0) || !m.direction.allFinite())
      throw ControlLoopError(jw + ": zero or non-finite direction");
    s->jetAt.push_back(sys_.stationPoint(m.grid, m.point, jw));
    s->jetForce.push_back(parameters.jets[j].thrust * m.direction.normalized());
  }
  for (const control::JetChannel& c : parameters.channels) s->axes.push_back(c.axis);
  s->sensor = sys_.stationPoint(sensor.grid, Eigen::Vector3d::Zero(), who + " sensor");
  try {
    s->block = sampled(std::make_unique<control::ReactionJetControl>(std::move(parameters)),
                       samplePeriod, s->name);
  } catch (const control::ReactionJetError& e) {
    throw ControlLoopError(who + ": " + e.what());
  }
  std::vector<SignalInfo> own;
  for (int a : s->axes) {
    own.push_back({std::string("attitude_error_") + kAxis[a], SignalKind::Angle});
    own.push_back({std::string("rate_error_") + kAxis[a], SignalKind::AngularRate});
  }
  for (int a = 0; a < 3; ++a)
    own.push_back({std::string("torque_") + kAxis[a], SignalKind::Torque});
  s->signals = own;
  addSystem(std::move(s));
}

void ControlLoop::addCmg(std::string name, control::SimplifiedCmgParameters parameters,
                         AttitudeSensor sensor, std::optional<std::int64_t> grid,
                         double samplePeriod) {
  auto s = std::make_unique<System>();
  s->kind = System::Kind::Cmg;
  s->name = std::move(name);
  const std::string who = "control system " + s->name;
  for (const control::CmgChannel& c : parameters.channels) s->axes.push_back(c.axis);
  s->cmgLoop = parameters.cmgLoop;
  s->sensor = sys_.stationPoint(sensor.grid, Eigen::Vector3d::Zero(), who + " sensor");
  s->actuator = sys_.stationPoint(grid, Eigen::Vector3d::Zero(), who);
  try {
    s->block = sampled(std::make_unique<control::SimplifiedCmg>(std::move(parameters)),
                       samplePeriod, s->name);
  } catch (const control::CmgError& e) {
    throw ControlLoopError(who + ": " + e.what());
  }
  for (int a : s->axes)
    s->signals.push_back({std::string("attitude_error_") + kAxis[a], SignalKind::Angle});
  addSystem(std::move(s));
}

namespace {

/// The speed index of hinge `axis` of appendage j, or a ControlLoopError.
Eigen::Index hingeSpeed(const CoupledSystem& sys, std::size_t j, Eigen::Index axis,
                        const std::string& who) {
  if (j >= sys.appendageCount()) throw ControlLoopError(who + ": no such appendage");
  if (axis < 0 || axis >= sys.hingeCount(j))
    throw ControlLoopError(who + ": appendage " + sys.appendageName(j) + " has " +
                           std::to_string(sys.hingeCount(j)) + " hinge axes, not axis " +
                           std::to_string(axis + 1));
  return sys.hingeOffset(j) + axis;
}

} // namespace

void ControlLoop::wireDrive(System& s, std::size_t appendage, Eigen::Index axis,
                            DriveCommand command, const std::string& who) const {
  if (command.tracker >= static_cast<int>(trackers_.size()) || command.trackerAxis < 0 ||
      command.trackerAxis > 1)
    throw ControlLoopError(who + ": no such sun tracker or tracker axis");
  s.appendage = appendage;
  s.axis = axis;
  s.command = std::move(command);
  s.signals = {{"command", SignalKind::Angle},
               {"angle", SignalKind::Angle},
               {"rate", SignalKind::AngularRate}};
}

void ControlLoop::addContinuousDrive(std::string name,
                                     control::ContinuousDriveParameters parameters,
                                     std::size_t appendage, Eigen::Index axis, DriveCommand command,
                                     double samplePeriod) {
  auto s = std::make_unique<System>();
  s->kind = System::Kind::ContinuousDrive;
  s->name = std::move(name);
  const std::string who = "control system " + s->name;
  s->hinge = hingeSpeed(sys_, appendage, axis, who);
  try {
    s->block =
        sampled(std::make_unique<control::ContinuousArrayDrive>(parameters), samplePeriod, s->name);
  } catch (const control::ContinuousArrayDriveError& e) {
    throw ControlLoopError(who + ": " + e.what());
  }
  wireDrive(*s, appendage, axis, std::move(command), who);
  addSystem(std::move(s));
}

void ControlLoop::addOnOffDrive(std::string name, control::OnOffDriveParameters parameters,
                                std::size_t appendage, Eigen::Index axis, DriveCommand command) {
  auto s = std::make_unique<System>();
  s->kind = System::Kind::OnOffDrive;
  s->name = std::move(name);
  const std::string who = "control system " + s->name;
  s->hinge = hingeSpeed(sys_, appendage, axis, who);
  for (const auto& o : systems_)
    if (o->kind == System::Kind::OnOffDrive && o->hinge == s->hinge)
      throw ControlLoopError(who + ": hinge already driven by " + o->name);
  try {
    s->block = std::make_unique<control::OnOffArrayDrive>(parameters);
  } catch (const control::OnOffArrayDriveError& e) {
    throw ControlLoopError(who + ": " + e.what());
  }
  wireDrive(*s, appendage, axis, std::move(command), who);
  s->signals.push_back({"holding_torque", SignalKind::Torque});
  addSystem(std::move(s));
}

int ControlLoop::addSunTracker(std::string name, std::size_t appendage,
                               const Eigen::Vector3d& arrayNormal, bool startPointed) {
  const std::string who = "sun tracker " + name;
  if (!guidance_.orbit) throw ControlLoopError(who + ": needs an [orbit]");
  if (appendage >= sys_.appendageCount()) throw ControlLoopError(who + ": no such appendage");
  if (sys_.hingeCount(appendage) < 2)
    throw ControlLoopError(who + ": appendage " + sys_.appendageName(appendage) +
                           " needs two hinge axes (orbit and seasonal adjust)");
  // The hinge in station axes at zero angles: u_k = C_SJ a_k, n0 = C_SJ n0_J.
  const Eigen::Matrix3d C = sys_.appendageOrientation(appendage);
  control::HingeAxes axes;
  axes.first = C * sys_.hingeAxis(appendage, 0);
  axes.second = C * sys_.hingeAxis(appendage, 1);
  axes.arrayNormal = C * arrayNormal;
  std::optional<control::SunTracker> tracker;
  try {
    tracker.emplace(axes);
  } catch (const control::SunTrackingError& e) {
    throw ControlLoopError(who + ": " + e.what());
  }
  auto t = std::make_unique<Tracker>(*tracker);
  t->name = std::move(name);
  t->appendage = appendage;
  t->hinge = sys_.hingeOffset(appendage);
  t->startPointed = startPointed;
  for (int a = 0; a < 3; ++a)
    t->signals.push_back({std::string("sun_") + kAxis[a], SignalKind::Dimensionless});
  t->signals.push_back({"command_1", SignalKind::Angle});
  t->signals.push_back({"command_2", SignalKind::Angle});
  t->signals.push_back({"pointing_error", SignalKind::Angle});
  t->signals.push_back({"sunlit_fraction", SignalKind::Dimensionless});
  trackers_.push_back(std::move(t));
  return static_cast<int>(trackers_.size()) - 1;
}

control::AttitudeState ControlLoop::reference(double t) const {
  control::AttitudeState r = guidance_.reference->at(t * guidance_.timeScale);
  r.angularVelocity *= guidance_.timeScale; // rad per time unit
  return r;
}

void ControlLoop::guide(double t, const double* y) {
  if (t != guidedTime_) { // what depends on t alone, once per time (Newton iterations repeat t)
    guidedTime_ = t;
    reference_ = reference(t);
    if (guidance_.orbit) {
      const double ts = t * guidance_.timeScale; // seconds from the epoch
      position_ = guidance_.orbit->state(ts).position;
      if (!trackers_.empty()) {
        const control::SunPosition sp =
            control::sunPosition(guidance_.epochJulianDate + ts / 86400.0);
        sunPosition_ = sp.distance * sp.direction;
        sunInertial_ = (sunPosition_ - position_).normalized();
        sunRateInertial_ = sp.directionRate * guidance_.timeScale;
        const double Re = guidance_.orbit->earth().radius;
        for (auto& tr : trackers_) tr->light = control::earthShadow(position_, sunPosition_, Re);
      }
    }
  }
  if (trackers_.empty()) return;
  const Eigen::Matrix3d C0 = CoupledSystem::attitude(y); // the sun sensor sees the attitude
  const double* w = y + sys_.nq() + 3;                   // the station's body rate
  for (auto& tr : trackers_) {
    tr->sun = C0.transpose() * sunInertial_;
    // d s_S / dt = C_0^T d s_N / dt - omega x s_S (the Sun's own motion and the station's turn)
    const Eigen::Vector3d sunRate =
        C0.transpose() * sunRateInertial_ - Eigen::Vector3d(w[0], w[1], w[2]).cross(tr->sun);
    const Eigen::Vector2d now(y[tr->hinge + 1], y[tr->hinge + 2]);
    tr->command = tr->tracker.command(tr->sun, sunRate, Eigen::Vector2d(now[0], tr->branch));
    const Eigen::Vector3d n = tr->tracker.arrayNormal(now);
    tr->pointing = std::atan2(n.cross(tr->sun).norm(), n.dot(tr->sun));
  }
}

void ControlLoop::sense(double t, const double* y) {
  const Eigen::Index nq = sys_.nq(), ns = sys_.stationModeCount();
  const double* u = y + nq;
  bool attitude = false;
  for (const auto& s : systems_)
    attitude |= s->kind == System::Kind::Jets || s->kind == System::Kind::Cmg;
  Eigen::Vector3d e = Eigen::Vector3d::Zero(), w(u[3], u[4], u[5]), wRel = w;
  if (attitude) { // e: the rotation vector of C_SB = (C_BI C_0)^T (the commanded axes in S)
    const Eigen::Matrix3d Csb =
        (reference_.inertialToBody * CoupledSystem::attitude(y)).transpose();
    const Eigen::AngleAxisd aa(Csb);
    e = aa.angle() * aa.axis();
    wRel -= Csb * reference_.angularVelocity;
  }
  const Eigen::Map<const Eigen::VectorXd> xs(y + 7, ns), xsd(u + 6, ns);
  for (auto& sp : systems_) {
    System& s = *sp;
    switch (s.kind) {
    case System::Kind::Jets:
    case System::Kind::Cmg: {
      s.error = e;
      s.rate = wRel;
      if (s.sensor.shapes.cols() > 0) { // the grid's own rotation and rate
        s.error.noalias() -= s.sensor.shapes.bottomRows<3>() * xs;
        s.rate.noalias() += s.sensor.shapes.bottomRows<3>() * xsd;
      }
      const auto nc = s.axes.size();
      for (std::size_t c = 0; c < nc; ++c) {
        if (s.kind == System::Kind::Jets) {
          s.u[2 * c] = s.error[s.axes[c]];
          s.u[2 * c + 1] = s.rate[s.axes[c]];
        } else {
          s.u[c] = s.error[s.axes[c]];
        }
      }
      if (s.cmgLoop)
        for (int a = 0; a < 3; ++a) s.u[nc + static_cast<std::size_t>(a)] = w[a];
      break;
    }
    case System::Kind::ContinuousDrive:
    case System::Kind::OnOffDrive:
      s.commanded = s.command.tracker >= 0 ? trackers_[static_cast<std::size_t>(s.command.tracker)]
                                                 ->command.angles[s.command.trackerAxis]
                                           : s.command.angle(t);
      s.u[0] = s.commanded;
      s.u[1] = y[s.hinge + 1];
      s.u[2] = u[s.hinge];
      break;
    }
  }
  readHoldingTorques();
}

void ControlLoop::readHoldingTorques() {
  for (auto& s : systems_)
    if (s->kind == System::Kind::OnOffDrive)
      s->u[control::OnOffArrayDrive::HoldingTorque] = sys_.holdingTorque(s->appendage, s->axis);
}

void ControlLoop::actuate(double t, const double* y) {
  Eigen::VectorXd& f = sys_.controlForce();
  f.setZero();
  for (auto& sp : systems_) {
    System& s = *sp;
    s.block->outputs(t, y + s.x0, s.u.data(), s.out.data());
    switch (s.kind) {
    case System::Kind::Jets:
      s.torque.setZero();
      s.force.setZero();
      for (std::size_t j = 0; j < s.jetAt.size(); ++j)
        if (s.out[j] > 0.5) {
          CoupledSystem::addWrench(s.jetAt[j], s.jetForce[j], Eigen::Vector3d::Zero(), f);
          s.torque += s.jetAt[j].position.cross(s.jetForce[j]);
          s.force += s.jetForce[j];
        }
      break;
    case System::Kind::Cmg:
      s.torque = Eigen::Vector3d(s.out[0], s.out[1], s.out[2]);
      CoupledSystem::addWrench(s.actuator, Eigen::Vector3d::Zero(), s.torque, f);
      break;
    case System::Kind::ContinuousDrive:
    case System::Kind::OnOffDrive:
      if (!sys_.hingeHeld(s.appendage, s.axis)) // a held hinge's torque is the constraint's
        f[s.hinge] += s.out[0];                 // array_torque
      break;
    }
  }
}

Eigen::VectorXd ControlLoop::initialState(double t0, const Eigen::VectorXd& ys) {
  if (ys.size() != ny_) throw ControlLoopError("control loop: structure state size");
  Eigen::VectorXd y = Eigen::VectorXd::Zero(stateSize());
  y.head(ny_) = ys;
  const Eigen::Index nq = sys_.nq();
  // A drive at rest starts held, so that its holding torque is known to its friction logic.
  for (auto& s : systems_)
    if (s->kind == System::Kind::OnOffDrive)
      sys_.holdHinge(s->appendage, s->axis, y[nq + s->hinge] == 0.0);
  for (auto& tr : trackers_) tr->branch = y[tr->hinge + 2];
  guide(t0, y.data());
  for (auto& tr : trackers_) { // the root nearest the hinges' angles at the start, kept
    tr->branch = tr->command.angles[1];
    if (!tr->startPointed) continue;
    for (int k = 0; k < 2; ++k) {
      y[tr->hinge + 1 + k] = tr->command.angles[k];
      y[nq + tr->hinge + k] = tr->command.rates[k];
    }
  }
  guide(t0, y.data());
  sense(t0, y.data());
  actuate(t0, y.data());
  if (sys_.derivatives(t0, y.data(), ydWork_.data()) != EvaluationStatus::Ok)
    throw ControlLoopError("control loop: the structure cannot be evaluated at the start");
  sense(t0, y.data());
  for (auto& s : systems_) s->block->initialize(t0, s->u.data(), y.data() + s->x0);
  needsHolding_ = false;
  for (auto& s : systems_)
    if (s->kind == System::Kind::OnOffDrive) {
      s->block->outputs(t0, y.data() + s->x0, s->u.data(), s->out.data());
      sys_.holdHinge(s->appendage, s->axis, s->locked());
      needsHolding_ |= s->locked();
    }
  return y;
}

void ControlLoop::blockRates(double t, const double* y, double* xdot) const {
  for (const auto& s : systems_) {
    double* xd = xdot + (s->x0 - ny_);
    if (s->nb > 0) s->block->derivatives(t, y + s->x0, s->u.data(), xd);
    const double rate = s->u.size() > 2 ? s->u[2] : 0.0;
    switch (s->kind) { // the drives' work: torque times the hinge rate
    case System::Kind::ContinuousDrive:
      xd[s->nb] = s->out[control::ContinuousArrayDrive::ArrayTorque] * rate;
      break;
    case System::Kind::OnOffDrive:
      xd[s->nb] = s->out[control::OnOffArrayDrive::MotorTorque] * rate;
      xd[s->nb + 1] = s->out[control::OnOffArrayDrive::FrictionTorque] * rate;
      break;
    default:
      break;
    }
  }
}

EvaluationStatus ControlLoop::derivatives(double t, const double* y, double* ydot) {
  guide(t, y);
  sense(t, y);
  actuate(t, y);
  const EvaluationStatus st = sys_.derivatives(t, y, ydot);
  if (st != EvaluationStatus::Ok) return st;
  readHoldingTorques();
  blockRates(t, y, ydot + ny_);
  for (Eigen::Index i = ny_; i < ny_ + nx_; ++i)
    if (!std::isfinite(ydot[i])) return EvaluationStatus::NonFinite;
  return EvaluationStatus::Ok;
}

EvaluationStatus ControlLoop::events(double t, const double* y, double* g) {
  guide(t, y);
  sense(t, y);
  if (needsHolding_) { // the holding torques of the present state
    actuate(t, y);
    const EvaluationStatus st = sys_.derivatives(t, y, ydWork_.data());
    if (st != EvaluationStatus::Ok) return st;
    readHoldingTorques();
  }
  for (auto& s : systems_)
    if (s->ng > 0) s->block->switching(t, y + s->x0, s->u.data(), g + s->g0);
  return EvaluationStatus::Ok;
}

void ControlLoop::onEvent(double t, Eigen::VectorXd& y, const std::vector<int>& crossed) {
  if (events(t, y.data(), gWork_.data()) != EvaluationStatus::Ok) return; // the inputs at t
  const Eigen::Index nq = sys_.nq();
  for (auto& s : systems_) {
    bool any = false;
    for (int i = 0; i < s->ng; ++i) {
      s->crossed[static_cast<std::size_t>(i)] = crossed[static_cast<std::size_t>(s->g0 + i)];
      any |= s->crossed[static_cast<std::size_t>(i)] != 0;
    }
    if (!any) continue;
    if (s->kind == System::Kind::OnOffDrive && !sys_.hingeHeld(s->appendage, s->axis)) {
      // A slipping drive's holding torque: its hinge held for one evaluation at (t, y), its own
      // torque left out and everything else as it acts now.
      sys_.holdHinge(s->appendage, s->axis, true);
      const double rate = y[nq + s->hinge];
      y[nq + s->hinge] = 0.0;
      actuate(t, y.data());
      const EvaluationStatus st = sys_.derivatives(t, y.data(), ydWork_.data());
      y[nq + s->hinge] = rate;
      s->u[control::OnOffArrayDrive::HoldingTorque] =
          st == EvaluationStatus::Ok ? sys_.holdingTorque(s->appendage, s->axis) : 0.0;
      sys_.holdHinge(s->appendage, s->axis, false);
    }
    s->block->onEvent(t, y.data() + s->x0, s->u.data(), s->crossed);
  }
  needsHolding_ = false;
  for (auto& s : systems_)
    if (s->kind == System::Kind::OnOffDrive) {
      s->block->outputs(t, y.data() + s->x0, s->u.data(), s->out.data());
      sys_.holdHinge(s->appendage, s->axis, s->locked());
      if (s->locked()) y[nq + s->hinge] = 0.0; // stuck: at rest relative to the station
      needsHolding_ |= s->locked();
    }
}

std::vector<double> ControlLoop::breakpoints(double duration) const {
  std::vector<double> b = sys_.forceBreakpoints();
  const std::vector<double> c = controlBreakpoints(duration);
  b.insert(b.end(), c.begin(), c.end());
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  return b;
}

std::vector<double> ControlLoop::controlBreakpoints(double duration) const {
  std::vector<double> b;
  for (const auto& s : systems_) {
    if (s->command.tracker < 0) { // a drive's command history: its steps and corners
      const std::vector<double> c = s->command.angle.breakpoints();
      b.insert(b.end(), c.begin(), c.end());
    }
    if (const double T = s->block->samplePeriod(); T > 0)
      for (long k = 1; static_cast<double>(k) * T < duration; ++k)
        b.push_back(static_cast<double>(k) * T);
  }
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  return b;
}

void ControlLoop::atBreakpoint(double t, Eigen::VectorXd& y) {
  bool any = false;
  for (const auto& s : systems_)
    if (const double T = s->block->samplePeriod(); T > 0) any = true;
  if (!any) return;
  guide(t, y.data());
  sense(t, y.data());
  for (auto& s : systems_)
    if (const double T = s->block->samplePeriod(); T > 0) {
      const double k = std::round(t / T);
      if (k >= 1 && std::abs(t - k * T) <= 1e-9 * std::max(1.0, std::abs(t)))
        s->block->sample(t, y.data() + s->x0, s->u.data());
    }
}

EvaluationStatus ControlLoop::snapshot(double t, const Eigen::VectorXd& y, Snapshot& out) {
  guide(t, y.data());
  sense(t, y.data());
  actuate(t, y.data());
  const EvaluationStatus st = sys_.snapshot(t, y.head(ny_), out);
  if (st != EvaluationStatus::Ok) return st;
  out.controlSignals.clear();
  out.controlTorque.setZero();
  // The jets' torque about the centre of mass (S; undeformed geometry): their moment about O_S
  // less c x F. The CMG's is a pure torque.
  const Eigen::Matrix3d C0 = CoupledSystem::attitude(y.data());
  const Eigen::Vector3d c = C0.transpose() * (sys_.centreOfMass(y.head(ny_)) - y.head<3>());
  readHoldingTorques();
  for (auto& sp : systems_) {
    System& s = *sp;
    if (s.kind == System::Kind::OnOffDrive) // its friction torque from the holding torque
      s.block->outputs(t, y.data() + s.x0, s.u.data(), s.out.data());
    Eigen::VectorXd v(static_cast<Eigen::Index>(s.signals.size()));
    Eigen::Index k = 0;
    switch (s.kind) {
    case System::Kind::Jets:
      for (int a : s.axes) {
        v[k++] = s.error[a];
        v[k++] = s.rate[a];
      }
      for (int a = 0; a < 3; ++a) v[k++] = (s.torque - c.cross(s.force))[a];
      out.controlTorque += s.torque - c.cross(s.force);
      break;
    case System::Kind::Cmg:
      for (int a : s.axes) v[k++] = s.error[a];
      out.controlTorque += s.torque;
      break;
    case System::Kind::ContinuousDrive:
    case System::Kind::OnOffDrive:
      v[k++] = s.commanded;
      v[k++] = s.u[1];
      v[k++] = s.u[2];
      if (s.kind == System::Kind::OnOffDrive) v[k++] = s.u[3];
      break;
    }
    for (int i = 0; i < s.nx; ++i) v[k++] = y[s.x0 + i];
    for (double o : s.out) v[k++] = o;
    out.controlSignals.push_back(std::move(v));
  }
  for (const auto& tr : trackers_) {
    Eigen::VectorXd v(static_cast<Eigen::Index>(tr->signals.size()));
    v << tr->sun, tr->command.angles, tr->pointing, tr->light.sunlitFraction;
    out.controlSignals.push_back(std::move(v));
  }
  if (guidance_.orbit) out.controlSignals.push_back(position_);
  return EvaluationStatus::Ok;
}

std::size_t ControlLoop::discreteSize() const {
  std::size_t n = trackers_.size();
  for (const auto& s : systems_)
    n += static_cast<std::size_t>(s->block->discreteSize()) +
         (s->kind == System::Kind::OnOffDrive ? 2 : 0);
  return n;
}

std::vector<double> ControlLoop::saveDiscrete() const {
  std::vector<double> d(discreteSize());
  double* at = d.data();
  for (const auto& s : systems_) {
    s->block->saveDiscrete(at);
    at += s->block->discreteSize();
    if (s->kind == System::Kind::OnOffDrive) {
      *at++ = sys_.hingeHeld(s->appendage, s->axis) ? 1 : 0;
      *at++ = sys_.holdingTorque(s->appendage, s->axis);
    }
  }
  for (const auto& tr : trackers_) *at++ = tr->branch;
  return d;
}

void ControlLoop::restoreDiscrete(const std::vector<double>& saved) {
  if (saved.size() != discreteSize())
    throw ControlLoopError("control loop: the saved discrete state has " +
                           std::to_string(saved.size()) + " values, its control systems " +
                           std::to_string(discreteSize()));
  const double* at = saved.data();
  std::vector<double> holding; // set once every hold is (holdHinge zeroes them)
  for (auto& s : systems_) {
    try {
      s->block->restoreDiscrete(at);
      at += s->block->discreteSize();
      if (s->kind == System::Kind::OnOffDrive) {
        sys_.holdHinge(s->appendage, s->axis, control::savedMode(*at++, 0, 1, "hinge hold") == 1);
        holding.push_back(*at++);
      }
    } catch (const control::DiscreteStateError& e) {
      throw ControlLoopError("control system " + s->name + ": " + e.what());
    }
  }
  needsHolding_ = false;
  auto h = holding.begin();
  for (auto& s : systems_)
    if (s->kind == System::Kind::OnOffDrive) {
      const double torque = *h++;
      if (!std::isfinite(torque))
        throw ControlLoopError("control system " + s->name + ": saved holding torque not finite");
      if (!sys_.hingeHeld(s->appendage, s->axis)) continue;
      sys_.restoreHoldingTorque(s->appendage, s->axis, torque);
      needsHolding_ = true;
    }
  for (auto& tr : trackers_) {
    if (!std::isfinite(*at))
      throw ControlLoopError("sun tracker " + tr->name + ": saved angle not finite");
    tr->branch = *at++;
  }
}

void ControlLoop::jacobians(double t, const double* y, double c, Eigen::MatrixXd& J,
                            Eigen::MatrixXd& B, Eigen::MatrixXd& F) {
  const Eigen::Index nq = sys_.nq(), nu = sys_.nu();
  J.setZero(nx_, nx_);
  B.setZero(nu, nx_);
  F.setZero(nx_, nu);
  Eigen::VectorXd& w = yWork_;
  w = Eigen::Map<const Eigen::VectorXd>(y, ny_ + nx_);
  const auto evaluate = [&](Eigen::VectorXd& xdot, Eigen::VectorXd& Q) {
    guide(t, w.data());
    sense(t, w.data());
    actuate(t, w.data());
    blockRates(t, w.data(), xdot.data());
    Q = sys_.controlForce();
  };
  evaluate(jf0_, q0_);
  for (Eigen::Index i = 0; i < nx_; ++i) { // the blocks' states: J and B
    const double xi = w[ny_ + i], d = 1e-7 * std::max(1.0, std::abs(xi));
    w[ny_ + i] = xi + d;
    evaluate(jf1_, q1_);
    w[ny_ + i] = xi;
    J.col(i) = (jf1_ - jf0_) / d;
    B.col(i) = (q1_ - q0_) / d;
  }
  for (Eigen::Index i = 0; i < nu; ++i) { // the speeds, and the coordinates with them: F
    const double d = 1e-7 * std::max(1.0, std::abs(w[nq + i]));
    w[nq + i] += d;
    if (i < 3) {
      w[i] += c * d;
    } else if (i < 6) { // the attitude turned by c d about body axis i - 3 (eq. 7)
      const Eigen::Quaterniond q =
          (Eigen::Quaterniond(w[3], w[4], w[5], w[6]) *
           Eigen::Quaterniond(Eigen::AngleAxisd(c * d, Eigen::Vector3d::Unit(i - 3))))
              .normalized();
      w.segment<4>(3) << q.w(), q.x(), q.y(), q.z();
    } else {
      w[i + 1] += c * d;
    }
    evaluate(jf1_, q1_);
    w.head(ny_) = Eigen::Map<const Eigen::VectorXd>(y, ny_);
    F.col(i) = (jf1_ - jf0_) / d;
  }
  guide(t, y); // the loop's signals and the structure's control force back at y
  sense(t, y);
  actuate(t, y);
}

} // namespace flexdyn::solve
