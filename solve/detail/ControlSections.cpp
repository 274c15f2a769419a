#include "solve/detail/ControlSections.hpp"

#include "control/SunEphemeris.hpp"
#include "solve/detail/SolverSections.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <span>

namespace flexdyn::solve::detail {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr const char* kAxisName[3] = {"x", "y", "z"};

/// First line of each control system's or tracker's name (they share /control/<name>).
using NameLines = std::map<std::string, int>;

std::string controlName(TableReader& t, NameLines& names) {
  const std::string n = t.string("name");
  if (n.empty()) t.fail("name", "empty name");
  if (n.find('/') != std::string::npos)
    t.fail("name", "'" + n + "': no '/' (the name is the results group /control/<name>)");
  for (const char* reserved : {"events", "torque", "orbit"})
    if (n == reserved) t.fail("name", "'" + n + "' is reserved (the results' /control/" + n + ")");
  const auto [it, fresh] = names.emplace(n, t.at("name").line);
  if (!fresh)
    t.fail("name", "duplicate control system name '" + n + "' (first at line " +
                       std::to_string(it->second) + ")");
  return n;
}

/// A required number, > 0 (or >= 0 with `zeroOk`).
double required(TableReader& t, std::string_view k, bool zeroOk = false) {
  const double v = t.number(k);
  if (!(v > 0) && !(zeroOk && v == 0)) t.fail(k, zeroOk ? "must be >= 0" : "must be > 0");
  return v;
}

/// `k` in rad or `k_deg` in degrees (not both), converted to rad; nothing when neither is given.
/// `given` is the key that was.
std::optional<double> optionalAngle(TableReader& t, const std::string& k, std::string& given) {
  const std::string d = k + "_deg";
  if (t.has(k) && t.has(d)) t.fail(d, "give " + k + " (rad) or " + d + ", not both");
  given = t.has(d) ? d : k;
  if (const auto v = t.optionalNumber(d)) return *v * kDeg;
  return t.optionalNumber(k);
}

/// axis = "x" | "y" | "z" (station axes) as 0, 1, 2.
int stationAxis(TableReader& t) {
  const std::string a = t.string("axis");
  for (int i = 0; i < 3; ++i)
    if (a == kAxisName[i]) return i;
  t.fail("axis", "'" + a + "': expected \"x\", \"y\" or \"z\" (station axes)");
}

/// The appendage named by `key`, which must have at least `hinges` hinge axes.
const AppendageSpec& hingedAppendage(TableReader& t, std::string_view key, const Scenario& s,
                                     std::size_t hinges, const std::string& why) {
  const std::string name = t.string(key);
  for (const AppendageSpec& a : s.appendages)
    if (a.name == name) {
      if (a.hingeAxes.size() < hinges)
        t.fail(key, "appendage " + name + " has " + std::to_string(a.hingeAxes.size()) +
                        " hinge axes: " + why);
      return a;
    }
  t.fail(key, "no appendage named '" + name + "'");
}

/// "YYYY-MM-DDThh:mm:ss" (UTC, taken for TT: docs/scenario.md) as a Julian date.
double epochJulianDate(TableReader& t) {
  const std::string v = t.string("epoch");
  int year = 0, month = 0, day = 0, hour = 0, minute = 0, used = 0;
  double second = 0;
  const bool parsed = std::sscanf(v.c_str(), "%4d-%2d-%2dT%2d:%2d:%lf%n", &year, &month, &day,
                                  &hour, &minute, &second, &used) == 6 &&
                      used == static_cast<int>(v.size());
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  const int days[12] = {31, leap ? 29 : 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (!parsed || month < 1 || month > 12 || day < 1 || day > days[month - 1] || hour < 0 ||
      hour > 23 || minute < 0 || minute > 59 || !(second >= 0 && second < 60))
    t.fail("epoch", "'" + v + "': expected a date and time \"YYYY-MM-DDThh:mm:ss\"");
  return control::julianDate(year, month, day, hour + minute / 60.0 + second / 3600.0);
}

OrbitSpec readOrbit(TableReader& t, const Scenario& s) {
  OrbitSpec o;
  o.at = t.at();
  if (s.units.time != "s")
    throw ScenarioError(o.at, t.path(),
                        "the orbit and the Sun run in seconds: [units] time = \"" + s.units.time +
                            "\" (line " + std::to_string(s.unitsAt.line) + ") must be \"s\"");
  control::OrbitalElements& e = o.elements;
  e.semiMajorAxis = required(t, "semi_major_axis");
  e.eccentricity = t.number("eccentricity");
  if (!(e.eccentricity >= 0 && e.eccentricity < 1)) t.fail("eccentricity", "must be in [0, 1)");
  e.inclination = t.number("inclination_deg") * kDeg;
  e.raan = t.optionalNumber("raan_deg").value_or(0.0) * kDeg;
  e.argumentOfPerigee = t.optionalNumber("argument_of_perigee_deg").value_or(0.0) * kDeg;
  e.meanAnomaly = t.optionalNumber("mean_anomaly_deg").value_or(0.0) * kDeg;
  const bool calendar = t.has("epoch");
  if (calendar && t.has("epoch_julian_date"))
    t.fail("epoch_julian_date", "give epoch or epoch_julian_date, not both");
  if (!calendar && !t.has("epoch_julian_date"))
    throw ScenarioError(o.at, t.path(),
                        "missing: epoch = \"YYYY-MM-DDThh:mm:ss\" or epoch_julian_date (t = 0)");
  o.epochJulianDate = calendar ? epochJulianDate(t) : t.number("epoch_julian_date");
  if (!(o.epochJulianDate >= 2415020.5 && o.epochJulianDate <= 2488069.5))
    t.fail(calendar ? "epoch" : "epoch_julian_date",
           "outside the years 1900-2100 of the Sun's formulas (control/SunEphemeris.hpp)");
  if (auto g = t.optionalTable("earth")) {
    control::EarthZonalModel& m = o.earth;
    m.mu = positive(*g, "mu", m.mu);
    m.radius = positive(*g, "radius", m.radius);
    for (auto [k, v] : {std::pair{"j2", &m.j2}, {"j3", &m.j3}, {"j4", &m.j4}, {"j5", &m.j5}})
      *v = g->optionalNumber(k).value_or(*v);
    g->finish();
  }
  try {
    (void)control::BrouwerLyddane(e, o.earth);
  } catch (const control::OrbitError& x) {
    throw ScenarioError(o.at, t.path(), x.what());
  }
  t.finish();
  return o;
}

AttitudeReferenceSpec readAttitudeReference(TableReader& t, const Scenario& s) {
  AttitudeReferenceSpec r;
  r.at = t.at();
  const std::string mode = t.optionalString("mode").value_or("inertial");
  if (mode == "lvlh") {
    if (!s.orbit) t.fail("mode", "\"lvlh\" follows the orbit: it needs an [orbit]");
    if (t.has("quaternion"))
      t.fail("quaternion", "the axes of mode = \"inertial\" (\"lvlh\" follows the orbit)");
    r.lvlh = true;
  } else if (mode == "inertial") {
    if (const auto q = optionalUnitQuaternion(t, "quaternion"))
      r.orientation = Eigen::Quaterniond((*q)[0], (*q)[1], (*q)[2], (*q)[3]);
  } else {
    t.fail("mode", "'" + mode + "': expected \"inertial\" or \"lvlh\"");
  }
  r.startAtReference = t.optionalBoolean("start_at_reference").value_or(false);
  if (r.startAtReference && s.initial.at.line > 0 &&
      (s.initial.attitude != Eigen::Vector4d(1, 0, 0, 0) ||
       s.initial.rate != Eigen::Vector3d::Zero()))
    t.fail("start_at_reference", "the station starts on the reference: leave out [initial] "
                                 "attitude and rate (line " +
                                     std::to_string(s.initial.at.line) + ")");
  t.finish();
  return r;
}

void readAttitudeController(TableReader& t, NameLines& names, AttitudeControllerSpec& r) {
  r.at = t.at();
  r.name = controlName(t, names);
  r.sensorGridAt = t.at("sensor_grid");
  r.sensorGrid = t.optionalInteger("sensor_grid");
  r.samplePeriod = positive(t, "sample_period", 0.0, true);
}

/// A channel's axis, each once (`seen`).
int channelAxis(TableReader& c, bool (&seen)[3]) {
  const int axis = stationAxis(c);
  if (seen[axis]) c.fail("axis", std::string("axis ") + kAxisName[axis] + " has a channel already");
  seen[axis] = true;
  return axis;
}

/// The [[<t>.channel]] tables, at least one.
std::vector<TableReader> channelTables(TableReader& t) {
  std::vector<TableReader> c = tables(t, "channel");
  if (c.empty())
    throw ScenarioError(t.at(), t.key("channel"),
                        "missing: [[" + t.key("channel") + "]] tables (one per controlled axis)");
  return c;
}

ReactionJetsSpec readReactionJets(TableReader& t, NameLines& names) {
  ReactionJetsSpec r;
  readAttitudeController(t, names, r);
  r.parameters.impulseStates = t.optionalBoolean("impulse").value_or(true);
  bool channel[3] = {false, false, false};
  for (TableReader& c : channelTables(t)) {
    control::JetChannel ch;
    ch.axis = channelAxis(c, channel);
    ch.k1 = required(c, "k1");
    ch.k2 = required(c, "k2");
    std::string key;
    const auto deadband = optionalAngle(c, "deadband", key);
    if (!deadband) c.fail("deadband_deg", "missing (deadband_deg, or deadband in rad)");
    if (!(*deadband > 0)) c.fail(key, "must be > 0");
    ch.deadband = *deadband;
    ch.hysteresis = optionalAngle(c, "hysteresis", key).value_or(0.0);
    if (!(ch.hysteresis >= 0 && ch.hysteresis <= ch.deadband))
      c.fail(key, "must lie in [0, deadband]");
    ch.minimumOnTime = positive(c, "minimum_on_time", 0.0, true);
    c.finish();
    r.parameters.channels.push_back(ch);
  }
  int plus[3] = {0, 0, 0}, minus[3] = {0, 0, 0};
  for (TableReader& j : tables(t, "jet")) {
    JetMountSpec m;
    std::optional<Eigen::Vector3d> point;
    readGridOrPoint(j, m.grid, point, m.gridAt,
                    "grid (a station grid) or point (rigid station) is required");
    m.point = point.value_or(Eigen::Vector3d::Zero());
    const auto direction = j.optionalVector3("direction");
    if (!direction) j.fail("direction", "missing (the thrust's direction [x, y, z], S axes)");
    if (!(direction->norm() > 1e-12)) j.fail("direction", "zero-length direction");
    m.direction = direction->normalized();
    control::ReactionJet jet;
    jet.thrust = required(j, "thrust");
    jet.axis = stationAxis(j);
    if (!channel[jet.axis])
      j.fail("axis", std::string("no channel controls axis ") + kAxisName[jet.axis]);
    const auto sign = j.optionalInteger("sign");
    if (!sign || (*sign != 1 && *sign != -1))
      j.fail("sign", "expected +1 (fires while its channel fires +1) or -1");
    jet.sign = static_cast<int>(*sign);
    ++(jet.sign > 0 ? plus : minus)[jet.axis];
    j.finish();
    r.parameters.jets.push_back(jet);
    r.mounts.push_back(m);
  }
  for (const control::JetChannel& c : r.parameters.channels)
    if (plus[c.axis] == 0 || minus[c.axis] == 0)
      throw ScenarioError(r.at, t.key("jet"),
                          std::string("axis ") + kAxisName[c.axis] +
                              " needs at least one jet of each sign (sign = +1 and -1)");
  t.finish();
  return r;
}

CmgSpec readCmg(TableReader& t, NameLines& names) {
  CmgSpec r;
  readAttitudeController(t, names, r);
  r.gridAt = t.at("grid");
  r.grid = t.optionalInteger("grid");
  control::SimplifiedCmgParameters& p = r.parameters;
  p.cmgLoop = t.optionalBoolean("cmg_loop").value_or(false);
  if (!p.cmgLoop)
    for (const char* k : {"natural_frequency", "damping_ratio", "initial_momentum"})
      if (t.has(k)) t.fail(k, "a constant of the CMG's own loop: give cmg_loop = true");
  p.naturalFrequency = positive(t, "natural_frequency", p.naturalFrequency);
  p.dampingRatio = positive(t, "damping_ratio", p.dampingRatio);
  p.initialMomentum = t.optionalVector3("initial_momentum").value_or(Eigen::Vector3d::Zero());
  bool seen[3] = {false, false, false};
  for (TableReader& c : channelTables(t)) {
    control::CmgChannel ch;
    ch.axis = channelAxis(c, seen);
    ch.gain = required(c, "gain");
    ch.leadTime = positive(c, "lead_time", 0.0, true);
    ch.lagTime = required(c, "lag_time");
    ch.torqueLimit = positive(c, "torque_limit", std::numeric_limits<double>::infinity());
    ch.inertia = positive(c, "inertia", 0.0); // 0: the structure's, from the set-up
    r.channelAt.push_back(c.at());
    c.finish();
    p.channels.push_back(ch);
  }
  t.finish();
  return r;
}

SunTrackerSpec readSunTracker(TableReader& t, NameLines& names, const Scenario& s) {
  SunTrackerSpec r;
  r.at = t.at();
  r.name = controlName(t, names);
  if (!s.orbit)
    throw ScenarioError(r.at, t.path(),
                        "a sun tracker needs an [orbit] (the Sun from the station)");
  r.appendage = hingedAppendage(t, "appendage", s, 2, "a sun tracker turns two").name;
  const auto n = t.optionalVector3("array_normal");
  if (!n) t.fail("array_normal", "missing (the cells' normal [x, y, z], appendage axes)");
  if (!(n->norm() > 1e-12)) t.fail("array_normal", "zero-length normal");
  r.arrayNormal = n->normalized();
  r.startPointed = t.optionalBoolean("start_pointed").value_or(false);
  t.finish();
  return r;
}

/// The keys of one drive type, refused with the other.
constexpr const char* kContinuousKeys[] = {"A", "K_B", "T_F",          "T_M",
                                           "G", "K_G", "torque_limit", "sample_period"};
constexpr const char* kOnOffKeys[] = {"K_M", "K_F", "theta_eps", "theta_eps_deg", "T_L"};

ArrayDriveSpec readArrayDrive(TableReader& t, NameLines& names, const Scenario& s) {
  ArrayDriveSpec r;
  r.at = t.at();
  r.name = controlName(t, names);
  const AppendageSpec& a = hingedAppendage(t, "appendage", s, 1, "a drive turns a hinge axis");
  r.appendage = a.name;
  const std::int64_t axis = t.optionalInteger("axis").value_or(1);
  if (axis < 1 || axis > static_cast<std::int64_t>(a.hingeAxes.size()))
    t.fail("axis", "hinge axis " + std::to_string(axis) + ": appendage " + a.name + " has " +
                       std::to_string(a.hingeAxes.size()) + " (1-based)");
  r.axis = static_cast<Eigen::Index>(axis - 1);

  const int commands = t.has("command") + t.has("command_deg") + t.has("sun_tracker");
  if (commands != 1)
    throw ScenarioError(r.at, t.path(),
                        "give one command: command (an angle history, rad), command_deg (a "
                        "constant) or sun_tracker");
  if (auto spec = t.optionalString("command")) {
    checkHistory(t, "command", *spec, s.file.parent_path(), t.at("command"));
    r.command = *spec;
  }
  if (auto deg = t.optionalNumber("command_deg")) r.commandAngle = *deg * kDeg;
  if (auto tracker = t.optionalString("sun_tracker")) {
    const auto it = std::find_if(s.control.sunTrackers.begin(), s.control.sunTrackers.end(),
                                 [&](const SunTrackerSpec& k) { return k.name == *tracker; });
    if (it == s.control.sunTrackers.end())
      t.fail("sun_tracker", "no [[control.sun_tracker]] named '" + *tracker + "'");
    if (it->appendage != a.name)
      t.fail("sun_tracker", "sun tracker " + *tracker + " points appendage " + it->appendage +
                                ", this drive turns " + a.name);
    r.sunTracker = *tracker;
    const std::int64_t k = t.optionalInteger("tracker_axis").value_or(1);
    if (k != 1 && k != 2)
      t.fail("tracker_axis", "expected 1 or 2 (the tracker's first or second angle)");
    r.trackerAxis = static_cast<int>(k - 1);
  } else if (t.has("tracker_axis")) {
    t.fail("tracker_axis", "the axis of a sun_tracker command");
  }

  const std::string type = t.string("type");
  if (type != "continuous" && type != "on_off")
    t.fail("type", "'" + type + "': expected \"continuous\" or \"on_off\"");
  r.onOff = type == "on_off";
  for (const char* k : r.onOff ? std::span<const char* const>(kContinuousKeys)
                               : std::span<const char* const>(kOnOffKeys))
    if (t.has(k))
      t.fail(k, std::string(k) == "sample_period"
                    ? "an on-off drive is continuous (its friction is physics, not a sampled "
                      "controller)"
                    : "a constant of type = \"" + std::string(r.onOff ? "continuous" : "on_off") +
                          "\" drives");
  if (r.onOff) {
    control::OnOffDriveParameters& p = r.onOffParameters;
    p.K_M = required(t, "K_M");
    p.K_F = required(t, "K_F", true);
    std::string key;
    const auto eps = optionalAngle(t, "theta_eps", key);
    if (!eps) t.fail("theta_eps_deg", "missing (theta_eps_deg, or theta_eps in rad)");
    if (!(*eps > 0)) t.fail(key, "must be > 0");
    p.thetaEps = *eps;
    p.T_L = positive(t, "T_L", 0.0, true);
  } else {
    control::ContinuousDriveParameters& p = r.continuous;
    p.A = required(t, "A");
    p.K_B = required(t, "K_B", true);
    p.T_F = required(t, "T_F");
    p.T_M = required(t, "T_M");
    p.G = required(t, "G");
    p.K_G = required(t, "K_G");
    p.torqueLimit = positive(t, "torque_limit", p.torqueLimit);
    r.samplePeriod = positive(t, "sample_period", 0.0, true);
  }
  t.finish();
  return r;
}

} // namespace

void readControlSections(TableReader& top, Scenario& s) {
  if (auto t = top.optionalTable("orbit")) s.orbit = readOrbit(*t, s);
  if (auto t = top.optionalTable("attitude_reference"))
    s.attitudeReference = readAttitudeReference(*t, s);
  if (auto c = top.optionalTable("control")) {
    ControlSpec& k = s.control;
    k.at = c->at();
    NameLines names;
    for (TableReader& t : tables(*c, "reaction_jets"))
      k.reactionJets.push_back(readReactionJets(t, names));
    for (TableReader& t : tables(*c, "cmg")) k.cmgs.push_back(readCmg(t, names));
    for (TableReader& t : tables(*c, "sun_tracker"))
      k.sunTrackers.push_back(readSunTracker(t, names, s));
    for (TableReader& t : tables(*c, "array_drive"))
      k.arrayDrives.push_back(readArrayDrive(t, names, s));
    c->finish();
  }
  if (s.spin.present && s.hasControl()) {
    const bool orbit = s.orbit.has_value(), reference = s.attitudeReference.has_value();
    throw ScenarioError(orbit       ? s.orbit->at
                        : reference ? s.attitudeReference->at
                                    : s.control.at,
                        orbit       ? "orbit"
                        : reference ? "attitude_reference"
                                    : "control",
                        "a spinning station ([spin], line " + std::to_string(s.spin.at.line) +
                            ") damps its wobble with [spin.wobble_damper]; [orbit], "
                            "[attitude_reference] and [control] are the zero-G station's");
  }
}

} // namespace flexdyn::solve::detail
