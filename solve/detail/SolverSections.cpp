#include "solve/detail/SolverSections.hpp"

#include "solve/ForceHistory.hpp"
#include "solve/Simulation.hpp"

#include <cmath>
#include <set>

namespace flexdyn::solve::detail {

namespace {

std::vector<std::int64_t> integers(TableReader& t, std::string_view k) {
  const toml::node* n = t.find(k);
  if (!n) return {};
  const auto* a = n->as_array();
  if (!a) t.fail(k, "expected a list of grid ids");
  std::vector<std::int64_t> out;
  for (std::size_t i = 0; i < a->size(); ++i)
    out.push_back(asInteger(*a->get(i), t.key(k) + "[" + std::to_string(i + 1) + "]", t.file()));
  return out;
}

std::vector<double> damping(TableReader& t, SourcePosition& at) {
  at = t.at("damping");
  std::vector<double> g = numbers(t, "damping", true);
  for (double v : g)
    if (v < 0) t.fail("damping", "structural damping g must be >= 0");
  return g;
}

} // namespace

void checkHistory(TableReader& t, std::string_view k, const std::string& spec,
                  const std::filesystem::path& base, const SourcePosition& at) {
  try {
    (void)ForceHistory::parse(spec, base);
  } catch (const ForceHistoryError& e) {
    throw ScenarioError(at, t.key(k), e.what());
  }
}

void readGridOrPoint(TableReader& t, std::optional<std::int64_t>& grid,
                     std::optional<Eigen::Vector3d>& point, SourcePosition& at,
                     const std::string& missing) {
  const bool g = t.has("grid"), p = t.has("point");
  if (g && p) t.fail("point", "give grid or point, not both");
  if (!g && !p) throw ScenarioError(t.at(), t.path(), missing);
  at = t.at(g ? "grid" : "point");
  grid = t.optionalInteger("grid");
  point = t.optionalVector3("point");
}

void readStationSolverKeys(TableReader& t, StationSpec& s) {
  s.damping = damping(t, s.dampingAt);
}

void readAppendageSolverKeys(TableReader& t, AppendageSpec& a) {
  a.solver.damping = damping(t, a.solver.dampingAt);
  if (const toml::node* n = t.find("hinge_torque")) {
    a.solver.hingeTorqueAt = positionOf(n->source(), t.file());
    const auto* arr = n->as_array();
    if (!arr) t.fail("hinge_torque", "expected a list of force histories, one per hinge axis");
    if (arr->size() > a.hingeAxes.size())
      t.fail("hinge_torque", std::to_string(arr->size()) + " torque histories for " +
                                 std::to_string(a.hingeAxes.size()) + " hinge axes");
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const std::string key = t.key("hinge_torque") + "[" + std::to_string(i + 1) + "]";
      const std::string spec = asString(*arr->get(i), key, t.file());
      try {
        (void)ForceHistory::parse(spec, std::filesystem::path(t.file()).parent_path());
      } catch (const ForceHistoryError& e) {
        throw ScenarioError(positionOf(arr->get(i)->source(), t.file()), key, e.what());
      }
      a.solver.hingeTorque.push_back(spec);
    }
  }
  std::set<std::string> names;
  for (TableReader& c : tables(t, "cut")) {
    CutSpec cut;
    cut.at = c.at();
    cut.name = c.string("name");
    if (cut.name.empty()) c.fail("name", "empty name");
    if (!names.insert(cut.name).second) c.fail("name", "duplicate cut name '" + cut.name + "'");
    cut.gridAt = c.at("grid");
    const auto g = c.optionalInteger("grid");
    if (!g) c.fail("grid", "missing (the grid at the cut)");
    cut.grid = *g;
    cut.outboardAt = c.at("outboard");
    cut.outboard = integers(c, "outboard");
    if (cut.outboard.empty())
      c.fail("outboard", "missing or empty (the grids outboard of the cut)");
    c.finish();
    a.solver.cuts.push_back(std::move(cut));
  }
}

void readSolverSections(TableReader& top, Scenario& s) {
  const std::filesystem::path base = s.file.parent_path();
  if (auto t = top.optionalTable("spin")) {
    SpinSpec& p = s.spin;
    p.present = true;
    p.at = t->at();
    p.rateAt = t->at("rate");
    p.rate = t->number("rate");
    if (!(p.rate > 0) || !std::isfinite(p.rate))
      t->fail("rate", "must be > 0 (rad per time unit; a station that does not spin is the "
                      "zero-G case: leave out [spin])");
    p.axisAt = t->at("axis");
    const auto axis = t->optionalVector3("axis");
    if (!axis) t->fail("axis", "missing (the spin axis [x, y, z] in station axes)");
    if (!(axis->norm() > 1e-12)) t->fail("axis", "zero-length axis");
    p.axis = axis->normalized();
    p.initialRatePerturbation =
        t->optionalVector3("initial_rate_perturbation").value_or(Eigen::Vector3d::Zero());
    if (auto d = t->optionalTable("wobble_damper")) {
      WobbleDamperSpec w;
      w.at = d->at();
      w.momentum = d->number("momentum");
      if (!(w.momentum > 0) || !std::isfinite(w.momentum))
        d->fail("momentum", "must be > 0 (the wheel's angular momentum, mass*length^2/time)");
      w.gimbalInertia = d->number("gimbal_inertia");
      if (!(w.gimbalInertia > 0) || !std::isfinite(w.gimbalInertia))
        d->fail("gimbal_inertia", "must be > 0 (about the gimbal axis, mass*length^2)");
      w.spring = d->optionalNumber("spring").value_or(0.0);
      if (!(w.spring >= 0) || !std::isfinite(w.spring)) d->fail("spring", "must be >= 0");
      w.damping = d->optionalNumber("damping").value_or(0.0);
      if (!(w.damping >= 0) || !std::isfinite(w.damping)) d->fail("damping", "must be >= 0");
      const auto dir = d->optionalVector3("momentum_direction");
      if (!dir)
        d->fail("momentum_direction", "missing (the wheel momentum at gimbal angle 0, "
                                      "[x, y, z] in station axes, normal to the spin axis)");
      const Eigen::Vector3d normal = *dir - dir->dot(p.axis) * p.axis;
      if (!(normal.norm() > 1e-6 * dir->norm()))
        d->fail("momentum_direction", "lies on the spin axis: the wheel momentum must have a "
                                      "component normal to it");
      w.momentumDirection = *dir;
      w.initialAngle = d->optionalNumber("initial_angle_deg").value_or(0.0) * M_PI / 180.0;
      if (!std::isfinite(w.initialAngle)) d->fail("initial_angle_deg", "must be finite");
      d->finish();
      p.wobbleDamper = w;
    }
    t->finish();
  }
  if (auto t = top.optionalTable("simulation")) {
    SimulationSpec& m = s.simulation;
    m.present = true;
    m.at = t->at();
    m.durationAt = t->at("duration");
    m.duration = t->number("duration");
    if (!(m.duration > 0)) t->fail("duration", "must be > 0");
    m.outputInterval = positive(*t, "output_interval", 0.0);
    if (m.outputInterval > m.duration) t->fail("output_interval", "longer than the duration");
    if (m.outputInterval > 0 && m.duration / m.outputInterval > kMaxOutputs)
      t->fail("output_interval", "more than 10^7 outputs over the duration: lengthen it");
    m.integratorAt = t->at("integrator");
    if (auto i = t->optionalString("integrator")) {
      if (!integratorFromString(*i))
        t->fail("integrator", "'" + *i +
                                  "': expected \"adams\", \"bdf\", \"newmark\" or "
                                  "\"generalized-alpha\"");
      m.integrator = *i;
      if (s.spin.present && fixedStep(*integratorFromString(*i)))
        t->fail("integrator", "\"" + *i +
                                  "\" is a second-order method for the zero-G system; a spinning "
                                  "station ([spin], line " +
                                  std::to_string(s.spin.at.line) +
                                  ") is first order: \"adams\" or \"bdf\"");
    }
    if (s.spin.present)
      for (const char* k :
           {"mass_update_steps", "include_motion_dependent_terms", "include_spin_stiffening"})
        if (t->has(k))
          t->fail(k, std::string("a zero-G solver key: the spinning station ([spin]) has a "
                                 "constant mass matrix and its complex modes carry the spin's "
                                 "Coriolis, softening and stiffening"));
    m.rtol = positive(*t, "rtol", m.rtol);
    m.atol = positive(*t, "atol", m.atol);
    m.maxStep = positive(*t, "max_step", 0.0, true);
    m.step = positive(*t, "step", 0.0);
    if (fixedStep(*integratorFromString(m.integrator))) {
      if (!t->has("step"))
        t->fail("integrator", "\"" + m.integrator + "\" needs step (the fixed time step)");
      if (t->has("max_step")) t->fail("max_step", "CVODE's limit: Newmark takes step");
      if (m.step > m.duration) t->fail("step", "longer than the duration");
      if (m.duration / m.step > kMaxSteps)
        t->fail("step", "more than 10^12 steps over the duration: lengthen it");
    } else if (t->has("step")) {
      t->fail("step", "the fixed step of integrator = \"newmark\" or \"generalized-alpha\" "
                      "(CVODE chooses its own: max_step)");
    }
    if (t->has("rho_infinity")) {
      if (m.integrator != "generalized-alpha")
        t->fail("rho_infinity", "the numerical damping of integrator = \"generalized-alpha\"");
      m.rhoInfinity = t->number("rho_infinity");
      if (!(m.rhoInfinity >= 0.0 && m.rhoInfinity <= 1.0))
        t->fail("rho_infinity", "must be in [0, 1] (1: no numerical damping, 0: the most)");
    }
    if (auto k = t->optionalInteger("mass_update_steps")) {
      if (*k < 0) t->fail("mass_update_steps", "must be >= 0 (0: every evaluation)");
      m.massUpdateSteps = *k;
    }
    m.motionDependentTerms = t->optionalBoolean("include_motion_dependent_terms").value_or(false);
    if (const auto stiffening = t->optionalBoolean("include_spin_stiffening")) {
      m.spinStiffening = *stiffening;
      m.spinStiffeningAt = t->at("include_spin_stiffening");
      if (m.spinStiffening && !m.motionDependentTerms)
        t->fail("include_spin_stiffening",
                "needs include_motion_dependent_terms = true (the stiffening acts with the "
                "centrifugal and Coriolis terms)");
    }
    m.summaryInterval = positive(*t, "summary_interval", 0.0, true);
    t->finish();
  }

  for (TableReader& t : tables(top, "force")) {
    ForceSpec f;
    f.at = t.at();
    readGridOrPoint(t, f.grid, f.point, f.gridAt,
                    "grid (a station grid) or point (rigid station) is required");
    if (auto axes = t.optionalString("axes")) {
      if (*axes != "station" && *axes != "inertial")
        t.fail("axes", "'" + *axes + "': expected \"station\" or \"inertial\"");
      f.inertialAxes = *axes == "inertial";
    }
    const auto F = t.optionalVector3("force"), T = t.optionalVector3("torque");
    if (!F && !T)
      throw ScenarioError(f.at, t.path(), "force and/or torque ([x, y, z]) is required");
    f.force = F.value_or(Eigen::Vector3d::Zero());
    f.torque = T.value_or(Eigen::Vector3d::Zero());
    if (auto h = t.optionalString("history")) f.history = *h;
    f.historyAt = t.at("history");
    checkHistory(t, "history", f.history, base, f.historyAt);
    t.finish();
    s.forces.push_back(std::move(f));
  }

  if (auto t = top.optionalTable("initial")) {
    InitialSpec& i = s.initial;
    i.at = t->at();
    i.position = t->optionalVector3("position").value_or(Eigen::Vector3d::Zero());
    i.velocity = t->optionalVector3("velocity").value_or(Eigen::Vector3d::Zero());
    i.rate = t->optionalVector3("rate").value_or(Eigen::Vector3d::Zero());
    if (const auto q = optionalUnitQuaternion(*t, "attitude")) i.attitude = *q;
    i.stationModesAt = t->at("station_modes");
    i.stationModes = numbers(*t, "station_modes");
    i.stationModeRatesAt = t->at("station_mode_rates");
    i.stationModeRates = numbers(*t, "station_mode_rates");
    for (const AppendageSpec& a : s.appendages) {
      auto sub = t->optionalTable(a.name);
      if (!sub) continue;
      AppendageInitialSpec ai;
      ai.at = sub->at();
      ai.hingeAngles = numbers(*sub, "hinge_angles");
      ai.hingeRates = numbers(*sub, "hinge_rates");
      if (sub->has("hinge_angles_deg")) {
        if (!ai.hingeAngles.empty())
          sub->fail("hinge_angles_deg", "give hinge_angles or hinge_angles_deg");
        for (double d : numbers(*sub, "hinge_angles_deg"))
          ai.hingeAngles.push_back(d * M_PI / 180.0);
      }
      if (ai.hingeAngles.size() > a.hingeAxes.size())
        sub->fail(sub->has("hinge_angles") ? "hinge_angles" : "hinge_angles_deg",
                  "more angles than the appendage's " + std::to_string(a.hingeAxes.size()) +
                      " hinge axes");
      if (ai.hingeRates.size() > a.hingeAxes.size())
        sub->fail("hinge_rates", "more rates than the appendage's " +
                                     std::to_string(a.hingeAxes.size()) + " hinge axes");
      ai.modes = numbers(*sub, "modes");
      ai.modeRates = numbers(*sub, "mode_rates");
      sub->finish();
      i.appendages.emplace_back(a.name, std::move(ai));
    }
    t->finish();
  }

  std::set<std::string> names;
  for (TableReader& t : tables(top, "internal_loads")) {
    InternalLoadsSpec l;
    l.at = t.at();
    l.name = t.string("name");
    if (l.name.empty()) t.fail("name", "empty name");
    if (!names.insert(l.name).second) t.fail("name", "duplicate name '" + l.name + "'");
    static const char* keys[5] = {"la", "lb", "lc", "ld", "le"};
    bool any = false;
    for (int k = 0; k < 5; ++k) {
      l.fileAt[static_cast<std::size_t>(k)] = t.at(keys[k]);
      if (auto p = t.optionalString(keys[k])) {
        const std::filesystem::path f(*p);
        l.files[static_cast<std::size_t>(k)] = f.is_absolute() ? f : base / f;
        any = true;
      }
    }
    if (!any)
      throw ScenarioError(l.at, t.path(), "give at least one of la, lb, lc, ld, le (CSV files)");
    t.finish();
    s.internalLoads.push_back(std::move(l));
  }
}

} // namespace flexdyn::solve::detail
