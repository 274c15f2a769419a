#include "solve/NewmarkIntegrator.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flexdyn::solve {

namespace {

constexpr int maxIterations = 25;       // modified Newton contracts slowly at large h
constexpr double newtonTolerance = 1.0; // weighted RMS of the last correction

StepStatus statusOf(EvaluationStatus e) {
  return e == EvaluationStatus::SingularMass ? StepStatus::SingularMass : StepStatus::NonFinite;
}

} // namespace

NewmarkIntegrator::NewmarkIntegrator(CoupledSystem& system, double rtol, double atol,
                                     int massUpdateSteps, double rhoInfinity)
    : sys_(system), rtol_(rtol), atol_(atol), massUpdateSteps_(massUpdateSteps), nq_(system.nq()),
      nu_(system.nu()) {
  if (!(rtol > 0) || !(atol > 0) || massUpdateSteps < 0)
    throw std::invalid_argument("Newmark: tolerances must be > 0 and mass_update_steps >= 0");
  if (!(rhoInfinity >= 0.0 && rhoInfinity <= 1.0))
    throw std::invalid_argument("Newmark: rho_infinity must be in [0, 1]");
  // Chung-Hulbert, in the form of Arnold and Bruls: second order for every rho_infinity.
  alphaM_ = (2.0 * rhoInfinity - 1.0) / (rhoInfinity + 1.0);
  alphaF_ = rhoInfinity / (rhoInfinity + 1.0);
  gamma_ = 0.5 + alphaF_ - alphaM_;
  beta_ = 0.25 * (gamma_ + 0.5) * (gamma_ + 0.5);
  k_ = system.speedStiffness();
  d_ = system.speedDamping();
  const Eigen::Index n = system.stateSize();
  y_ = yd_ = yNew_ = ydNew_ = yMark_ = ydMark_ = Eigen::VectorXd::Zero(n);
  accMark_ = Eigen::VectorXd::Zero(nu_);
  u_ = g_ = du_ = acc_ = c_ = p0_ = Eigen::VectorXd::Zero(nu_);
  M_ = P_ = SK_ = Eigen::MatrixXd::Zero(nu_, nu_);
  S_ = Eigen::MatrixXd::Identity(nu_, nu_);
  llt_.emplace(S_);
}

NewmarkIntegrator::NewmarkIntegrator(ControlLoop& loop, double rtol, double atol,
                                     int massUpdateSteps, double rhoInfinity)
    : NewmarkIntegrator(loop.structure(), rtol, atol, massUpdateSteps, rhoInfinity) {
  loop_ = &loop;
  nx_ = loop.stateSize() - loop.structureSize();
  const Eigen::Index n = loop.stateSize();
  y_ = yd_ = yNew_ = ydNew_ = yMark_ = ydMark_ = Eigen::VectorXd::Zero(n);
  J_ = Zi_ = Eigen::MatrixXd::Identity(nx_, nx_);
  B_ = W_ = Eigen::MatrixXd::Zero(nu_, nx_);
  F_ = Eigen::MatrixXd::Zero(nx_, nu_);
  gx_ = dx_ = tx_ = Eigen::VectorXd::Zero(nx_);
}

EvaluationStatus NewmarkIntegrator::evaluate(double t, const double* y, double* yd) {
  return loop_ ? loop_->derivatives(t, y, yd) : sys_.derivatives(t, y, yd);
}

void NewmarkIntegrator::mark() {
  tMark_ = t_;
  yMark_ = y_;
  ydMark_ = yd_;
  accMark_ = acc_;
}

void NewmarkIntegrator::rewind() {
  t_ = tMark_;
  y_ = yMark_;
  yd_ = ydMark_;
  acc_ = accMark_;
}

EvaluationStatus NewmarkIntegrator::start(double t, const Eigen::VectorXd& y) {
  if (y.size() != y_.size()) throw std::invalid_argument("Newmark: state size");
  sys_.freezeMass(false);
  t_ = t;
  y_ = y;
  matrixValid_ = false;
  ++stats_.evaluations;
  const EvaluationStatus st = evaluate(t, y_.data(), yd_.data());
  acc_ = yd_.segment(nq_, nu_); // a_0 = u'_0
  return st;
}

namespace {

/// Appends a vector's or a matrix's values to `out`, or reads them back from `at`.
template <class Dense> void put(std::vector<double>& out, const Dense& a) {
  out.insert(out.end(), a.data(), a.data() + a.size());
}
template <class Dense> const double* take(const double* at, Dense& a) {
  std::copy(at, at + a.size(), a.data());
  return at + a.size();
}

} // namespace

std::vector<double> NewmarkIntegrator::save() const {
  std::vector<double> s{t_,
                        h_,
                        hMatrix_,
                        matrixValid_ ? 1.0 : 0.0,
                        static_cast<double>(stats_.steps),
                        static_cast<double>(stats_.evaluations),
                        static_cast<double>(stats_.iterations),
                        static_cast<double>(stats_.matrixUpdates)};
  put(s, y_);
  put(s, yd_);
  put(s, acc_);
  put(s, P_);
  put(s, SK_);
  if (nx_ > 0) { // the controllers' Newton blocks (coupledCorrection)
    s.push_back(kappaMatrix_);
    put(s, F_);
    put(s, W_);
    put(s, Zi_);
  }
  sys_.saveFactor(s);
  return s;
}

void NewmarkIntegrator::restore(const std::vector<double>& saved) {
  const auto n = static_cast<std::size_t>(y_.size()), nu = static_cast<std::size_t>(nu_);
  const auto nx = static_cast<std::size_t>(nx_);
  // Without the structure's factor: a checkpoint written before it was kept (resumed to round-off).
  const std::size_t size = 8 + 2 * n + nu + 2 * nu * nu + (nx > 0 ? 1 + 2 * nx * nu + nx * nx : 0);
  if (saved.size() != size && saved.size() != size + sys_.factorStateSize())
    throw std::invalid_argument("Newmark: the saved state does not fit this system (" +
                                std::to_string(saved.size()) + " values)");
  t_ = saved[0];
  h_ = saved[1];
  hMatrix_ = saved[2];
  matrixValid_ = saved[3] != 0.0;
  stats_.steps = static_cast<long>(saved[4]);
  stats_.evaluations = static_cast<long>(saved[5]);
  stats_.iterations = static_cast<long>(saved[6]);
  stats_.matrixUpdates = static_cast<long>(saved[7]);
  const double* at = saved.data() + 8;
  at = take(at, y_);
  at = take(at, yd_);
  at = take(at, acc_);
  at = take(at, P_);
  at = take(at, SK_);
  if (nx_ > 0) {
    kappaMatrix_ = *at++;
    at = take(at, F_);
    at = take(at, W_);
    at = take(at, Zi_);
  }
  if (saved.size() > size) sys_.restoreFactor(at);
  sys_.freezeMass(false);
}

void NewmarkIntegrator::positions() {
  // q_n+1 = q_n + h u_n + h^2 (1/2 - beta) a_n + h^2 beta a_n+1 with a_n+1 from u (Newmark's
  // gamma relation): the increment is p0 + (h beta / gamma) u (trapezoidal: h/2 (u_n + u)).
  const double* qn = y_.data();
  const double* u1 = yNew_.data() + nq_;
  double* q = yNew_.data();
  for (int i = 0; i < 3; ++i) q[i] = qn[i] + p0_[i] + cq_ * u1[i]; // R_o' = v_o (N)
  // Attitude: rotate by the increment of the body rate's integral, q' = 1/2 q (x) (0, omega)
  // (eq. 7): q_n+1 = q_n (x) exp(phi / 2).
  const Eigen::Vector3d phi(p0_[3] + cq_ * u1[3], p0_[4] + cq_ * u1[4], p0_[5] + cq_ * u1[5]);
  const double angle = phi.norm();
  const double s = angle > 1e-8 ? std::sin(0.5 * angle) / angle : 0.5 - angle * angle / 48.0;
  const Eigen::Quaterniond dq(std::cos(0.5 * angle), s * phi.x(), s * phi.y(), s * phi.z());
  const Eigen::Quaterniond qa = (Eigen::Quaterniond(qn[3], qn[4], qn[5], qn[6]) * dq).normalized();
  q[3] = qa.w();
  q[4] = qa.x();
  q[5] = qa.y();
  q[6] = qa.z();
  for (Eigen::Index i = 6; i < nu_; ++i) q[i + 1] = qn[i + 1] + p0_[i] + cq_ * u1[i];
}

bool NewmarkIntegrator::updateMatrix(double h) {
  sys_.massMatrix(yNew_.data(), M_);
  for (int a = 0; a < 6; ++a)
    if (sys_.rigidLocked(a)) { // the speed stays zero: an identity row
      M_.row(a).setZero();
      M_.col(a).setZero();
      M_(a, a) = 1.0;
    }
  const double kappa = h * gamma_ * (1.0 - alphaF_) / (1.0 - alphaM_); // dG/du'
  S_ = M_;
  S_.diagonal().array() += kappa * d_.array() + kappa * (h * beta_ / gamma_) * k_.array();
  llt_->compute(S_);
  ++stats_.matrixUpdates;
  if (llt_->info() != Eigen::Success) return false;
  P_ = M_;
  llt_->solveInPlace(P_);
  SK_ = k_.asDiagonal();
  llt_->solveInPlace(SK_);
  if (nx_ > 0) { // the controllers: W = S^-1 B, Z = I - h/2 J - (h/2) kappa F W
    loop_->jacobians(t_ + h, yNew_.data(), h * beta_ / gamma_, J_, B_, F_);
    W_ = B_;
    llt_->solveInPlace(W_);
    Zi_ = (Eigen::MatrixXd::Identity(nx_, nx_) - (0.5 * h) * J_ - (0.5 * h * kappa) * (F_ * W_))
              .inverse();
    kappaMatrix_ = kappa;
    if (!Zi_.allFinite()) return false;
  }
  hMatrix_ = h;
  matrixValid_ = true;
  return true;
}

void NewmarkIntegrator::coupledCorrection(double h) {
  // With du0 = -P G_u (in du_): dx = Z^-1 (-G_x + h/2 F du0), du = du0 + kappa W dx.
  tx_.noalias() = F_ * du_;
  tx_ = (0.5 * h) * tx_ - gx_;
  dx_.noalias() = Zi_ * tx_;
  du_.noalias() += kappaMatrix_ * (W_ * dx_);
}

double NewmarkIntegrator::weightedNorm(const Eigen::Ref<const Eigen::VectorXd>& d,
                                       const Eigen::Ref<const Eigen::VectorXd>& v) const {
  double s = 0;
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    const double w = d[i] / (rtol_ * std::abs(v[i]) + atol_);
    s += w * w;
  }
  return std::sqrt(s / static_cast<double>(std::max<Eigen::Index>(d.size(), 1)));
}

StepStatus NewmarkIntegrator::advance(double tEnd, double maxStep, std::optional<double> jump) {
  if (!(maxStep > 0)) throw std::invalid_argument("Newmark: step must be > 0");
  const double from = t_;
  const double count = std::ceil((tEnd - from) / maxStep * (1 - 1e-12));
  if (!(count < 1e15)) throw std::invalid_argument("Newmark: step too small for the interval");
  const auto steps = std::max(1L, static_cast<long>(count));
  const double h = (tEnd - from) / static_cast<double>(steps);
  for (long i = 1; i < steps; ++i)
    if (const StepStatus st = stepTo(from + static_cast<double>(i) * h); st != StepStatus::Ok)
      return st;
  return stepTo(tEnd, jump);
}

StepStatus NewmarkIntegrator::stepTo(double tEnd, std::optional<double> jump) {
  const double h = tEnd - t_;
  if (!(h > 0)) throw std::invalid_argument("Newmark: step must be > 0");
  h_ = h;
  // The left limit at a jump: the steps are f = F for t >= T0, so the previous double sees f(T0-).
  const double tEval = jump ? std::nextafter(std::min(*jump, tEnd), -HUGE_VAL) : tEnd;
  if (massUpdateSteps_ > 0) sys_.freezeMass(stats_.steps % massUpdateSteps_ != 0);
  const auto un = y_.segment(nq_, nu_);
  const auto vn = yd_.segment(nq_, nu_); // u'_n, and acc_ = a_n
  // G(u) = u - c - kappa u'(q(u), u) = 0 from (1 - am) a_n+1 + am a_n = (1 - af) u'_n+1 + af u'_n
  // and u_n+1 = u_n + h (1 - gamma) a_n + h gamma a_n+1 (trapezoidal: c = u_n + h/2 u'_n).
  const double w = h * gamma_ / (1.0 - alphaM_), kappa = w * (1.0 - alphaF_);
  c_ = un + (h * (1.0 - gamma_) - w * alphaM_) * acc_ + (w * alphaF_) * vn;
  cq_ = h * beta_ / gamma_;
  p0_ = (h * (1.0 - beta_ / gamma_)) * un + (h * h * (0.5 - beta_ / gamma_)) * acc_;
  bool refreshed = false;
  if (nx_ > 0) yNew_.tail(nx_) = y_.tail(nx_) + h * yd_.tail(nx_); // explicit Euler predictor
  if (!matrixValid_ || std::abs(h - hMatrix_) > 1e-9 * h) {        // h: print intervals round it
    yNew_.segment(nq_, nu_) = un + h * vn;
    positions();
    if (!updateMatrix(h)) return StepStatus::SingularMass;
    refreshed = true;
  }
  // Predictor: the step of the linearised equations (exact for the modal oscillators, however
  // large h omega), M G(u_n + du) ~ S du - M e + kappa h K (u_n + h (1/2 - beta/gamma) a_n) = 0
  // with e = h (1 - gamma) a_n - w am a_n + w u'_n (trapezoidal: e = h u'_n).
  g_ = un + (h * (0.5 - beta_ / gamma_)) * acc_;
  du_.noalias() = SK_ * g_;
  g_ = (h * (1.0 - gamma_) - w * alphaM_) * acc_ + w * vn;
  u_.noalias() = P_ * g_;
  u_ += un - (kappa * h) * du_;
  double previous = 0;
  for (int it = 0; it < maxIterations; ++it) {
    yNew_.segment(nq_, nu_) = u_;
    positions();
    ++stats_.evaluations;
    ++stats_.iterations;
    const EvaluationStatus st = evaluate(tEval, yNew_.data(), ydNew_.data());
    if (st != EvaluationStatus::Ok) return statusOf(st);
    g_ = u_ - c_ - kappa * ydNew_.segment(nq_, nu_);
    du_.noalias() = -P_ * g_;
    if (!du_.allFinite()) return StepStatus::NonFinite;
    double norm = weightedNorm(du_, u_); // +inf for tolerances below round-off: no convergence
    if (nx_ > 0) { // G_x = x - x_n - h/2 (x'_n + x'); the coupled correction (header)
      gx_ = yNew_.tail(nx_) - y_.tail(nx_) - (0.5 * h) * (yd_.tail(nx_) + ydNew_.tail(nx_));
      coupledCorrection(h);
      if (!dx_.allFinite() || !du_.allFinite()) return StepStatus::NonFinite;
      norm = std::max(weightedNorm(du_, u_), weightedNorm(dx_, yNew_.tail(nx_)));
    }
    if (norm <= newtonTolerance) {
      // Accept u + du with the a just evaluated: the trapezoidal relation is then left with
      // (I - P) g = S^-1 (h/2 D + h^2/4 K) g, zero on the rigid and hinge speeds and
      // (h omega)^2 / 4 of g on a resolved mode, so Newton errors do not build up over the run.
      u_ += du_;
      yNew_.segment(nq_, nu_) = u_;
      positions();
      if (nx_ > 0) yNew_.tail(nx_) += dx_;
      // a_n+1 from the evaluated u'_n+1 (trapezoidal: a_n+1 = u'_n+1).
      acc_ = ((1.0 - alphaF_) * ydNew_.segment(nq_, nu_) + alphaF_ * vn - alphaM_ * acc_) /
             (1.0 - alphaM_);
      y_.swap(yNew_);
      yd_.swap(ydNew_);
      t_ = tEnd;
      ++stats_.steps;
      if (jump) { // the next step starts from the forces after the jump; a jumps with u'
        ++stats_.evaluations;
        acc_ -= yd_.segment(nq_, nu_);
        const EvaluationStatus sj = evaluate(std::max(*jump, tEnd), y_.data(), yd_.data());
        if (sj != EvaluationStatus::Ok) return statusOf(sj);
        acc_ += yd_.segment(nq_, nu_);
      }
      // A matrix gone stale (the configuration has moved on) shows as slower contraction: each
      // correction should be a small fraction of the one before (not the iteration count: a
      // poor predictor, a controller's state, takes more iterations at the same contraction).
      if (it >= 5 || (it >= 1 && norm > 0.05 * previous)) matrixValid_ = false;
      return StepStatus::Ok;
    }
    if (it > 0 && norm > 0.5 * previous && !refreshed) { // slow contraction: refresh here
      if (!updateMatrix(h)) return StepStatus::SingularMass;
      refreshed = true;
      du_.noalias() = -P_ * g_;
      if (nx_ > 0) coupledCorrection(h);
    }
    previous = norm;
    u_ += du_;
    if (nx_ > 0) yNew_.tail(nx_) += dx_;
  }
  matrixValid_ = false;
  return StepStatus::NotConverged;
}

} // namespace flexdyn::solve
