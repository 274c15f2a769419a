#include "fem/StaticPrestress.hpp"

#include "fem/DeckError.hpp"
#include "fem/SpinMatrices.hpp"
#include "fem/detail/ElementData.hpp"
#include "fem/detail/ElementScatter.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace flexdyn::fem {

namespace {

/// Grid positions of a membrane.
std::vector<Vec3> positions(const Model& model, const MembraneElement& e) {
  std::vector<Vec3> x;
  for (int g : e.grids) x.push_back(model.grids.at(g).position);
  return x;
}

/// " (CQUAD4 10's PSHELL 7 has no MID1: no in-plane stiffness)" for a membrane at `grid`
/// without MID1, else "".
std::string noMid1Hint(const Model& model, int grid) {
  for (const auto& [id, e] : model.membranes) {
    if (model.shellProperties.at(e.pid).mid1 != 0) continue;
    for (int g : e.grids)
      if (g == grid)
        return std::string(" (") + e.cardName() + " " + std::to_string(id) + "'s PSHELL " +
               std::to_string(e.pid) + " has no MID1: no in-plane stiffness)";
  }
  return "";
}

} // namespace

Eigen::VectorXd staticLoad(const Model& model, const DofMap& dofs, int sid) {
  auto add = [&](int set, double factor, Eigen::VectorXd& f) {
    bool found = false;
    for (const StaticLoad& l : model.staticLoads) {
      if (l.sid != set) continue;
      found = true;
      // The basic vector into the grid's CD axes: components 1-3 (FORCE) or 4-6 (MOMENT).
      const Vec3 v = model.displacementAxes(l.grid).transpose() * l.vector;
      const int c0 = l.kind == StaticLoad::Kind::Force ? 1 : 4;
      for (int k = 0; k < 3; ++k) f[dofs.index(l.grid, c0 + k)] += factor * v[k];
    }
    return found;
  };
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs.size());
  if (const auto c = model.loadCombinations.find(sid); c != model.loadCombinations.end()) {
    for (const auto& [si, li] : c->second.terms) add(li, c->second.scale * si, f);
  } else if (!add(sid, 1.0, f)) {
    throw DeckError(SourceLocation{model.source, 0},
                    "load set " + std::to_string(sid) + " has no FORCE, MOMENT or LOAD card");
  }
  return f;
}

PrestressState recoverPrestress(const Model& model, const DofMap& dofs, const Eigen::VectorXd& u) {
  PrestressState s;
  s.axial = axialForces(model, dofs, u); // checks the size of u
  for (const auto& [id, e] : model.membranes) {
    const Eigen::VectorXd ue = detail::gather(model, dofs, e.grids, u);
    s.membrane[id] = detail::checked(e.loc, e.cardName(), id, [&, &e = e] { // clang 14: no binding
      return membraneStressResultants(positions(model, e), membraneSection(model, e.pid), ue);
    });
  }
  return s;
}

SparseMatrix geometricStiffness(const Model& model, const DofMap& dofs, const PrestressState& s) {
  SparseMatrix kg = geometricStiffness(model, dofs, s.axial);
  detail::Triplets t;
  for (const auto& [id, n] : s.membrane) {
    const auto e = model.membranes.find(id);
    if (e == model.membranes.end())
      throw std::invalid_argument("geometric stiffness: element " + std::to_string(id) +
                                  " is not a CTRIA3 or CQUAD4");
    const Eigen::MatrixXd k = detail::checked(e->second.loc, e->second.cardName(), id, [&, &n = n] {
      return membraneGeometricStiffness(positions(model, e->second), n);
    });
    detail::scatter(model, dofs, e->second.grids, k, t);
  }
  SparseMatrix m(dofs.size(), dofs.size());
  m.setFromTriplets(t.begin(), t.end());
  return kg + m;
}

StaticPrestress solveStaticPrestress(const Model& model, const StructuralMatrices& g,
                                     const ConstrainedSystem& a, int loadSet) {
  const bool fromDeck = model.prestressLoad && model.prestressLoad->sid == loadSet;
  auto fail = [&](const std::string& what) -> DeckError {
    if (fromDeck) return DeckError(model.prestressLoad->loc, "PRESTAT", loadSet, what);
    return DeckError(SourceLocation{model.source, 0},
                     "static prestress (load set " + std::to_string(loadSet) + "): " + what);
  };
  StaticPrestress out;
  out.loadSet = loadSet;
  try {
    out.load = staticLoad(model, g.dofs, loadSet);
  } catch (const DeckError&) {
    throw fail("load set " + std::to_string(loadSet) + " has no FORCE, MOMENT or LOAD card");
  }
  const Eigen::VectorXd fa = a.T.transpose() * out.load;
  const SparseMatrix A = a.KG.nonZeros() > 0 ? SparseMatrix(a.K + a.KG) : a.K;
  const Eigen::Index n = A.rows();

  // Rows with neither stiffness nor K_G: held at zero if unloaded (Nastran's static AUTOSPC).
  Eigen::VectorXd rowMax = Eigen::VectorXd::Zero(n);
  for (Eigen::Index j = 0; j < A.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(A, j); it; ++it)
      rowMax[it.row()] = std::max(rowMax[it.row()], std::abs(it.value()));
  const double tol = 1e-12 * (n > 0 ? rowMax.maxCoeff() : 0.0);
  const double fmax = fa.size() > 0 ? fa.cwiseAbs().maxCoeff() : 0.0;
  std::vector<int> kept;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (rowMax[i] > tol) {
      kept.push_back(static_cast<int>(i));
    } else if (std::abs(fa[i]) > 1e-14 * fmax) {
      const Dof d = a.dofs[static_cast<size_t>(i)];
      throw fail(toString(d) + " is loaded but has no stiffness" + noMid1Hint(model, d.grid));
    }
  }
  out.heldDofs = static_cast<int>(n) - static_cast<int>(kept.size());
  std::vector<Eigen::Triplet<double>> pt;
  for (size_t c = 0; c < kept.size(); ++c) pt.emplace_back(kept[c], static_cast<int>(c), 1.0);
  SparseMatrix P(n, static_cast<Eigen::Index>(kept.size()));
  P.setFromTriplets(pt.begin(), pt.end());
  const SparseMatrix Af = SparseMatrix(P.transpose()) * A * P;

  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt(Af);
  static const std::string mechanism = ": a mechanism, or a free body that no SPC holds";
  if (ldlt.info() != Eigen::Success) // an exact zero pivot
    throw fail("K + K_G is singular (a zero pivot in its factor)" + mechanism);
  // Each pivot against its diagonal (in the factor's order): ~0 singular, < 0 indefinite.
  const Eigen::VectorXd D = ldlt.vectorD();
  const auto& inv = ldlt.permutationPinv().indices();
  for (Eigen::Index k = 0; k < D.size(); ++k) {
    const int i = inv[k];
    const double diag = Af.coeff(i, i); // <= 0 on a non-zero row: indefinite
    const double ratio = diag > 0 ? D[k] / diag : -1.0;
    if (ratio > 1e-10) continue;
    const Dof d = a.dofs[static_cast<size_t>(kept[static_cast<size_t>(i)])];
    std::ostringstream msg;
    msg << "K + K_G is " << (ratio < -1e-10 ? "indefinite" : "singular") << " at " << toString(d)
        << " (pivot " << ratio << " of its diagonal)" << noMid1Hint(model, d.grid)
        << (ratio < -1e-10 ? ": a given preload (PRELOAD, MEMTENS) past buckling" : mechanism);
    throw fail(msg.str());
  }
  const Eigen::VectorXd ua = P * Eigen::VectorXd(ldlt.solve(P.transpose() * fa));
  out.displacement = a.T * ua;
  out.forces = recoverPrestress(model, g.dofs, out.displacement);
  out.KG = geometricStiffness(model, g.dofs, out.forces);
  return out;
}

std::string describe(const StaticPrestress& s) {
  std::ostringstream o;
  o << "static prestress from load set " << s.loadSet << " (" << s.heldDofs
    << " unloaded DOFs without stiffness held)";
  if (!s.forces.axial.empty()) {
    double tension = 0, compression = 0;
    for (const auto& [id, n] : s.forces.axial) {
      tension = std::max(tension, n);
      compression = std::max(compression, -n);
    }
    o << "; axial force: tension up to " << tension << ", compression up to " << compression;
  }
  if (!s.forces.membrane.empty()) {
    Eigen::Array3d lo = Eigen::Array3d::Constant(INFINITY), hi = -lo;
    for (const auto& [id, points] : s.forces.membrane)
      for (const MembranePrestress& p : points) {
        const Eigen::Array3d v(p.nx, p.ny, p.nxy);
        lo = lo.min(v);
        hi = hi.max(v);
      }
    o << "; membranes (element frames): Nx " << lo[0] << " to " << hi[0] << ", Ny " << lo[1]
      << " to " << hi[1] << ", Nxy " << lo[2] << " to " << hi[2];
  }
  return o.str();
}

std::optional<StaticPrestress> addStaticPrestress(const Model& model, std::optional<int> loadSet,
                                                  StructuralMatrices& g, ConstrainedSystem& a) {
  if (!loadSet && model.prestressLoad) loadSet = model.prestressLoad->sid;
  if (!loadSet) return std::nullopt;
  StaticPrestress s = solveStaticPrestress(model, g, a, *loadSet);
  g.KG += s.KG;
  a.KG += SparseMatrix(SparseMatrix(a.T.transpose()) * s.KG * a.T);
  return s;
}

} // namespace flexdyn::fem
