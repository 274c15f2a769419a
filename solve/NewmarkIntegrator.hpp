#pragma once
// Fixed-step Newmark for the coupled system (docs/theory.md, "Fixed-step Newmark"): by default
// beta = 1/4, gamma = 1/2 (average acceleration), the trapezoidal rule on the first-order form,
//   u_n+1 = u_n + h/2 (a_n + a_n+1),  a = M(q)^-1 r(t, q, u)  (CoupledSystem::derivatives),
//   q_n+1 = q_n + h/2 (u_n + u_n+1),  attitude q_n+1 = q_n (x) exp(h w / 2), w the mean body rate,
// the report's "specified integration time interval" and the direct transient's scheme
// (solve/DirectTransient.hpp) on the same equations: second order, unconditionally stable, no
// numerical damping (a linear undamped system keeps its energy exactly). A mode the step does not
// resolve (h omega > 1) stays bounded with its period lengthened, its quasi-static response right.
//
// With rho_infinity < 1, the generalized-alpha method (Chung and Hulbert 1993, in the form of
// Arnold and Bruls 2007 for a configuration-dependent M): the equations hold at t_n+1 exactly,
// M(q_n+1) u'_n+1 = r(t_n+1, q_n+1, u_n+1), and an acceleration-like a filters u',
//   (1 - am) a_n+1 + am a_n = (1 - af) u'_n+1 + af u'_n,
//   u_n+1 = u_n + h (1 - gamma) a_n + h gamma a_n+1,
//   q_n+1 = q_n + h u_n + h^2 (1/2 - beta) a_n + h^2 beta a_n+1  (the attitude by its increment),
// am = (2 rho - 1)/(rho + 1), af = rho/(rho + 1), gamma = 1/2 + af - am, beta = (gamma + 1/2)^2/4:
// second order, unconditionally stable, modes with h omega >> 1 damped by rho_infinity per step
// and resolved ones by O((h omega)^3) per cycle. rho_infinity = 1 is the trapezoidal rule above.
//
// Each step solves G(u) = u - c - kappa u'(q(u), u) = 0 (kappa = h gamma (1 - af)/(1 - am), c from
// step n; trapezoidal: u - u_n - h/2 (u'_n + u')) by modified Newton with
//   dG/du ~ M^-1 S,  S = M + kappa D + kappa h beta/gamma K   (K, D: the modal stiffness and
// damping; trapezoidal: M + h/2 D + h^2/4 K), i.e. du = -P G with P = S^-1 M, formed at one
// configuration and kept while the iteration converges fast (renewed when it slows, or when h
// changes), from the step of the linearised equations as predictor. The iteration stops when the
// weighted RMS of du (weights 1 / (rtol |u| + atol)) is at most 1; u + du is accepted with the u'
// just evaluated. Steps of the applied forces (ForceHistory::jumps) should fall on step ends
// (stepTo's jump). No heap allocation per step.
//
// With a control loop (solve/ControlLoop.hpp) the controllers' states x follow the trapezoidal
// rule, x_n+1 = x_n + h/2 (x'_n + x'_n+1), also under generalized-alpha (second order and
// A-stable; the blocks' dynamics are first order, with nothing to damp), solved in the same
// iteration. The loop couples the two: the actuators' generalized forces Q(x) enter u', the
// sensors read q and u. The Newton matrix keeps both couplings, by the Schur complement on the
// small x block: with J = dx'/dx, B = dQ/dx, F = dx'/du + (h beta/gamma) dx'/dq
// (ControlLoop::jacobians, at the matrix's configuration), W = S^-1 B and
// Z = I - h/2 J - (h/2) kappa F W, the correction from du0 = -P G_u is
//   dx = Z^-1 (-G_x + h/2 F du0),   du = du0 + kappa W dx,
// which is exact Newton for the linear parts (a drive's loop through a hinge of small residual
// inertia converges as the structure alone does). Switching events are the caller's: mark() and
// rewind() let it retry a step of another length, and start() begins the new mode.

#include "solve/ControlLoop.hpp"
#include "solve/CoupledSystem.hpp"

#include <Eigen/Dense>
#include <optional>
#include <vector>

namespace flexdyn::solve {

enum class StepStatus { Ok, NotConverged, SingularMass, NonFinite };

struct NewmarkStatistics {
  long steps = 0, evaluations = 0, iterations = 0, matrixUpdates = 0;
};

class NewmarkIntegrator {
public:
  /// rtol, atol weight the Newton test; massUpdateSteps > 0 freezes M in the evaluations for that
  /// many steps (the report's option, as with CVODE); rhoInfinity in [0, 1] (1: trapezoidal).
  /// Throws std::invalid_argument for bad values.
  NewmarkIntegrator(CoupledSystem& system, double rtol, double atol, int massUpdateSteps = 0,
                    double rhoInfinity = 1.0);
  /// The same for the structure with its control loop (states [y_s; x]).
  NewmarkIntegrator(ControlLoop& loop, double rtol, double atol, int massUpdateSteps = 0,
                    double rhoInfinity = 1.0);
  NewmarkIntegrator(const NewmarkIntegrator&) = delete;
  NewmarkIntegrator& operator=(const NewmarkIntegrator&) = delete;

  /// Sets the state (t, y) and evaluates a there.
  EvaluationStatus start(double t, const Eigen::VectorXd& y);
  /// Advances one step to tEnd > time(). With a jump (the time, at or within round-off of tEnd, at
  /// which a force steps) the step uses the forces' values just before it and the next step
  /// starts from those just after: a step load on a step boundary is then integrated exactly
  /// instead of being averaged over the step. On failure the state is left at the last step.
  StepStatus stepTo(double tEnd, std::optional<double> jump = std::nullopt);
  /// stepTo(time() + h).
  StepStatus step(double h) { return stepTo(t_ + h); }
  /// Whole steps of at most maxStep to tEnd, the last ending exactly there (with the jump, if
  /// any). Stops at the first step that fails.
  StepStatus advance(double tEnd, double maxStep, std::optional<double> jump = std::nullopt);

  /// Everything the next steps depend on (time, state and its derivative, a_n, the Newton
  /// matrix and, with a control loop, its blocks F, W, Z^-1; the statistics; the structure's
  /// held mass factor, CoupledSystem::saveFactor), for restore() to continue bit for bit (the
  /// loop's own discrete state is ControlLoop::saveDiscrete's).
  std::vector<double> save() const;
  /// Continues from save()'s values; std::invalid_argument if they do not fit this integrator.
  /// A held mass matrix (massUpdateSteps) is refreshed at the next step.
  void restore(const std::vector<double>& saved);

  /// Remembers the present state; rewind() returns to it (no heap allocation).
  void mark();
  void rewind();

  double time() const { return t_; }
  /// Size of the last step taken or tried.
  double stepSize() const { return h_; }
  const Eigen::VectorXd& state() const { return y_; }
  const NewmarkStatistics& statistics() const { return stats_; }

private:
  /// q_n+1 = q_n + p0 + (h beta / gamma) u_n+1 (y_ holds step n, yNew_ receives q and u).
  void positions();
  /// P = S^-1 M and S^-1 K at yNew_; false if S is not positive definite.
  bool updateMatrix(double h);
  /// Weighted RMS of the correction d of v (weights 1 / (rtol |v| + atol)).
  double weightedNorm(const Eigen::Ref<const Eigen::VectorXd>& d,
                      const Eigen::Ref<const Eigen::VectorXd>& v) const;
  /// y' at (t, y): the loop's, or the structure's.
  EvaluationStatus evaluate(double t, const double* y, double* yd);
  /// du_ (holding du0 = -P G_u) and dx_ from gx_ by the coupled Newton matrix (the header).
  void coupledCorrection(double h);

  CoupledSystem& sys_;
  ControlLoop* loop_ = nullptr;
  Eigen::Index nx_ = 0;
  Eigen::MatrixXd J_, B_, F_, W_, Zi_; // controllers' Newton blocks (the header)
  double kappaMatrix_ = 0;             // kappa of the blocks
  Eigen::VectorXd gx_, dx_, tx_;       // their residual, correction, work
  double tMark_ = 0;                   // mark()
  Eigen::VectorXd yMark_, ydMark_, accMark_;
  double rtol_, atol_;
  int massUpdateSteps_;
  double alphaM_, alphaF_, gamma_, beta_;
  Eigen::Index nq_, nu_;
  double t_ = 0, h_ = 0, hMatrix_ = 0, cq_ = 0;
  bool matrixValid_ = false;
  Eigen::VectorXd k_, d_;                 // per speed
  Eigen::VectorXd y_, yd_, yNew_, ydNew_; // state and its derivative, step n and iterate
  Eigen::VectorXd u_, g_, du_;
  Eigen::VectorXd acc_, c_, p0_;   // a_n; the step's constant parts of G and of q(u)
  Eigen::MatrixXd M_, S_, P_, SK_; // SK = S^-1 K (the predictor)
  std::optional<Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>>> llt_; // factors S_ in place
  NewmarkStatistics stats_;
};

} // namespace flexdyn::solve
