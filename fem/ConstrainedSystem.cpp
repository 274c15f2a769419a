#include "fem/ConstrainedSystem.hpp"

#include "fem/CrossProductMatrix.hpp"
#include "fem/DeckError.hpp"

#include <functional>
#include <map>

namespace flexdyn::fem {
namespace {

using Row = std::map<int, double>; // g-set index -> coefficient

using Mat6 = Eigen::Matrix<double, 6, 6>;

Mat6 dofAxes(const Model& model, int grid) { // u_basic = T u_global at one grid
  Mat6 T = Mat6::Zero();
  const Mat3 R = model.displacementAxes(grid);
  T.topLeftCorner<3, 3>() = R;
  T.bottomRightCorner<3, 3>() = R;
  return T;
}

struct RigidRows {
  std::map<int, Row> rows; // dependent g-index -> row over g-set
  std::map<int, const RigidElement*> owner;
};

/// u_m = u_n + theta_n x (x_m - x_n), theta_m = theta_n (basic), rotated to the CD systems.
RigidRows rigidRows(const Model& model, const DofMap& dofs) {
  RigidRows out;
  for (const auto& [id, r] : model.rigids) {
    const Grid& gn = model.grids.at(r.independent);
    const Mat6 Tn = dofAxes(model, r.independent);
    for (int m : r.dependents) {
      Mat6 link = Mat6::Identity();
      link.topRightCorner<3, 3>() = -skew(model.grids.at(m).position - gn.position);
      const Mat6 G = dofAxes(model, m).transpose() * link * Tn;
      for (char ch : r.components) {
        const int c = ch - '0';
        const int idx = dofs.index(m, c);
        if (auto it = out.owner.find(idx); it != out.owner.end())
          throw DeckError(r.loc, "RBE2", id,
                          toString({m, c}) + " is already dependent on RBE2 " +
                              std::to_string(it->second->id));
        Row row;
        for (int k = 0; k < 6; ++k)
          if (G(c - 1, k) != 0.0) row[dofs.index(r.independent, k + 1)] = G(c - 1, k);
        out.rows[idx] = std::move(row);
        out.owner[idx] = &r;
      }
    }
  }
  return out;
}

/// Substitutes dependent DOFs that appear on right-hand sides (chained RBE2s).
void resolveChains(RigidRows& rr, const DofMap& dofs) {
  enum class State { Open, Done };
  std::map<int, State> state;
  std::function<const Row&(int)> resolve = [&](int idx) -> const Row& {
    auto [it, inserted] = state.try_emplace(idx, State::Open);
    if (!inserted) {
      if (it->second == State::Open) {
        const RigidElement& r = *rr.owner.at(idx);
        throw DeckError(r.loc, "RBE2", r.id,
                        "rigid elements form a loop through " + toString(dofs.dof(idx)));
      }
      return rr.rows.at(idx);
    }
    Row resolved;
    for (const auto& [j, a] : rr.rows.at(idx)) {
      if (rr.rows.count(j)) {
        for (const auto& [k, b] : resolve(j))
          resolved[k] += a * b;
      } else {
        resolved[j] += a;
      }
    }
    rr.rows[idx] = std::move(resolved);
    state[idx] = State::Done;
    return rr.rows.at(idx);
  };
  for (const auto& [idx, row] : rr.rows)
    resolve(idx);
}

SparseMatrix congruence(const SparseMatrix& T, const SparseMatrix& A) {
  return SparseMatrix(T.transpose() * A * T);
}

} // namespace

ConstrainedSystem applyConstraints(const Model& model, const StructuralMatrices& g,
                                   const ConstraintOptions& options) {
  const DofMap& dofs = g.dofs;
  const int n = dofs.size();
  const SourceLocation deck{model.source, 0};

  RigidRows rigid = rigidRows(model, dofs);
  resolveChains(rigid, dofs);

  std::vector<bool> fixed(n, false);
  auto constrain = [&](int grid, const std::string& comps, const SourceLocation& loc,
                       const std::string& card, int id) {
    for (char ch : comps) {
      const int idx = dofs.index(grid, ch - '0');
      if (auto it = rigid.owner.find(idx); it != rigid.owner.end())
        throw DeckError(loc, card, id,
                        toString({grid, ch - '0'}) + " is dependent on RBE2 " +
                            std::to_string(it->second->id) +
                            "; constrain its independent grid instead");
      fixed[idx] = true;
    }
  };

  for (const auto& [id, grid] : model.grids)
    if (!grid.ps.empty()) constrain(id, grid.ps, grid.loc, "GRID", id);

  const std::optional<int> set = options.spcSet ? options.spcSet : model.caseControl.spc;
  if (set) {
    bool found = false;
    for (const SpcEntry& s : model.spcs) {
      if (s.sid != *set) continue;
      found = true;
      constrain(s.grid, s.components, s.loc, "SPC", s.sid);
    }
    if (!found) throw DeckError(deck, "SPC set " + std::to_string(*set) + " does not exist");
  }
  for (int grid : options.clampedGrids) {
    if (!model.grids.count(grid))
      throw DeckError(deck, "interface grid " + std::to_string(grid) + " does not exist");
    constrain(grid, "123456", deck, "GRID", grid);
  }

  // Columns of T: every DOF that is neither dependent nor constrained.
  ConstrainedSystem out;
  std::vector<int> column(n, -1);
  for (int i = 0; i < n; ++i) {
    if (rigid.rows.count(i)) {
      out.dependent.push_back(dofs.dof(i));
    } else if (fixed[i]) {
      out.constrained.push_back(dofs.dof(i));
    } else {
      column[i] = static_cast<int>(out.dofs.size());
      out.dofs.push_back(dofs.dof(i));
    }
  }

  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    if (column[i] >= 0) t.emplace_back(i, column[i], 1.0);
    if (auto it = rigid.rows.find(i); it != rigid.rows.end())
      for (const auto& [j, a] : it->second)
        if (column[j] >= 0 && a != 0.0) t.emplace_back(i, column[j], a); // constrained: 0
  }
  out.T.resize(n, static_cast<int>(out.dofs.size()));
  out.T.setFromTriplets(t.begin(), t.end());
  out.K = congruence(out.T, g.K);
  out.M = congruence(out.T, g.M);
  out.KG = congruence(out.T, g.KG);

  if (!model.params.autospc) return out;

  // AUTOSPC: DOFs with neither stiffness nor mass (K and M are PSD, so a zero diagonal
  // means a zero row and column).
  const Eigen::VectorXd dk = out.K.diagonal().cwiseAbs(), dm = out.M.diagonal().cwiseAbs();
  const double tk = 1e-12 * (dk.size() ? dk.maxCoeff() : 0.0);
  const double tm = 1e-12 * (dm.size() ? dm.maxCoeff() : 0.0);
  std::vector<Eigen::Triplet<double>> keep;
  std::vector<Dof> kept;
  for (int j = 0; j < static_cast<int>(out.dofs.size()); ++j) {
    if (dk[j] <= tk && dm[j] <= tm) {
      out.autoSpc.push_back(out.dofs[j]);
    } else {
      keep.emplace_back(j, static_cast<int>(kept.size()), 1.0);
      kept.push_back(out.dofs[j]);
    }
  }
  if (out.autoSpc.empty()) return out;
  SparseMatrix P(static_cast<int>(out.dofs.size()), static_cast<int>(kept.size()));
  P.setFromTriplets(keep.begin(), keep.end());
  out.dofs = std::move(kept);
  out.T = out.T * P;
  out.K = congruence(P, out.K);
  out.M = congruence(P, out.M);
  out.KG = congruence(P, out.KG);
  return out;
}

} // namespace flexdyn::fem
