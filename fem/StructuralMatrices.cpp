#include "fem/StructuralMatrices.hpp"

#include "fem/DeckError.hpp"
#include "fem/detail/ElementData.hpp"
#include "fem/detail/ElementScatter.hpp"
#include "fem/elements/Bush.hpp"
#include "fem/elements/Membrane.hpp"
#include "fem/elements/PointMass.hpp"
#include "fem/elements/Shell.hpp"
#include "fem/elements/TensionedString.hpp"

#include <algorithm>
#include <stdexcept>
#include <tuple>

namespace flexdyn::fem {

std::string toString(const Dof& d) {
  if (d.component == 0) return "SPOINT " + std::to_string(d.grid);
  return "GRID " + std::to_string(d.grid) + " C" + std::to_string(d.component);
}

DofMap::DofMap(const Model& model) {
  gridIds_.reserve(model.grids.size());
  for (const auto& [id, g] : model.grids) gridIds_.push_back(id); // std::map: ascending
  scalarIds_.reserve(model.scalarPoints.size());
  for (const auto& [id, p] : model.scalarPoints) scalarIds_.push_back(id);
}

int DofMap::index(int point, int component) const {
  if (component == 0) {
    auto it = std::lower_bound(scalarIds_.begin(), scalarIds_.end(), point);
    if (it == scalarIds_.end() || *it != point)
      throw std::out_of_range("scalar point " + std::to_string(point) + " is not in the model");
    return gridDofCount() + static_cast<int>(it - scalarIds_.begin());
  }
  if (component < 1 || component > 6)
    throw std::out_of_range("component " + std::to_string(component) + " of point " +
                            std::to_string(point) + " is not 0..6");
  auto it = std::lower_bound(gridIds_.begin(), gridIds_.end(), point);
  if (it == gridIds_.end() || *it != point)
    throw std::out_of_range("grid " + std::to_string(point) + " is not in the model");
  return static_cast<int>(6 * (it - gridIds_.begin()) + component - 1);
}

namespace {

struct Accumulator {
  const Model& model;
  const DofMap& dofs;
  detail::Triplets k, m, kg;

  void add(const std::vector<int>& grids, const Eigen::MatrixXd& basic,
           detail::Triplets& out) const {
    detail::scatter(model, dofs, grids, basic, out);
  }

  void add(const std::vector<int>& grids, const ElementMatrices& e) {
    add(grids, e.stiffness, k);
    add(grids, e.mass, m);
    add(grids, e.geometricStiffness, kg);
  }
};

} // namespace

StructuralMatrices assemble(const Model& model) {
  DofMap dofs(model);
  Accumulator acc{model, dofs, {}, {}, {}};
  const MassFormulation massForm = detail::massFormulation(model);
  auto pos = [&](int g) -> const Vec3& { return model.grids.at(g).position; };

  detail::forEachLineElement(model, [&](const detail::LineElement& e) {
    acc.add({e.ga, e.gb}, detail::checked(*e.loc, e.card, e.id, [&] {
              return detail::lineMatrices(e, massForm, detail::preloadOf(model, e.id));
            }));
  });

  for (const auto& [id, e] : model.membranes) {
    const ShellSection section = shellSection(model, e.pid); // MID2 blank: the membrane
    MembranePrestress n; // MEMTENS of the PSHELL, else none
    if (const auto t = model.membraneTensions.find(e.pid); t != model.membraneTensions.end())
      n = {t->second.nx, t->second.ny, t->second.nxy};
    std::vector<Vec3> x;
    for (int g : e.grids) x.push_back(pos(g));
    acc.add(e.grids, detail::checked(e.loc, e.cardName(), id,
                                     [&] { return shellMatrices(x, section, n, massForm); }));
  }

  for (const auto& [id, b] : model.bushes) {
    const BushProperty& p = model.bushProperties.at(b.pid);
    ElementMatrices e = detail::checked(b.loc, "CBUSH", id, [&, &b = b] { // clang 14: no binding
      Mat3 axes;
      if (b.cid) {
        axes = detail::axesOf(model, *b.cid, pos(b.ga));
      } else if (b.gb != 0 && b.v) {
        axes = beamAxes(pos(b.ga), pos(b.gb), *b.v);
      } else {
        throw std::invalid_argument("element axes need CID, or GB with an orientation vector");
      }
      std::optional<Vec3> xb;
      if (b.gb != 0) xb = pos(b.gb);
      return bushMatrices(pos(b.ga), xb, p.k, axes);
    });
    acc.add(b.gb != 0 ? std::vector<int>{b.ga, b.gb} : std::vector<int>{b.ga}, e);
  }

  for (const auto& [id, c] : model.masses) {
    const detail::RigidMass r = detail::rigidMassInBasic(model, c);
    acc.add({c.grid}, Eigen::MatrixXd(pointMassMatrix(c.mass, r.offset, r.inertia)), acc.m);
  }
  for (const auto& [id, c] : model.generalMasses) // CONM1: its 6x6 from CID's axes to basic
    acc.add({c.grid}, Eigen::MatrixXd(generalMassMatrix(c.mass, detail::axesOf(model, c.cid, pos(c.grid)))),
            acc.m);

  // Scalar springs and dampers act between components of the grids' CD systems or scalar
  // points: value * [1 -1; -1 1] over their two DOFs (one when an end is grounded).
  auto scalarElement = [&](const auto& e, double value, detail::Triplets& out) {
    std::vector<std::pair<int, double>> terms;
    for (const auto& [p, c, sign] : {std::tuple{e.g1, e.c1, 1.0}, std::tuple{e.g2, e.c2, -1.0}}) {
      if (p == 0) continue; // grounded end
      try {
        terms.emplace_back(dofs.index(p, c), sign);
      } catch (const std::out_of_range& x) { // the cross reference checks this first
        throw DeckError(e.loc, e.cardName(), e.id, x.what());
      }
    }
    for (const auto& [i, si] : terms)
      for (const auto& [j, sj] : terms) out.emplace_back(i, j, value * si * sj);
  };
  for (const auto& [id, s] : model.springs)
    scalarElement(s, s.k ? *s.k : model.springProperties.at(s.pid).k, acc.k);
  detail::Triplets b;
  for (const auto& [id, d] : model.dampers)
    scalarElement(d, d.b ? *d.b : model.damperProperties.at(d.pid).b, b);
  for (const auto& [id, s] : model.scalarMasses) // CMASS1/2: m [1 -1; -1 1] on u1 - u2
    scalarElement(s, s.m ? *s.m : model.scalarMassProperties.at(s.pid).m, acc.m);

  const int n = dofs.size();
  StructuralMatrices out{dofs, SparseMatrix(n, n), SparseMatrix(n, n), SparseMatrix(n, n),
                         SparseMatrix(n, n)};
  out.K.setFromTriplets(acc.k.begin(), acc.k.end());
  out.M.setFromTriplets(acc.m.begin(), acc.m.end());
  out.KG.setFromTriplets(acc.kg.begin(), acc.kg.end());
  out.B.setFromTriplets(b.begin(), b.end());
  out.M *= model.params.wtmass; // PARAM,WTMASS scales the whole mass matrix
  return out;
}

SparseMatrix stringTensionStiffness(const Model& model, const DofMap& dofs) {
  const MassFormulation massForm = detail::massFormulation(model);
  detail::Triplets t;
  detail::forEachLineElement(model, [&](const detail::LineElement& e) {
    if (e.kind != detail::LineElement::Kind::String) return;
    // The string without EA and mass: its stiffness is the tension's alone.
    const ElementMatrices s = detail::checked(*e.loc, e.card, e.id, [&] {
      return stringMatrices(e.xa, e.xb, e.string.tension, 0.0, 0.0, massForm);
    });
    detail::scatter(model, dofs, {e.ga, e.gb}, s.stiffness, t);
  });
  SparseMatrix out(dofs.size(), dofs.size());
  out.setFromTriplets(t.begin(), t.end());
  return out;
}

} // namespace flexdyn::fem
