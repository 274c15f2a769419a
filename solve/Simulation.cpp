#include "solve/Simulation.hpp"

#include "solve/NewmarkIntegrator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

namespace flexdyn::solve {

const char* toString(IntegratorKind k) {
  switch (k) {
  case IntegratorKind::Adams:
    return "adams";
  case IntegratorKind::BDF:
    return "bdf";
  case IntegratorKind::Newmark:
    return "newmark";
  case IntegratorKind::GeneralizedAlpha:
    return "generalized-alpha";
  }
  return "?";
}

bool fixedStep(IntegratorKind k) {
  return k == IntegratorKind::Newmark || k == IntegratorKind::GeneralizedAlpha;
}

std::optional<IntegratorKind> integratorFromString(std::string_view s) {
  for (const IntegratorKind k : {IntegratorKind::Adams, IntegratorKind::BDF,
                                 IntegratorKind::Newmark, IntegratorKind::GeneralizedAlpha})
    if (s == toString(k)) return k;
  return std::nullopt;
}

const char* toString(SimulationStatus s) {
  switch (s) {
  case SimulationStatus::Success:
    return "success";
  case SimulationStatus::IntegratorFailure:
    return "integrator failure";
  case SimulationStatus::SingularMass:
    return "singular mass matrix";
  case SimulationStatus::NonFinite:
    return "non-finite state";
  case SimulationStatus::Interrupted:
    return "interrupted";
  }
  return "?";
}

void FirstOrderSystem::restoreDiscrete(const std::vector<double>& saved) {
  if (!saved.empty())
    throw std::invalid_argument("the checkpoint holds " + std::to_string(saved.size()) +
                                " values of control systems; this run has none");
}

namespace {

/// A system with stateSize() and derivatives() as a first-order system.
template <class System> class OdeOf : public FirstOrderSystem {
public:
  explicit OdeOf(System& s) : s_(s) {}
  Eigen::Index stateSize() const override { return s_.stateSize(); }
  EvaluationStatus derivatives(double t, const double* y, double* ydot) override {
    return s_.derivatives(t, y, ydot);
  }

protected:
  System& s_;
};

/// The zero-G coupled system.
class CoupledOde final : public OdeOf<CoupledSystem> {
public:
  using OdeOf::OdeOf;
  EvaluationStatus snapshot(double t, const Eigen::VectorXd& y, Snapshot& out) override {
    return s_.snapshot(t, y, out);
  }
  void holdMass(bool hold) override { s_.freezeMass(hold); }
  std::vector<double> breakpoints() const override { return s_.forceBreakpoints(); }
};

/// The structure with its control loop.
class ControlledOde final : public FirstOrderSystem {
public:
  ControlledOde(ControlLoop& loop, double duration) : l_(loop), duration_(duration) {}
  Eigen::Index stateSize() const override { return l_.stateSize(); }
  EvaluationStatus derivatives(double t, const double* y, double* ydot) override {
    return l_.derivatives(t, y, ydot);
  }
  EvaluationStatus snapshot(double t, const Eigen::VectorXd& y, Snapshot& out) override {
    return l_.snapshot(t, y, out);
  }
  void holdMass(bool hold) override { l_.structure().freezeMass(hold); }
  std::vector<double> breakpoints() const override { return l_.breakpoints(duration_); }
  int eventCount() const override { return l_.eventCount(); }
  EvaluationStatus events(double t, const double* y, double* g) override {
    return l_.events(t, y, g);
  }
  void onEvent(double t, Eigen::VectorXd& y, const std::vector<int>& crossed) override {
    l_.onEvent(t, y, crossed);
  }
  void atBreakpoint(double t, Eigen::VectorXd& y) override { l_.atBreakpoint(t, y); }
  std::vector<double> saveDiscrete() const override { return l_.saveDiscrete(); }
  void restoreDiscrete(const std::vector<double>& saved) override { l_.restoreDiscrete(saved); }

private:
  ControlLoop& l_;
  double duration_;
};

/// The spinning station; its snapshot in Snapshot's terms.
class SpinningOde final : public OdeOf<ArtificialGravitySystem> {
public:
  using OdeOf::OdeOf;
  std::vector<double> breakpoints() const override { return s_.forceBreakpoints(); }
  EvaluationStatus snapshot(double t, const Eigen::VectorXd& y, Snapshot& out) override {
    const EvaluationStatus st = s_.snapshot(t, y, work_);
    if (st != EvaluationStatus::Ok) return st;
    out.acceleration = work_.acceleration;
    out.modalAcceleration = work_.modalAcceleration;
    out.modalDisplacement = work_.modalDisplacement;
    out.forces = work_.forces;
    out.controlTorque = work_.damperTorque;
    out.sections = work_.sections;
    out.sectionsModalDisplacement = work_.sectionsModalDisplacement;
    out.hingeTorques.assign(s_.appendageCount(), Eigen::VectorXd());
    return st;
  }

private:
  SpinningSnapshot work_;
};

struct UserData {
  FirstOrderSystem* system = nullptr;
  void* cvode = nullptr;
  int massUpdateSteps = 0;
  long lastUpdate = -1;
  EvaluationStatus last = EvaluationStatus::Ok;
  double lastTime = 0;
  double from = -HUGE_VAL, to = HUGE_VAL; // force times of the current segment (Segment)
};

int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
  auto* u = static_cast<UserData*>(data);
  if (u->massUpdateSteps > 0) { // the report's "updated at multiples of this interval"
    long nst = 0;
    if (CVodeGetNumSteps(u->cvode, &nst) != CV_SUCCESS) return -1;
    const bool refresh = u->lastUpdate < 0 || nst - u->lastUpdate >= u->massUpdateSteps;
    if (refresh) u->lastUpdate = nst;
    u->system->holdMass(!refresh);
  }
  // Each side of a breakpoint sees its own forces, also at the stop and in CVODE's trial steps.
  const double tf = std::min(std::max(static_cast<double>(t), u->from), u->to);
  const EvaluationStatus st =
      u->system->derivatives(tf, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  if (st == EvaluationStatus::Ok) return 0;
  u->last = st;
  u->lastTime = t;
  return st == EvaluationStatus::NonFinite ? 1 : -1; // 1: CVODE retries with a smaller step
}

int roots(sunrealtype t, N_Vector y, sunrealtype* g, void* data) {
  auto* u = static_cast<UserData*>(data);
  const double tf = std::min(std::max(static_cast<double>(t), u->from), u->to);
  const EvaluationStatus st = u->system->events(tf, N_VGetArrayPointer(y), g);
  if (st == EvaluationStatus::Ok) return 0;
  u->last = st;
  u->lastTime = t;
  return -1;
}

/// Owns the SUNDIALS objects of one run.
struct Cvode {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  void* mem = nullptr;
  SUNNonlinearSolver nls = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver ls = nullptr;
  ~Cvode() {
    if (ls) SUNLinSolFree(ls);
    if (A) SUNMatDestroy(A);
    if (nls) SUNNonlinSolFree(nls);
    if (mem) CVodeFree(&mem);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

/// CVODE's name of a return flag ("CV_CONV_FAILURE"); the string CVODE mallocs is freed.
std::string flagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string s = name ? name : "flag " + std::to_string(flag);
  std::free(name);
  return s;
}

void check(int flag, const char* what) {
  if (flag < 0)
    throw std::runtime_error(std::string("CVODE set-up failed in ") + what + ": " + flagName(flag));
}

/// Output recording (or streaming, SimulationOptions::output) and failure reports shared by the
/// integrators.
struct Recorder {
  FirstOrderSystem& system;
  SimulationResult& res;
  const SimulationOptions& options;
  Snapshot work; // streaming: each output's snapshot, reused

  /// Records the output at t; false (with the failure set) if it cannot be kept.
  bool record(double t, const Eigen::VectorXd& y) {
    Snapshot kept;
    Snapshot& s = options.output ? work : kept;
    const EvaluationStatus st = system.snapshot(t, y, s);
    if (st != EvaluationStatus::Ok) {
      fail(statusOf(st), t, describe(st));
      return false;
    }
    ++res.outputs;
    if (options.output) {
      const std::string why = options.output(t, y, s);
      if (!why.empty()) {
        fail(SimulationStatus::NonFinite, t, why);
        return false;
      }
    } else {
      res.time.push_back(t);
      res.states.push_back(y);
      res.snapshots.push_back(std::move(kept));
    }
    return true;
  }
  void fail(SimulationStatus s, double t, const std::string& what) {
    res.status = s;
    res.failureTime = t;
    std::ostringstream m;
    m.precision(10);
    m << (s == SimulationStatus::Interrupted ? "simulation interrupted at t = "
                                             : "simulation failed at t = ")
      << t << ": " << what;
    res.message = m.str();
  }
  static SimulationStatus statusOf(EvaluationStatus e) {
    return e == EvaluationStatus::SingularMass ? SimulationStatus::SingularMass
                                               : SimulationStatus::NonFinite;
  }
  static std::string describe(EvaluationStatus e) {
    return e == EvaluationStatus::SingularMass
               ? std::string("the system mass matrix is singular or not positive definite")
               : std::string("the accelerations are not finite");
  }
  /// Records the output at t_k; false (with the failure or the interruption set) to stop.
  bool output(double t, const Eigen::VectorXd& y) {
    for (Eigen::Index i = 0; i < y.size(); ++i)
      if (!std::isfinite(y[i])) {
        const std::string name =
            options.stateName ? options.stateName(i) : "y[" + std::to_string(i) + "]";
        fail(SimulationStatus::NonFinite, t,
             "the state is not finite: " + name +
                 " (the response diverges: check the loads, the step or the tolerances)");
        return false;
      }
    return record(t, y);
  }
  /// After everything at output k (time t): a checkpoint by `capture` (the state, and the
  /// integrator's) when one is due or the run is interrupted; false, with the interruption set,
  /// to stop.
  template <class Capture> bool after(long k, double t, Capture&& capture) {
    const bool interrupted = options.interrupt && *options.interrupt != 0;
    if (options.checkpoint &&
        (interrupted || (options.checkpointInterval > 0 && t >= nextCheckpoint))) {
      Checkpoint c = capture();
      c.time = t;
      c.output = k;
      c.events = res.events;
      c.control = system.saveDiscrete();
      options.checkpoint(c);
      nextCheckpoint = t + options.checkpointInterval * (1 - 1e-9);
    }
    if (!interrupted) return true;
    fail(SimulationStatus::Interrupted, t,
         "signal " + std::to_string(*options.interrupt) + " (results kept up to this time)");
    return false;
  }
  double nextCheckpoint = 0;
};

/// Times within round-off of each other (900 x 0.1 is not 90).
bool near(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b));
}

/// A stretch of a CVODE run between breakpoints: integrated to `end`, its forces evaluated at
/// times held in [from, to], after the breakpoint before it and before the one after it.
struct Segment {
  double end, from, to;
};

/// The segments of [0, duration] at the sorted breakpoints. Breakpoints within round-off of each
/// other are one; one within round-off of a print time is taken at that time; those at 0 or at
/// the end only choose the side of the forces.
std::vector<Segment> segmentsOf(const std::vector<double>& breakpoints,
                                const std::vector<double>& times, double duration) {
  std::vector<Segment> segments;
  double from = -HUGE_VAL, to = HUGE_VAL;
  for (std::size_t i = 0; i < breakpoints.size();) {
    const double first = breakpoints[i];
    double last = first;
    while (++i < breakpoints.size() && near(breakpoints[i], last)) last = breakpoints[i];
    double at = first;
    const auto k = std::lower_bound(times.begin(), times.end(), first);
    if (k != times.end() && near(*k, first))
      at = *k;
    else if (k != times.begin() && near(*(k - 1), first))
      at = *(k - 1);
    if (at >= times.back()) {
      to = std::nextafter(first, -HUGE_VAL);
      break;
    }
    if (at > 0 && (segments.empty() || segments.back().end != at))
      segments.push_back({at, from, std::nextafter(first, -HUGE_VAL)});
    from = last;
  }
  segments.push_back({duration, from, to});
  return segments;
}

/// CVODE from y0 over the print times, stopped and restarted (CVodeReInit: a new multistep
/// history) at every breakpoint of the system's forces, so that no step straddles one.
void runCvode(FirstOrderSystem& system, const Eigen::VectorXd& y0, const SimulationOptions& o,
              const std::vector<double>& times, Recorder& out) {
  SimulationResult& res = out.res;
  Cvode cv;
  check(SUNContext_Create(nullptr, &cv.ctx), "SUNContext_Create");
  const auto n = static_cast<sunindextype>(system.stateSize());
  cv.y = N_VNew_Serial(n, cv.ctx);
  if (!cv.y) throw std::runtime_error("CVODE: cannot allocate the state vector");
  const std::optional<Checkpoint>& from = o.resume;
  const double t0 = from ? from->time : 0.0;
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(cv.y), n) = from ? from->state : y0;
  cv.mem = CVodeCreate(o.integrator == IntegratorKind::Adams ? CV_ADAMS : CV_BDF, cv.ctx);
  if (!cv.mem) throw std::runtime_error("CVODE: CVodeCreate failed");
  UserData ud;
  ud.system = &system;
  ud.cvode = cv.mem;
  ud.massUpdateSteps = o.massUpdateSteps;
  check(CVodeInit(cv.mem, rhs, t0, cv.y), "CVodeInit");
  check(CVodeSetUserData(cv.mem, &ud), "CVodeSetUserData");
  check(CVodeSStolerances(cv.mem, o.rtol, o.atol), "CVodeSStolerances");
  if (o.integrator == IntegratorKind::Adams) {
    cv.nls = SUNNonlinSol_FixedPoint(cv.y, 0, cv.ctx); // functional iteration, non-stiff
    check(CVodeSetNonlinearSolver(cv.mem, cv.nls), "CVodeSetNonlinearSolver");
  } else {
    cv.A = SUNDenseMatrix(n, n, cv.ctx);
    cv.ls = SUNLinSol_Dense(cv.y, cv.A, cv.ctx); // Newton, difference-quotient Jacobian
    check(CVodeSetLinearSolver(cv.mem, cv.ls, cv.A), "CVodeSetLinearSolver");
  }
  const std::vector<Segment> segments = segmentsOf(system.breakpoints(), times, o.duration);
  std::size_t p = 0; // the segment after t0 (a restart at t0 was made before the checkpoint)
  while (from && p + 1 < segments.size() && segments[p].end <= t0) ++p;
  ud.from = segments[p].from;
  ud.to = segments[p].to;
  check(CVodeSetMaxNumSteps(cv.mem, 100000000L), "CVodeSetMaxNumSteps");
  check(CVodeSetStopTime(cv.mem, segments[p].end), "CVodeSetStopTime");
  if (o.maxStep > 0) check(CVodeSetMaxStep(cv.mem, o.maxStep), "CVodeSetMaxStep");
  const int ne = system.eventCount();
  std::vector<int> found(static_cast<std::size_t>(ne));
  if (ne > 0) {
    check(CVodeRootInit(cv.mem, ne, roots), "CVodeRootInit");
    check(CVodeSetNoInactiveRootWarn(cv.mem), "CVodeSetNoInactiveRootWarn");
  }
  // A step near round-off of t is a diverging or ill-scaled problem, not one to crawl through.
  check(CVodeSetMinStep(cv.mem, 1e-14 * o.duration), "CVodeSetMinStep");
  check(CVodeSetErrFile(cv.mem, nullptr), "CVodeSetErrFile"); // the failure is reported below

  // CVodeReInit zeroes the counters: they are summed over the segments.
  const auto count = [&] {
    long c = 0;
    check(CVodeGetNumSteps(cv.mem, &c), "CVodeGetNumSteps");
    res.steps += c;
    check(CVodeGetNumRhsEvals(cv.mem, &c), "CVodeGetNumRhsEvals");
    res.rhsEvaluations += c;
    check(CVodeGetNumErrTestFails(cv.mem, &c), "CVodeGetNumErrTestFails");
    res.failedSteps += c;
  };
  // The next segment from the state at t, its start.
  const auto restart = [&](sunrealtype t) {
    count();
    ++p;
    Eigen::VectorXd yb = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(cv.y), n);
    system.atBreakpoint(t, yb); // a discrete controller's sample
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(cv.y), n) = yb;
    check(CVodeReInit(cv.mem, t, cv.y), "CVodeReInit");
    check(CVodeSetStopTime(cv.mem, segments[p].end), "CVodeSetStopTime");
    ud.from = segments[p].from;
    ud.to = segments[p].to;
    ud.lastUpdate = -1;
    ++res.restarts;
  };
  sunrealtype t = 0;
  // At a located event: the system's new mode (and state), a new multistep history from there.
  const auto event = [&] {
    check(CVodeGetRootInfo(cv.mem, found.data()), "CVodeGetRootInfo");
    for (int i = 0; i < ne; ++i)
      if (found[static_cast<std::size_t>(i)] != 0)
        res.events.push_back({t, i, found[static_cast<std::size_t>(i)]});
    Eigen::VectorXd ye = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(cv.y), n);
    system.onEvent(t, ye, found);
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(cv.y), n) = ye;
    count();
    check(CVodeReInit(cv.mem, t, cv.y), "CVodeReInit");
    check(CVodeSetStopTime(cv.mem, segments[p].end), "CVodeSetStopTime");
    ud.lastUpdate = -1;
  };
  // To tout (a print time by dense output, or the segment's end), through the events on the
  // way; false, with the failure recorded, if CVODE fails.
  const auto advance = [&](double tout) {
    int flag = CVode(cv.mem, tout, cv.y, &t, CV_NORMAL);
    while (flag == CV_ROOT_RETURN) {
      event();
      flag = t < tout ? CVode(cv.mem, tout, cv.y, &t, CV_NORMAL) : CV_SUCCESS;
    }
    if (flag >= 0) return true;
    sunrealtype tcur = t;
    if (CVodeGetCurrentTime(cv.mem, &tcur) != CV_SUCCESS) tcur = t;
    if (ud.last != EvaluationStatus::Ok && flag == CV_RHSFUNC_FAIL)
      out.fail(Recorder::statusOf(ud.last), ud.lastTime, Recorder::describe(ud.last));
    else
      out.fail(SimulationStatus::IntegratorFailure, tcur,
               "CVODE " + flagName(flag) +
                   (ud.last != EvaluationStatus::Ok
                        ? " (last evaluation: " + Recorder::describe(ud.last) + ")"
                        : std::string()) +
                   (flag == CV_ERR_FAILURE || flag == CV_CONV_FAILURE
                        ? " (repeated failures, or the smallest step allowed, 1e-14 of the "
                          "duration): the response diverges, or a load or property is far out "
                          "of scale"
                        : std::string()));
    return false;
  };
  // The state and CVODE's counters so far, for a checkpoint.
  const auto capture = [&] {
    Checkpoint c;
    c.state = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(cv.y), n);
    long steps = 0, evaluations = 0, failed = 0;
    check(CVodeGetNumSteps(cv.mem, &steps), "CVodeGetNumSteps");
    check(CVodeGetNumRhsEvals(cv.mem, &evaluations), "CVodeGetNumRhsEvals");
    check(CVodeGetNumErrTestFails(cv.mem, &failed), "CVodeGetNumErrTestFails");
    c.steps = res.steps + steps;
    c.rhsEvaluations = res.rhsEvaluations + evaluations;
    c.failedSteps = res.failedSteps + failed;
    c.restarts = res.restarts;
    return c;
  };
  Eigen::VectorXd y(n);
  for (std::size_t k = from ? static_cast<std::size_t>(from->output) + 1 : 1; k < times.size();
       ++k) {
    bool ok = true;
    while (ok && p + 1 < segments.size() && segments[p].end < times[k])
      if ((ok = advance(segments[p].end))) restart(t);
    if (!ok || !advance(times[k])) break;
    y = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(cv.y), n);
    if (!out.output(times[k], y)) break;
    if (o.progress) o.progress(times[k], times[k] / o.duration);
    if (p + 1 < segments.size() && segments[p].end == times[k]) restart(t);
    if (!out.after(static_cast<long>(k), times[k], capture)) break;
  }
  count();
}

/// Fixed steps of at most `step` to tEnd (the last with the jump, if any), each checked for a
/// switching event of `loop`. A step across one is retried to end on it (regula falsi with the
/// Illinois rule on the earliest crossing function, to 1e-10 of the time), the mode changed
/// there and the integration restarted.
StepStatus advanceWithEvents(NewmarkIntegrator& nm, ControlLoop* loop, double tEnd, double step,
                             std::optional<double> jump, std::vector<SimulationEvent>& events) {
  if (!loop || loop->eventCount() == 0) return nm.advance(tEnd, step, jump);
  const auto ng = static_cast<std::size_t>(loop->eventCount());
  std::vector<double> ga(ng), gb(ng), gt(ng);
  std::vector<int> crossed(ng);
  const auto eval = [&](std::vector<double>& g) {
    return loop->events(nm.time(), nm.state().data(), g.data()) == EvaluationStatus::Ok;
  };
  // The earliest crossing's linear estimate in (a, b) from g(a), g(b); -1: none.
  const auto crossing = [&](const std::vector<double>& g0, const std::vector<double>& g1, double a,
                            double b, std::size_t& which) {
    double best = -1;
    for (std::size_t i = 0; i < ng; ++i)
      if ((g0[i] > 0 && g1[i] <= 0) || (g0[i] < 0 && g1[i] >= 0)) {
        const double tau = a + (b - a) * g0[i] / (g0[i] - g1[i]);
        if (best < 0 || tau < best) {
          best = tau;
          which = i;
        }
      }
    return best;
  };
  if (!eval(ga)) return StepStatus::NonFinite;
  while (!near(nm.time(), tEnd) && nm.time() < tEnd) {
    const double t0 = nm.time(), rest = tEnd - t0;
    const double count = std::max(1.0, std::ceil(rest / step * (1 - 1e-12)));
    const bool last = count == 1.0;
    nm.mark();
    StepStatus st = nm.stepTo(last ? tEnd : t0 + rest / count, last ? jump : std::nullopt);
    if (st != StepStatus::Ok) return st;
    if (!eval(gb)) return StepStatus::NonFinite;
    std::size_t which = 0;
    if (crossing(ga, gb, 0, nm.time() - t0, which) < 0) {
      ga.swap(gb);
      continue;
    }
    // Locate it in (a, b] of the step's length.
    double a = 0, b = nm.time() - t0;
    std::vector<double> gl = ga; // g at a
    int side = 0; // the end kept by the last trial (-1: a, +1: b), whose value is halved
    const double tol = 1e-10 * std::max(1.0, std::abs(tEnd));
    for (int it = 0; it < 100 && b - a > tol; ++it) {
      std::size_t w = which;
      crossing(gl, gb, a, b, w);
      double fa = gl[w], fb = gb[w];
      if (side == -1) fa *= 0.5; // Illinois: the retained end's value halved
      if (side == +1) fb *= 0.5;
      double tau = a + (b - a) * fa / (fa - fb);
      tau = std::min(std::max(tau, a + 0.01 * (b - a)), b - 0.01 * (b - a));
      if (b - a < 4 * tol) tau = 0.5 * (a + b);
      nm.rewind();
      if ((st = nm.stepTo(t0 + tau)) != StepStatus::Ok) return st;
      if (!eval(gt)) return StepStatus::NonFinite;
      std::size_t w2 = w;
      if (crossing(gl, gt, a, tau, w2) >= 0) { // a crossing in (a, tau]
        b = tau;
        gb = gt;
        which = w2;
        side = -1;
      } else {
        a = tau;
        gl = gt;
        side = +1;
      }
    }
    nm.rewind(); // the state just after the event
    if ((st = nm.stepTo(t0 + b)) != StepStatus::Ok) return st;
    if (!eval(gb)) return StepStatus::NonFinite;
    for (std::size_t i = 0; i < ng; ++i) {
      crossed[i] = (gl[i] > 0 && gb[i] <= 0) ? -1 : (gl[i] < 0 && gb[i] >= 0) ? 1 : 0;
      if (crossed[i] != 0) events.push_back({nm.time(), static_cast<int>(i), crossed[i]});
    }
    Eigen::VectorXd y = nm.state();
    loop->onEvent(nm.time(), y, crossed);
    const EvaluationStatus es = nm.start(nm.time(), y);
    if (es != EvaluationStatus::Ok)
      return es == EvaluationStatus::SingularMass ? StepStatus::SingularMass
                                                  : StepStatus::NonFinite;
    if (!eval(ga)) return StepStatus::NonFinite;
  }
  return StepStatus::Ok;
}

void runNewmark(CoupledSystem& system, ControlLoop* loop, const Eigen::VectorXd& y0,
                const SimulationOptions& o, const std::vector<double>& times, Recorder& out) {
  const double rho = o.integrator == IntegratorKind::GeneralizedAlpha ? o.rhoInfinity : 1.0;
  std::optional<NewmarkIntegrator> made;
  if (loop)
    made.emplace(*loop, o.rtol, o.atol, o.massUpdateSteps, rho);
  else
    made.emplace(system, o.rtol, o.atol, o.massUpdateSteps, rho);
  NewmarkIntegrator& nm = *made;
  if (o.resume) {
    nm.restore(o.resume->integrator);
  } else if (const EvaluationStatus s0 = nm.start(0.0, y0); s0 != EvaluationStatus::Ok) {
    out.fail(Recorder::statusOf(s0), 0.0, Recorder::describe(s0));
    return;
  }
  const auto capture = [&] {
    Checkpoint c;
    c.state = nm.state();
    c.integrator = nm.save();
    c.steps = nm.statistics().steps;
    c.rhsEvaluations = nm.statistics().evaluations;
    return c;
  };
  // Each print interval is cut at the forces' jumps and the discrete controllers' sample times,
  // and every piece filled with whole steps of at most o.step, so that a step load starts on a
  // step boundary. A cut within round-off of a print time (900 x 0.1 is not 90) is taken at
  // that time.
  std::vector<double> jumps = system.forceJumps();
  const std::vector<double> samples =
      loop ? loop->controlBreakpoints(o.duration) : std::vector<double>{};
  jumps.insert(jumps.end(), samples.begin(), samples.end());
  std::sort(jumps.begin(), jumps.end());
  jumps.erase(std::unique(jumps.begin(), jumps.end()), jumps.end());
  // A discrete controller's sample time (or a drive command's breakpoint): its new outputs.
  const auto sample = [&](double t) {
    if (!std::binary_search(samples.begin(), samples.end(), t)) return EvaluationStatus::Ok;
    Eigen::VectorXd y = nm.state();
    loop->atBreakpoint(nm.time(), y);
    return nm.start(nm.time(), y);
  };
  struct Piece {
    double end;
    std::optional<double> jump; // a force steps at the end
  };
  std::vector<Piece> pieces;
  for (std::size_t k = o.resume ? static_cast<std::size_t>(o.resume->output) + 1 : 1;
       k < times.size(); ++k) {
    pieces.clear();
    std::optional<double> atPrint;
    for (double j : jumps) {
      if (near(j, times[k]))
        atPrint = j;
      else if (j > times[k - 1] && j < times[k] && !near(j, times[k - 1]))
        pieces.push_back({j, j});
    }
    pieces.push_back({times[k], atPrint});
    StepStatus st = StepStatus::Ok;
    for (const Piece& piece : pieces) {
      if ((st = advanceWithEvents(nm, loop, piece.end, o.step, piece.jump, out.res.events)) !=
          StepStatus::Ok)
        break;
      if (piece.jump && piece.end != times[k] && sample(*piece.jump) != EvaluationStatus::Ok) {
        st = StepStatus::NonFinite;
        break;
      }
    }
    if (st == StepStatus::NotConverged) {
      std::ostringstream m;
      m << "the Newmark iteration did not converge in a step of " << nm.stepSize()
        << " (shorten step)";
      out.fail(SimulationStatus::IntegratorFailure, nm.time(), m.str());
    } else if (st != StepStatus::Ok) {
      const EvaluationStatus why = st == StepStatus::SingularMass ? EvaluationStatus::SingularMass
                                                                  : EvaluationStatus::NonFinite;
      out.fail(Recorder::statusOf(why), nm.time(), Recorder::describe(why));
    }
    if (st != StepStatus::Ok) break;
    if (!out.output(times[k], nm.state())) break;
    if (atPrint && sample(*atPrint) != EvaluationStatus::Ok) {
      out.fail(SimulationStatus::NonFinite, nm.time(), "the accelerations are not finite");
      break;
    }
    if (o.progress) o.progress(times[k], times[k] / o.duration);
    if (!out.after(static_cast<long>(k), times[k], capture)) break;
  }
  const NewmarkStatistics& s = nm.statistics();
  out.res.steps = s.steps;
  out.res.rhsEvaluations = s.evaluations;
  out.res.failedSteps = 0;
}

/// The options' checks and the output times.
std::vector<double> outputTimes(const SimulationOptions& o, const Eigen::VectorXd& y0,
                                Eigen::Index stateSize) {
  if (!(o.duration > 0) || !std::isfinite(o.duration))
    throw std::invalid_argument("simulation duration must be > 0");
  if (o.outputInterval < 0 || !(o.rtol > 0) || !(o.atol > 0) || o.maxStep < 0 ||
      o.massUpdateSteps < 0)
    throw std::invalid_argument("simulation options: intervals, tolerances and steps must be "
                                "positive");
  if (fixedStep(o.integrator) && !(o.step > 0 && std::isfinite(o.step)))
    throw std::invalid_argument("the Newmark integrator needs a step > 0");
  if (fixedStep(o.integrator) && o.duration / o.step > kMaxSteps)
    throw std::invalid_argument("the fixed step gives more than 10^12 steps");
  if (o.outputInterval > 0 && o.duration / o.outputInterval > kMaxOutputs)
    throw std::invalid_argument("the output interval gives more than 10^7 outputs");
  if (o.integrator == IntegratorKind::GeneralizedAlpha &&
      !(o.rhoInfinity >= 0.0 && o.rhoInfinity <= 1.0))
    throw std::invalid_argument("generalized-alpha: rho_infinity must be in [0, 1]");
  if (y0.size() != stateSize || !y0.allFinite())
    throw std::invalid_argument("initial state: wrong size or non-finite");
  if (o.checkpointInterval < 0 || !std::isfinite(o.checkpointInterval))
    throw std::invalid_argument("the checkpoint interval must be >= 0");
  const double dt = printInterval(o);
  const auto nOut = static_cast<long>(std::floor(o.duration / dt * (1 + 1e-12)));
  std::vector<double> times;
  for (long k = 0; k <= nOut; ++k) times.push_back(static_cast<double>(k) * dt);
  if (o.duration - times.back() > 1e-9 * o.duration) times.push_back(o.duration);
  if (const std::optional<Checkpoint>& c = o.resume) {
    const auto k = static_cast<std::size_t>(c->output);
    if (c->output < 0 || k >= times.size() || !near(times[k], c->time) ||
        c->state.size() != stateSize || !c->state.allFinite())
      throw std::invalid_argument("the checkpoint (t = " + std::to_string(c->time) + ", output " +
                                  std::to_string(c->output) +
                                  ") does not fit this run's print times or state");
  }
  return times;
}

/// The output at t = 0, then the integrator `run` over `times`.
template <class Run>
SimulationResult integrate(FirstOrderSystem& system, const Eigen::VectorXd& y0,
                           const SimulationOptions& options, const std::vector<double>& times,
                           Run&& run) {
  SimulationResult res;
  if (!options.output) {
    res.time.reserve(times.size());
    res.states.reserve(times.size());
    res.snapshots.reserve(times.size());
  }
  Recorder out{system, res, options, {}};
  const auto start = std::chrono::steady_clock::now();
  if (const std::optional<Checkpoint>& c = options.resume) {
    res.steps = c->steps;
    res.rhsEvaluations = c->rhsEvaluations;
    res.failedSteps = c->failedSteps;
    res.restarts = c->restarts;
    res.events = c->events;
    system.restoreDiscrete(c->control);
  } else if (!out.output(0.0, y0)) {
    return res;
  }
  out.nextCheckpoint =
      (options.resume ? options.resume->time : 0.0) + options.checkpointInterval * (1 - 1e-9);
  run(out);
  res.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  system.holdMass(false);
  return res;
}

} // namespace

SimulationResult simulate(CoupledSystem& system, const Eigen::VectorXd& y0,
                          const SimulationOptions& o) {
  const std::vector<double> times = outputTimes(o, y0, system.stateSize());
  CoupledOde ode(system);
  return integrate(ode, y0, o, times, [&](Recorder& out) {
    if (fixedStep(o.integrator))
      runNewmark(system, nullptr, y0, o, times, out);
    else
      runCvode(ode, y0, o, times, out);
  });
}

SimulationResult simulate(FirstOrderSystem& system, const Eigen::VectorXd& y0,
                          const SimulationOptions& o) {
  if (fixedStep(o.integrator))
    throw std::invalid_argument(std::string("a first-order system (the spinning station, say) is "
                                            "integrated by CVODE (adams or bdf), not ") +
                                toString(o.integrator));
  const std::vector<double> times = outputTimes(o, y0, system.stateSize());
  return integrate(system, y0, o, times,
                   [&](Recorder& out) { runCvode(system, y0, o, times, out); });
}

SimulationResult simulate(ControlLoop& loop, const Eigen::VectorXd& y0,
                          const SimulationOptions& o) {
  const std::vector<double> times = outputTimes(o, y0, loop.stateSize());
  ControlledOde ode(loop, o.duration);
  return integrate(ode, y0, o, times, [&](Recorder& out) {
    if (fixedStep(o.integrator))
      runNewmark(loop.structure(), &loop, y0, o, times, out);
    else
      runCvode(ode, y0, o, times, out);
  });
}

SimulationResult simulate(ArtificialGravitySystem& system, const Eigen::VectorXd& y0,
                          const SimulationOptions& o) {
  SpinningOde ode(system);
  return simulate(static_cast<FirstOrderSystem&>(ode), y0, o);
}

} // namespace flexdyn::solve
