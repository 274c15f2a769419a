#include "solve/DirectTransient.hpp"

#include "eigen/ShiftInvertOperator.hpp"
#include "solve/ElementForces.hpp"

#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

namespace flexdyn::solve {

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Vector = Eigen::VectorXd;
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

/// A load mapped to the a-set (f_a += coeff * f(t) for each entry) and, if its DOF is
/// constrained, to the SPC row it acts on.
struct MappedLoad {
  const ForceHistory* history = nullptr;
  std::vector<std::pair<int, double>> aset; // (a-index, Tᵀ coefficient)
  int spcRow = -1;
};

/// Output schedule: every `stride` steps, and the last step.
struct Schedule {
  long steps = 0, stride = 1, outputs = 0;
  bool isOutput(long n) const { return n % stride == 0 || n == steps; }
  /// Outputs at steps 0..n.
  long outputsThrough(long n) const {
    return n / stride + 1 + (n == steps && n % stride != 0 ? 1 : 0);
  }
};

Schedule schedule(const TransientOptions& o) {
  if (!(o.dt > 0.0) || !std::isfinite(o.dt))
    throw TransientInputError("time step dt must be positive (got " + fmt(o.dt) + ")");
  if (!(o.duration > 0.0) || !std::isfinite(o.duration))
    throw TransientInputError("duration must be positive (got " + fmt(o.duration) + ")");
  if (o.duration / o.dt > 1e12)
    throw TransientInputError("dt = " + fmt(o.dt) + " gives more than 10^12 steps");
  Schedule s;
  s.steps = static_cast<long>(std::ceil(o.duration / o.dt - 1e-9));
  if (o.outputInterval < 0.0 || !std::isfinite(o.outputInterval))
    throw TransientInputError("output interval must be >= 0");
  if (o.outputInterval > 0.0) {
    s.stride = std::lround(o.outputInterval / o.dt);
    if (s.stride < 1 || std::abs(s.stride * o.dt - o.outputInterval) > 1e-6 * o.outputInterval)
      throw TransientInputError("output interval " + fmt(o.outputInterval) +
                                " is not a whole number of time steps dt = " + fmt(o.dt));
  }
  s.outputs = s.outputsThrough(s.steps);
  if (s.outputs > 10'000'000)
    throw TransientInputError(std::to_string(s.outputs) +
                              " outputs (more than 10^7): give a longer output interval");
  return s;
}

/// Rows of a sparse matrix at `rows` (g-set indices): S A with S the row selection.
SparseMatrix selectRows(const SparseMatrix& A, const std::vector<int>& rows) {
  std::vector<Eigen::Triplet<double>> t;
  for (size_t i = 0; i < rows.size(); ++i) t.emplace_back(static_cast<int>(i), rows[i], 1.0);
  SparseMatrix S(static_cast<int>(rows.size()), A.rows());
  S.setFromTriplets(t.begin(), t.end());
  return S * A;
}

/// "grid 21 component 2", or "scalar point 101".
std::string dofName(const fem::Dof& d) {
  return d.component == 0
             ? "scalar point " + std::to_string(d.grid)
             : "grid " + std::to_string(d.grid) + " component " + std::to_string(d.component);
}

/// A state to resume from that fits this run (else TransientInputError).
void checkResumable(const TransientState& st, const Schedule& sched, int na) {
  for (const Eigen::VectorXd* x : {&st.u, &st.v, &st.a, &st.f})
    if (x->size() != na || !x->allFinite())
      throw TransientInputError("the state to resume from has " + std::to_string(st.u.size()) +
                                " DOFs or non-finite values; the model has " + std::to_string(na) +
                                " a-set DOFs");
  if (st.step < 0 || st.step >= sched.steps || st.outputs != sched.outputsThrough(st.step))
    throw TransientInputError("the state to resume from (step " + std::to_string(st.step) + ", " +
                              std::to_string(st.outputs) + " outputs) is not a step of " +
                              "this run (" + std::to_string(sched.steps) + " steps)");
}

} // namespace

const char* toString(Integrator method) {
  return method == Integrator::HHT ? "hht" : "newmark";
}

const char* toString(TransientStatus status) {
  switch (status) {
  case TransientStatus::Success:
    return "success";
  case TransientStatus::FactorizationFailed:
    return "factorization failed";
  case TransientStatus::NonFinite:
    return "non-finite solution";
  case TransientStatus::Interrupted:
    return "interrupted";
  }
  return "unknown";
}

TransientResult solveDirectTransient(const fem::Model& model, const fem::StructuralMatrices& g,
                                     const fem::ConstrainedSystem& a,
                                     const std::vector<NodalLoad>& loads,
                                     const TransientOptions& options) {
  const Schedule sched = schedule(options);
  TransientSink* const sink = options.sink;
  const TransientState* const from = options.resume;
  // Rows held in the result: none with a sink, the outputs after the resumed state without.
  const long nt = sink ? 0 : sched.outputs - (from ? from->outputs : 0);
  TransientResult res;
  res.totalSteps = sched.steps;
  res.totalOutputs = sched.outputs;

  // Integrator parameters.
  double alpha = 0.0, beta = options.beta, gamma = options.gamma;
  if (options.method == Integrator::HHT) {
    alpha = options.alpha;
    if (!(alpha >= -1.0 / 3.0 - 1e-12 && alpha <= 0.0))
      throw TransientInputError("HHT alpha must be in [-1/3, 0] (got " + fmt(alpha) + ")");
    beta = 0.25 * (1.0 - alpha) * (1.0 - alpha);
    gamma = 0.5 - alpha;
  } else if (!(beta > 0.0) || !(gamma >= 0.5)) {
    throw TransientInputError("Newmark needs beta > 0 and gamma >= 1/2 (got beta " + fmt(beta) +
                              ", gamma " + fmt(gamma) + ")");
  }
  const double aR = options.rayleighAlpha, bR = options.rayleighBeta;
  if (!(aR >= 0.0) || !(bR >= 0.0) || !std::isfinite(aR) || !std::isfinite(bR))
    throw TransientInputError("Rayleigh coefficients must be finite and >= 0");
  res.alpha = alpha;
  res.beta = beta;
  res.gamma = gamma;

  const int na = static_cast<int>(a.dofs.size());
  const int ng = g.dofs.size();
  if (na == 0) throw TransientInputError("the model has no free degrees of freedom");
  const SparseMatrix K = options.includePreload ? SparseMatrix(a.K + a.KG) : a.K;
  const SparseMatrix& M = a.M;
  const SparseMatrix Kgg = options.includePreload ? SparseMatrix(g.K + g.KG) : g.K;
  // Viscous dampers: B over the a-set (and g-set, for the SPC forces); empty means none.
  const SparseMatrix B = a.B.rows() == na ? a.B : SparseMatrix(na, na);
  const bool hasB = B.nonZeros() > 0 && B.coeffs().cwiseAbs().maxCoeff() > 0.0;
  const SparseMatrix Bgg = g.B.rows() == ng ? g.B : SparseMatrix(ng, ng);
  res.viscousDampers = hasB;

  // Initial conditions.
  Vector u = Vector::Zero(na), v = Vector::Zero(na), acc = Vector::Zero(na);
  for (const auto& [x, y, name] :
       {std::tuple{&options.u0, &u, "u0"}, std::tuple{&options.v0, &v, "v0"}}) {
    if (x->size() == 0) continue;
    if (x->size() != na || !x->allFinite())
      throw TransientInputError(std::string(name) + " must have one finite entry per a-set DOF (" +
                                std::to_string(na) + ")");
    *y = *x;
  }

  // SPC rows: the constrained g-set DOFs.
  std::vector<int> spcRows;
  std::map<int, int> spcRowOf;
  for (const fem::Dof& d : a.constrained) {
    const int gi = g.dofs.index(d.grid, d.component);
    spcRowOf[gi] = static_cast<int>(spcRows.size());
    spcRows.push_back(gi);
  }
  std::sort(spcRows.begin(), spcRows.end());
  for (size_t i = 0; i < spcRows.size(); ++i) {
    spcRowOf[spcRows[i]] = static_cast<int>(i);
    res.spcDofs.push_back(g.dofs.dof(spcRows[i]));
  }
  const SparseMatrix Kca = selectRows(Kgg, spcRows) * a.T;
  const SparseMatrix Mca = selectRows(g.M, spcRows) * a.T;
  const SparseMatrix Cca = SparseMatrix(aR * Mca + bR * Kca) + selectRows(Bgg, spcRows) * a.T;

  // Loads: f_a = Tᵀ f_g (row gi of T), constrained DOFs go straight to the reactions.
  const Eigen::SparseMatrix<double, Eigen::RowMajor> Trow = a.T;
  std::vector<bool> autoSpc(ng, false);
  for (const fem::Dof& d : a.autoSpc) autoSpc[g.dofs.index(d.grid, d.component)] = true;
  std::vector<MappedLoad> mapped;
  for (const NodalLoad& l : loads) {
    const std::string what =
        "load on grid " + std::to_string(l.grid) + " component " + std::to_string(l.component);
    if (l.component == 0) {
      if (!model.scalarPoints.count(l.grid))
        throw TransientInputError("load on scalar point " + std::to_string(l.grid) +
                                  (model.grids.count(l.grid)
                                       ? ": it is a grid, give a component 1..6"
                                       : ": scalar point does not exist"));
    } else {
      if (!model.grids.count(l.grid))
        throw TransientInputError(what + (model.scalarPoints.count(l.grid)
                                              ? ": it is a scalar point (SPOINT), give component 0"
                                              : ": grid does not exist"));
      if (l.component < 1 || l.component > 6)
        throw TransientInputError(what + ": component must be 0 (scalar point) or 1..6");
    }
    const int gi = g.dofs.index(l.grid, l.component);
    if (autoSpc[gi])
      throw TransientInputError(what + ": the DOF has no stiffness and no mass (AUTOSPC)");
    MappedLoad m{&l.history, {}, -1};
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(Trow, gi); it; ++it)
      m.aset.emplace_back(static_cast<int>(it.col()), it.value());
    if (auto it = spcRowOf.find(gi); it != spcRowOf.end()) m.spcRow = it->second;
    mapped.push_back(std::move(m));
  }

  // Output selections.
  if (options.grids.empty()) {
    res.gridIds = g.dofs.gridIds();
  } else {
    for (int id : options.grids)
      if (!model.grids.count(id))
        throw TransientInputError("output grid " + std::to_string(id) + " does not exist");
    res.gridIds = options.grids;
  }
  std::vector<int> gridIndex; // g-set index of component 1 of each output grid
  for (int id : res.gridIds) gridIndex.push_back(g.dofs.index(id, 1));
  std::optional<BeamForceRecovery> beams;
  try {
    beams.emplace(model, g.dofs, options.elements, options.includePreload);
  } catch (const std::invalid_argument& e) {
    throw TransientInputError(e.what());
  }
  res.elementIds = beams->elementIds();

  const int nOutGrids = static_cast<int>(res.gridIds.size());
  res.scalarPointIds = g.dofs.scalarPointIds();
  const int nSp = static_cast<int>(res.scalarPointIds.size()), sp0 = g.dofs.gridDofCount();
  const int nEl = beams->size();
  const int nSpc = static_cast<int>(spcRows.size());
  if (from) checkResumable(*from, sched, na);
  res.time.reserve(nt);
  res.displacement.resize(static_cast<size_t>(nt) * nOutGrids * 6);
  res.velocity.resize(res.displacement.size());
  res.acceleration.resize(res.displacement.size());
  res.scalarDisplacement.resize(static_cast<size_t>(nt) * nSp);
  res.scalarVelocity.resize(res.scalarDisplacement.size());
  res.scalarAcceleration.resize(res.scalarDisplacement.size());
  res.elementForces.resize(static_cast<size_t>(nt) * nEl * 12);
  res.spcForces.resize(static_cast<size_t>(nt) * nSpc);
  res.kineticEnergy.reserve(nt);
  res.strainEnergy.reserve(nt);
  // A sink's rows: one output, rewritten at each.
  const auto sinkRow = [&](size_t n) { return std::vector<double>(sink ? n : 0); };
  std::vector<double> rowDisp = sinkRow(nOutGrids * 6), rowVel = sinkRow(nOutGrids * 6),
                      rowAcc = sinkRow(nOutGrids * 6), rowSpDisp = sinkRow(nSp),
                      rowSpVel = sinkRow(nSp), rowSpAcc = sinkRow(nSp),
                      rowEl = sinkRow(static_cast<size_t>(nEl) * 12), rowSpc = sinkRow(nSpc);

  // Effective stiffness K_eff = s (K - σ M), see the header; with dampers K_eff itself.
  const double dt = options.dt;
  const double c0 = 1.0 / (beta * dt * dt), c1 = gamma / (beta * dt), c2 = 1.0 / (beta * dt),
               c3 = 0.5 / beta - 1.0;
  const double s = hasB ? 1.0 : (1.0 + alpha) * (1.0 + c1 * bR);
  const double sigma = hasB ? 0.0 : -(c0 + (1.0 + alpha) * c1 * aR) / s;
  res.scale = s;
  res.shift = sigma;
  const SparseMatrix Keff =
      hasB ? SparseMatrix((c0 + (1.0 + alpha) * c1 * aR) * M + (1.0 + alpha) * (1.0 + c1 * bR) * K +
                          ((1.0 + alpha) * c1) * B)
           : SparseMatrix();
  eig::ShiftInvertOperator keff(hasB ? Keff : K, M);
  const eig::FactorStatus fs = keff.setShift(sigma, eig::FactorKind::Cholesky);
  res.factorizations = keff.factorizations();
  res.factorSeconds = keff.lastFactorSeconds();
  if (fs != eig::FactorStatus::Success) {
    res.status = TransientStatus::FactorizationFailed;
    res.message = hasB ? std::string("CHOLMOD factorisation of the effective stiffness "
                                     "c0 M + (1+alpha) c1 C + (1+alpha) K failed: ") +
                             eig::toString(fs) +
                             " (a mechanism with no mass, a negative damper or spring, or "
                             "non-finite matrices)"
                       : std::string("CHOLMOD factorisation of the effective stiffness K + ") +
                             fmt(-sigma) + " M failed: " + eig::toString(fs) +
                             " (a mechanism with no mass, or non-finite matrices)";
    return res;
  }

  // Work vectors (allocated once).
  Vector fa(na), fPrev(na), fc(nSpc), rhs(na), du(na), p(na), q(na), Kp(na), Mq(na), work(na);
  Vector ug(ng), vg(ng), ag(ng), rc(nSpc), z(hasB ? na : 0), Bz(hasB ? na : 0);
  auto loadsAt = [&](double t, Vector& f, Vector& fcon) {
    f.setZero();
    fcon.setZero();
    for (const MappedLoad& m : mapped) {
      const double value = (*m.history)(t);
      for (const auto& [i, c] : m.aset) f[i] += c * value;
      if (m.spcRow >= 0) fcon[m.spcRow] += value;
    }
  };

  long first = 0; // steps done before the loop
  if (from) {
    u = from->u;
    v = from->v;
    acc = from->a;
    fa = from->f;
    first = from->step;
  } else {
    // Initial acceleration: M a0 = f0 - K u0 - C v0, exactly when M factorises; else the
    // regularised (M + (1+α)γΔt C + (1+α)βΔt² K) a0 = r0, i.e. a0 = c0 K_eff⁻¹ r0 (massless DOFs
    // get the statically consistent a0, massed ones an O(Δt²) error).
    loadsAt(0.0, fa, fc);
    Kp.noalias() = K * u;
    Mq.noalias() = M * v;
    work.noalias() = K * v;
    rhs = fa - Kp - aR * Mq - bR * work;
    if (hasB) {
      Bz.noalias() = B * v;
      rhs -= Bz;
    }
    eig::ShiftInvertOperator mass(M, K); // factor M - 0 K
    if (mass.setShift(0.0, eig::FactorKind::Cholesky) == eig::FactorStatus::Success) {
      mass.performOp(rhs.data(), acc.data());
      res.exactInitialAcceleration = true;
    } else {
      keff.performOp(rhs.data(), acc.data());
      acc *= c0 / s;
    }
  }
  fPrev = fa;
  res.steps = first;
  if (sink) sink->start(res);

  long outRow = 0, outputs = from ? from->outputs : 0; // rows held; outputs made
  double lastOutput = // the time of the last output made (output times are k dt)
      from ? static_cast<double>(from->step / sched.stride * sched.stride) * dt : 0.0;
  auto record = [&](long step, double t) {
    const size_t g6 = static_cast<size_t>(outRow) * nOutGrids * 6,
                 gs = static_cast<size_t>(outRow) * nSp;
    double* const d = sink ? rowDisp.data() : res.displacement.data() + g6;
    double* const dv = sink ? rowVel.data() : res.velocity.data() + g6;
    double* const da = sink ? rowAcc.data() : res.acceleration.data() + g6;
    double* const sd = sink ? rowSpDisp.data() : res.scalarDisplacement.data() + gs;
    double* const sv = sink ? rowSpVel.data() : res.scalarVelocity.data() + gs;
    double* const sa = sink ? rowSpAcc.data() : res.scalarAcceleration.data() + gs;
    double* const el =
        sink ? rowEl.data() : res.elementForces.data() + static_cast<size_t>(outRow) * nEl * 12;
    double* const sc =
        sink ? rowSpc.data() : res.spcForces.data() + static_cast<size_t>(outRow) * nSpc;
    ug.noalias() = a.T * u;
    vg.noalias() = a.T * v;
    ag.noalias() = a.T * acc;
    for (int i = 0; i < nOutGrids; ++i)
      for (int c = 0; c < 6; ++c) {
        d[i * 6 + c] = ug[gridIndex[i] + c];
        dv[i * 6 + c] = vg[gridIndex[i] + c];
        da[i * 6 + c] = ag[gridIndex[i] + c];
      }
    for (int i = 0; i < nSp; ++i) {
      sd[i] = ug[sp0 + i];
      sv[i] = vg[sp0 + i];
      sa[i] = ag[sp0 + i];
    }
    if (nEl > 0) beams->recover(ug, el);
    if (nSpc > 0) {
      // r_c = K_ca u + C_ca v + M_ca a - f_c
      rc.noalias() = Kca * u;
      rc.noalias() += Cca * v;
      rc.noalias() += Mca * acc;
      rc -= fc;
      std::copy(rc.data(), rc.data() + nSpc, sc);
    }
    Kp.noalias() = K * u;
    Mq.noalias() = M * v;
    const double strain = 0.5 * u.dot(Kp), kinetic = 0.5 * v.dot(Mq);
    if (sink) {
      sink->output({step, t, d, dv, da, sd, sv, sa, el, sc, kinetic, strain});
    } else {
      res.strainEnergy.push_back(strain);
      res.kineticEnergy.push_back(kinetic);
      res.time.push_back(t);
      ++outRow;
    }
    ++outputs;
    lastOutput = t;
  };
  if (!from) record(0, 0.0);

  // Checkpoints: the state after a step, copied into preallocated vectors.
  TransientState state{0, 0, 0.0, u, v, acc, fPrev};
  const auto checkpoint = [&](long step, double t) {
    if (!sink) return;
    state.step = step;
    state.outputs = outputs;
    state.time = t;
    state.u = u;
    state.v = v;
    state.a = acc;
    state.f = fPrev;
    sink->checkpoint(state);
  };
  const long checkpointEvery =
      options.checkpointInterval > 0.0
          ? std::max<long>(1, static_cast<long>(std::ceil(options.checkpointInterval / dt - 1e-9)))
          : 0;

  // Constants of the right-hand side (header):
  //   r = f_α - K p - M q,  p = u + b_R v - (1+α) b_R w,  q = a_R v - c2 v - c3 a - (1+α) a_R w,
  //   w = (γ/β) v - Δt (1 - γ/(2β)) a   (the part of v_{n+1} - v_n not proportional to Δu);
  // dampers add -B z, z = v - (1+α) w (C = B: the K and M terms of p and q without b_R, a_R).
  const double wv = gamma / beta, wa = -dt * (1.0 - gamma / (2.0 * beta));
  const long progressEvery = std::max<long>(1, sched.steps / 20);
  const auto loopStart = Clock::now();
  for (long n = first; n < sched.steps; ++n) {
    const double t1 = static_cast<double>(n + 1) * dt;
    loadsAt(t1, fa, fc);
    work = wv * v + wa * acc;
    p = u + bR * v - (1.0 + alpha) * bR * work;
    q = (aR - c2) * v - c3 * acc - (1.0 + alpha) * aR * work;
    Kp.noalias() = K * p;
    Mq.noalias() = M * q;
    rhs = (1.0 + alpha) * fa - alpha * fPrev - Kp - Mq;
    if (hasB) {
      z = v - (1.0 + alpha) * work;
      Bz.noalias() = B * z;
      rhs -= Bz;
    }
    keff.performOp(rhs.data(), du.data());
    du *= 1.0 / s;
    if (!du.allFinite()) {
      Eigen::Index bad = 0;
      while (std::isfinite(du[bad])) ++bad;
      res.status = TransientStatus::NonFinite;
      res.stopTime = t1;
      res.message = "non-finite displacement at step " + std::to_string(n + 1) +
                    " (t = " + fmt(t1) + ") at " + dofName(a.dofs[static_cast<size_t>(bad)]) +
                    ": stopped; the last finite output is at t = " + fmt(lastOutput);
      break;
    }
    // a_{n+1} = c0 Δu - c2 v_n - c3 a_n;  v_{n+1} = v_n + Δt((1-γ) a_n + γ a_{n+1})
    work = c0 * du - c2 * v - c3 * acc;
    v += dt * ((1.0 - gamma) * acc + gamma * work);
    acc = work;
    u += du;
    fPrev = fa;
    res.steps = n + 1;
    if (sched.isOutput(n + 1)) record(n + 1, t1);
    if (options.afterStep) options.afterStep(n + 1);
    if (options.progress && ((n + 1) % progressEvery == 0 || n + 1 == sched.steps))
      options.progress({n + 1, sched.steps, t1});
    if (n + 1 == sched.steps) break; // done: neither interrupted nor checkpointed
    if (options.interrupt && *options.interrupt) {
      res.status = TransientStatus::Interrupted;
      res.stopTime = t1;
      res.message = "interrupted at step " + std::to_string(n + 1) + " (t = " + fmt(t1) +
                    "); the last output is at t = " + fmt(lastOutput);
      checkpoint(n + 1, t1);
      break;
    }
    if (checkpointEvery > 0 && (n + 1) % checkpointEvery == 0) checkpoint(n + 1, t1);
  }
  res.loopSeconds = secondsSince(loopStart);

  // Keep only the rows written (a failure stops early).
  res.displacement.resize(static_cast<size_t>(outRow) * nOutGrids * 6);
  res.velocity.resize(res.displacement.size());
  res.acceleration.resize(res.displacement.size());
  res.scalarDisplacement.resize(static_cast<size_t>(outRow) * nSp);
  res.scalarVelocity.resize(res.scalarDisplacement.size());
  res.scalarAcceleration.resize(res.scalarDisplacement.size());
  res.elementForces.resize(static_cast<size_t>(outRow) * nEl * 12);
  res.spcForces.resize(static_cast<size_t>(outRow) * nSpc);
  return res;
}

} // namespace flexdyn::solve
