#include "synth/ComponentModeBuilder.hpp"

#include "eigen/MatrixNorms.hpp"

#include "eigen/ModeNormalization.hpp"
#include "fem/ConstrainedSystem.hpp"
#include "fem/DeckError.hpp"
#include "fem/RigidBodyModes.hpp"
#include "synth/detail/BasicAxes.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>

namespace flexdyn::synth {

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using SparseMatrix = Eigen::SparseMatrix<double>;

Units unitsOf(const fem::Model& model, const ModeExtractionOptions& o) {
  if (o.units) return *o.units;
  const fem::Units& u = model.units;
  if (u.length.empty() || u.mass.empty() || u.time.empty() || u.force.empty())
    throw fem::DeckError({model.source, 0},
                         "units are not declared: add '$ flexdyn units: length=.. mass=.. "
                         "time=.. force=..' to the deck or give --units");
  return {u.length, u.mass, u.time, u.force};
}

/// An interface: the explicit one, or the single grid whose six DOFs the SPCs clamp.
std::optional<int> interfaceOf(const fem::ConstrainedSystem& a, const ModeExtractionOptions& o) {
  if (o.interfaceGrid) return o.interfaceGrid;
  std::map<int, int> count;
  for (const fem::Dof& d : a.constrained) ++count[d.grid];
  std::optional<int> clamped;
  for (const auto& [grid, n] : count) {
    if (n != 6) continue;
    if (clamped) return std::nullopt; // two clamped grids: not a cantilever
    clamped = grid;
  }
  return clamped;
}

} // namespace

eig::ModeRequest modeRequest(const fem::Model& model, const ModeExtractionOptions& o) {
  if (o.nmodes) return eig::ModeRequest::lowest(*o.nmodes);
  if (o.fmax) return eig::ModeRequest::belowFrequency(*o.fmax);
  if (o.band) return eig::ModeRequest::band(o.band->first, o.band->second);
  if (model.caseControl.method) {
    const fem::EigenRequest& e = model.eigenRequests.at(*model.caseControl.method);
    if (e.nd) return eig::ModeRequest::lowest(*e.nd); // ND wins, as in Nastran's EIGRL
    if (e.f2 && e.f1 && *e.f1 > 0) return eig::ModeRequest::band(*e.f1, *e.f2);
    if (e.f2) return eig::ModeRequest::belowFrequency(*e.f2);
    throw fem::DeckError(e.loc, "EIGRL", e.sid, "gives neither ND nor V2");
  }
  throw fem::DeckError({model.source, 0}, "no mode request: give --nmodes, --fmax or --band, "
                                          "or METHOD = n with an EIGRL");
}

namespace {

/// Columns of an M-orthonormal basis of the zero-strain-energy rigid motions that the
/// constraints allow, over the a-set. `grounded`: how many of those motions springs hold.
MatrixXd rigidBasis(const fem::Model& model, const fem::StructuralMatrices& g,
                    const fem::ConstrainedSystem& a, double* residual, Index* grounded) {
  const MatrixXd D = fem::rigidBodyModes(model, g.dofs, fem::Vec3::Zero());
  MatrixXd Da(static_cast<Index>(a.dofs.size()), 6);
  for (size_t i = 0; i < a.dofs.size(); ++i)
    Da.row(static_cast<Index>(i)) = D.row(g.dofs.index(a.dofs[i].grid, a.dofs[i].component));
  // Rigid motions compatible with the constraints and RBE2s: T Da c = D c.
  const MatrixXd mismatch = a.T * Da - D;
  Eigen::JacobiSVD<MatrixXd> svd(mismatch, Eigen::ComputeFullV);
  const double scale = std::max(D.norm(), 1.0);
  const Index rankMismatch = (svd.singularValues().array() > 1e-9 * scale).count();
  const MatrixXd R = Da * svd.matrixV().rightCols(6 - rankMismatch);
  if (R.cols() == 0) return R;
  // M-orthonormalise in the reduced space (R^T K R, R^T M R), then keep the vectors without
  // strain energy: grounded springs remove rigid motions that no SPC removes.
  const MatrixXd Kr = R.transpose() * (a.K * R), Mr = R.transpose() * (a.M * R);
  Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> es(Kr, Mr);
  if (es.info() != Eigen::Success) return MatrixXd(R.rows(), 0);
  const MatrixXd V = R * es.eigenvectors();
  const double kNorm = eig::oneNorm(a.K);
  std::vector<Index> keep;
  double worst = 0;
  for (Index j = 0; j < V.cols(); ++j) {
    const double kv = (a.K * V.col(j)).norm(); // K = 0 (springs of zero rate): nothing holds
    const double rel = kv > 0 ? kv / (kNorm * V.col(j).norm()) : 0.0;
    if (rel <= 1e-9) {
      keep.push_back(j);
      worst = std::max(worst, rel);
    }
  }
  if (residual) *residual = worst;
  if (grounded) *grounded = V.cols() - static_cast<Index>(keep.size());
  MatrixXd basis(V.rows(), static_cast<Index>(keep.size()));
  for (size_t k = 0; k < keep.size(); ++k) basis.col(static_cast<Index>(k)) = V.col(keep[k]);
  return basis;
}

/// "mechanism: ... they move GRID 5 C4 (1.00), ..." from the zero modes outside the rigid span.
std::string mechanismMessage(const fem::ConstrainedSystem& a, const MatrixXd& zeroModes,
                             const MatrixXd& rigid, Index allowed) {
  MatrixXd Z = zeroModes;
  if (rigid.cols() > 0) Z -= rigid * (rigid.transpose() * (a.M * Z)); // rigid is M-orthonormal
  Eigen::JacobiSVD<MatrixXd> svd(Z, Eigen::ComputeThinU);
  const Index extra = zeroModes.cols() - allowed;
  std::ostringstream s;
  s << "mechanism: " << zeroModes.cols() << " zero-frequency modes where the constraints allow "
    << allowed << " rigid-body motions";
  for (Index k = 0; k < std::min<Index>(extra, 3); ++k) {
    const VectorXd v = svd.matrixU().col(k).cwiseAbs();
    std::vector<Index> order(static_cast<size_t>(v.size()));
    for (Index i = 0; i < v.size(); ++i) order[static_cast<size_t>(i)] = i;
    std::partial_sort(order.begin(), order.begin() + std::min<Index>(6, v.size()), order.end(),
                      [&](Index x, Index y) { return v[x] > v[y]; });
    s << "; free motion " << k + 1 << " moves";
    for (Index i = 0; i < std::min<Index>(6, v.size()); ++i) {
      const Index j = order[static_cast<size_t>(i)];
      if (v[j] < 0.1 * v[order[0]]) break;
      s << (i ? ", " : " ") << fem::toString(a.dofs[static_cast<size_t>(j)]);
    }
  }
  return s.str();
}

/// The extraction's numerical warnings (ModeExtractionReport::warnings): the first factor's
/// pivot ratio past its `r` rigid-body pivots, and a first elastic mode far below the second.
void numericalWarnings(const fem::ConstrainedSystem& a, const eig::RealModeResult& res, Index r,
                       const VectorXd& f, const MatrixXd& Phi, ModeExtractionReport& rep) {
  const auto dof = [&](Index i) { return fem::toString(a.dofs[static_cast<std::size_t>(i)]); };
  const auto& small = res.smallestPivots;
  if (static_cast<Index>(small.size()) > r && res.largestPivot.value > 0) {
    const eig::FactorPivot& soft = small[static_cast<std::size_t>(r)];
    rep.reciprocalCondition = soft.value / res.largestPivot.value;
    if (rep.reciprocalCondition < kConditionWarning) {
      std::ostringstream s;
      s.precision(3);
      s << "extreme stiffness ratio: the pivots of K - sigma M span " << 1 / rep.reciprocalCondition
        << " (rcond " << rep.reciprocalCondition << (r ? ", the rigid-body pivots aside" : "")
        << "), from " << dof(res.largestPivot.dof) << " (stiffest, " << res.largestPivot.value
        << ") to " << dof(soft.dof) << " (softest, " << soft.value
        << "): the lowest eigenvalues may keep as few as "
        << std::max(0.0, std::log10(rep.reciprocalCondition / 2.2e-16))
        << " sound digits (a bound, often pessimistic); look for a very stiff spring or element "
           "at "
        << dof(res.largestPivot.dof) << " (a rigid link is better an RBE2 than a stiff element)";
      rep.warnings.push_back(s.str());
    }
  }
  // The elastic modes below the first jump of 1/kNearMechanismGap between neighbours.
  Index soft = 0;
  for (Index j = r + 1; j < f.size() && soft == 0; ++j)
    if (f[j - 1] > 0 && f[j - 1] < kNearMechanismGap * f[j]) soft = j - r;
  for (Index k = 0; k < std::min<Index>(soft, 3); ++k) {
    const Index m = r + k;
    Index most = 0;
    Phi.col(m).cwiseAbs().maxCoeff(&most);
    std::ostringstream s;
    s.precision(4);
    s << "near-mechanism: elastic mode " << m + 1 << " at " << f[m] << " Hz";
    if (soft > 1) s << " (one of " << soft << ")";
    s << " is " << f[m] / f[r + soft] << " of the next stiffer one (mode " << r + soft + 1 << ", "
      << f[r + soft] << " Hz); it moves " << dof(most)
      << " most: a very soft spring or a nearly free part (a missing connection, a released "
         "DOF)?";
    rep.warnings.push_back(s.str());
  }
}

eig::Normalization normalizationOf(const std::string& how, const std::vector<Dof>& dofs) {
  if (how == "mass") return eig::Normalization::mass();
  if (how == "max") return eig::Normalization::max();
  int grid = 0, comp = 0;
  char tail = 0;
  if (std::sscanf(how.c_str(), "grid:%d,%d%c", &grid, &comp, &tail) == 2 && comp >= 1 &&
      comp <= 6) {
    for (size_t i = 0; i < dofs.size(); ++i)
      if (dofs[i].grid == grid && dofs[i].component == comp)
        return eig::Normalization::unitAt(static_cast<Index>(i));
    throw std::invalid_argument("--normalize " + how + ": grid " + std::to_string(grid) +
                                " is not in the model");
  }
  throw std::invalid_argument("--normalize " + how +
                              ": expected mass, max or grid:GID,C (C = 1..6)");
}

} // namespace

fem::ConstrainedSystem constrainForModes(const fem::Model& model, const fem::StructuralMatrices& g,
                                         const ModeExtractionOptions& o) {
  fem::ConstraintOptions co;
  co.spcSet = o.spcSet;
  co.mpcSet = o.mpcSet;
  if (o.interfaceGrid) co.clampedGrids.push_back(*o.interfaceGrid);
  return fem::applyConstraints(model, g, co);
}

ComponentModes extractComponentModes(const fem::Model& model, const ModeExtractionOptions& o,
                                     ModeExtractionReport* report) {
  const fem::StructuralMatrices g = fem::assemble(model);
  return extractComponentModes(model, g, constrainForModes(model, g, o), o, report);
}

ComponentModes extractComponentModes(const fem::Model& model, const fem::StructuralMatrices& g,
                                     const fem::ConstrainedSystem& a,
                                     const ModeExtractionOptions& o, ModeExtractionReport* report) {
  ModeExtractionReport local;
  ModeExtractionReport& rep = report ? *report : local;
  ComponentModes c;
  c.name = o.component;
  c.units = unitsOf(model, o);
  c.sourceDeck = model.source;
  c.normalization = o.normalization;

  rep.gDofs = g.dofs.size();
  rep.aDofs = static_cast<int>(a.dofs.size());
  rep.autoSpc = static_cast<int>(a.autoSpc.size());
  if (a.dofs.empty()) throw ModeExtractionError("every DOF of the model is constrained");

  Index grounded = 0;
  const MatrixXd rigid = rigidBasis(model, g, a, &rep.rigidResidual, &grounded);
  const Index r = rigid.cols();
  rep.groundedRigidMotions = static_cast<int>(grounded);
  if (const auto iface = interfaceOf(a, o)) {
    c.boundary = Boundary::Cantilever;
    c.interfaceGrid = *iface;
  } else { // springs to ground constrain as SPCs do
    c.boundary =
        a.constrained.empty() && grounded == 0 ? Boundary::FreeFree : Boundary::Constrained;
  }
  rep.rigidBodyMotions = static_cast<int>(r);

  eig::RealModeOptions ro;
  ro.progress = o.progress;
  ro.interrupt = o.interrupt;
  // The deck's PRELOAD cards stiffen (or soften) the structure: K + K_G (Figure 26).
  const SparseMatrix K = a.KG.nonZeros() > 0 ? SparseMatrix(a.K + a.KG) : a.K;
  std::optional<eig::RealModeSolver> solver; // the default engine, unless o.engine is set
  if (!o.engine) solver.emplace(K, a.M, ro);
  // rank(M) bound: the solver's, else the DOFs with mass (what it uses above 300 DOFs).
  const Index finiteModes = solver ? solver->finiteModes() : (a.M.diagonal().array() > 0.0).count();
  if (finiteModes == 0)
    throw ModeExtractionError("no mass on any of the " + std::to_string(a.dofs.size()) +
                              " a-set DOFs: give the elements a density (MAT1 RHO) or add CONM2");
  eig::ModeRequest request = modeRequest(model, o);
  int requested = request.count;
  if (request.kind == eig::ModeRequest::Kind::Lowest && requested < 1)
    throw ModeExtractionError("the number of modes asked for must be at least 1 (got " +
                              std::to_string(requested) + ")");
  if (request.kind == eig::ModeRequest::Kind::Lowest) {
    // As many as rank(M) or more: every finite mode (as EIGRL ND beyond the a-set).
    const int finite = static_cast<int>(finiteModes);
    rep.everyMode = requested >= finite;
    requested = std::min(requested, finite);
    // One mode beyond the rigid ones, so that a mechanism shows as an extra zero mode.
    request.count = std::min(std::max<int>(requested, static_cast<int>(r) + 1), finite);
  }
  eig::RealModeResult res = solver ? solver->solve(request) : o.engine(K, a.M, request, ro);
  solver.reset(); // its factor and matrix copies go before the shapes are copied below
  if (res.status == eig::SolveStatus::FactorizationFailed)
    throw ModeExtractionError(
        "eigensolver: " + res.message +
        " (K - sigma M singular at a negative shift means some motion has neither stiffness "
        "nor mass, e.g. the twist of a lumped-mass beam about its own axis: add mass with "
        "PARAM,COUPMASS,1 or CONM2 inertia, or constrain it)");
  constexpr const char* kUnstable =
      " (a negative spring rate or stiffness, or a compressive preload beyond buckling): the "
      "structure is unstable and has no vibration mode there";
  if (res.status == eig::SolveStatus::IndefiniteStiffness)
    throw ModeExtractionError("eigensolver: " + res.message + kUnstable);
  if (res.status == eig::SolveStatus::Interrupted) {
    // Something elastic must be verified: the rigid-body modes alone tell nothing new.
    const Index elasticFound =
        request.kind == eig::ModeRequest::Kind::Band ? res.size() : res.size() - r;
    if (elasticFound < 1)
      throw ModeExtractionInterrupted("eigensolver: " + res.message +
                                      ": no elastic mode verified yet, nothing to keep");
    c.status = "interrupted";
    std::ostringstream s;
    s << res.size() << " modes below " << eig::frequencyHz(res.sturmUpper)
      << " Hz, verified by the Sturm count; asked for ";
    if (request.kind == eig::ModeRequest::Kind::Lowest)
      s << "the lowest " << requested;
    else if (request.kind == eig::ModeRequest::Kind::BelowFrequency)
      s << "every mode below " << request.upperHz << " Hz";
    else
      s << "every mode in [" << request.lowerHz << ", " << request.upperHz << "] Hz";
    c.statusMessage = "interrupted: " + s.str();
  } else if (!res.ok()) {
    throw ModeExtractionError(std::string("eigensolver: ") + res.message);
  }

  Index zeros = eig::countZeroModes(res.frequenciesHz, 1e-4);
  if (request.kind != eig::ModeRequest::Kind::Band && res.size() <= r)
    zeros = res.size(); // nothing elastic below f_max, or none at all: every mode is rigid
  // Zero modes are the `zeros` smallest in |f|; any other negative eigenvalue is an instability.
  std::vector<Index> byMagnitude(static_cast<std::size_t>(res.size()));
  std::iota(byMagnitude.begin(), byMagnitude.end(), Index{0});
  std::sort(byMagnitude.begin(), byMagnitude.end(), [&](Index i, Index j) {
    return std::abs(res.frequenciesHz[i]) < std::abs(res.frequenciesHz[j]);
  });
  for (std::size_t k = static_cast<std::size_t>(zeros); k < byMagnitude.size(); ++k)
    if (const Index m = byMagnitude[k]; res.eigenvalues[m] < 0) {
      Index most = 0;
      res.shapes.col(m).cwiseAbs().maxCoeff(&most);
      std::ostringstream s;
      s << "a mode with omega^2 = " << res.eigenvalues[m] << " < 0, moving "
        << fem::toString(a.dofs[static_cast<std::size_t>(most)])
        << " most: K is not positive semi-definite" << kUnstable;
      throw ModeExtractionError(s.str());
    }
  if (zeros > r) {
    throw ModeExtractionError(mechanismMessage(a, res.shapes.leftCols(zeros), rigid, r));
  }
  if (request.kind != eig::ModeRequest::Kind::Band && zeros < r)
    throw ModeExtractionError("found " + std::to_string(zeros) + " zero-frequency modes but " +
                              std::to_string(r) + " rigid-body motions: check the solver shift");

  // Rigid-body modes first (built exactly, frequency 0), then the elastic ones.
  const Index firstElastic = request.kind == eig::ModeRequest::Kind::Band ? zeros : r;
  Index elastic = res.size() - firstElastic;
  if (request.kind == eig::ModeRequest::Kind::Lowest)
    elastic = std::min<Index>(elastic, std::max<Index>(0, requested - r));
  MatrixXd Phi(a.dofs.size(), r + elastic);
  VectorXd f(r + elastic);
  Phi.leftCols(r) = rigid;
  f.head(r).setZero();
  Phi.rightCols(elastic) = res.shapes.middleCols(firstElastic, elastic);
  res.shapes = MatrixXd(); // held once: Phi, then c.shapes
  f.tail(elastic) = res.frequenciesHz.segment(firstElastic, elastic);
  if (r > 0) // keep the elastic modes exactly M-orthogonal to the built rigid ones
    Phi.rightCols(elastic) -= rigid * (rigid.transpose() * (a.M * Phi.rightCols(elastic)));
  rep.maxBackwardError = res.backwardErrors.size() ? res.backwardErrors.maxCoeff() : 0.0;
  numericalWarnings(a, res, r, f, Phi, rep);
  c.rigidBodyModes = static_cast<int>(r);
  c.sturmCount = res.sturmCount;

  // Every grid's six DOFs, in basic axes.
  const SparseMatrix B = detail::toBasic(model, g.dofs);
  {
    const MatrixXd gShapes = a.T * Phi;
    Phi = MatrixXd();
    c.shapes = B * gShapes;
  }
  c.mass = SparseMatrix(B * g.M * SparseMatrix(B.transpose()));
  c.dofs.reserve(static_cast<size_t>(g.dofs.size()));
  for (Index i = 0; i < g.dofs.size(); ++i) {
    const fem::Dof d = g.dofs.dof(static_cast<int>(i));
    c.dofs.push_back({d.grid, d.component});
  }
  c.nodes.id.assign(g.dofs.gridIds().begin(), g.dofs.gridIds().end());
  c.nodes.xyz.resize(static_cast<Index>(c.nodes.id.size()), 3);
  for (size_t i = 0; i < c.nodes.id.size(); ++i)
    c.nodes.xyz.row(static_cast<Index>(i)) =
        model.grids.at(static_cast<int>(c.nodes.id[i])).position.transpose();

  const eig::NormalizationResult norm =
      eig::normalizeModes(c.shapes, c.mass, normalizationOf(o.normalization, c.dofs));
  c.generalizedMass = norm.generalizedMasses;
  c.frequencyHz = f;
  c.damping = VectorXd::Constant(f.size(), o.damping);
  if (g.B.rows() == g.dofs.size() && g.B.nonZeros() > 0) // CDAMPs: phi^T B phi, basic axes
    c.viscousDamping = MatrixXd(c.shapes.transpose() *
                                (SparseMatrix(B * g.B * SparseMatrix(B.transpose())) * c.shapes));
  c.rigid = rigidBodyProperties(c.mass, c.dofs, c.nodes);
  rep.solve = std::move(res);
  return c;
}

} // namespace flexdyn::synth
