#include "fem/SpinMatrices.hpp"

#include "fem/DeckError.hpp"
#include "fem/detail/ElementData.hpp"
#include "fem/detail/ElementScatter.hpp"
#include "fem/elements/AxialForce.hpp"
#include "fem/elements/Membrane.hpp"
#include "fem/elements/SpinInertia.hpp"

#include <stdexcept>

namespace flexdyn::fem {

namespace {

using detail::LineElement;

LineInterpolation interpolationOf(const LineElement& e, MassFormulation form) {
  if (form == MassFormulation::Lumped) return LineInterpolation::Lumped;
  return e.kind == LineElement::Kind::Beam ? LineInterpolation::Beam : LineInterpolation::Linear;
}

SparseMatrix sparse(int n, const detail::Triplets& t) {
  SparseMatrix a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

} // namespace

Spin spinFromRforce(const Model& model, int sid) {
  const auto it = model.spinLoads.find(sid);
  if (it == model.spinLoads.end())
    throw DeckError(SourceLocation{model.source, 0},
                    "RFORCE set " + std::to_string(sid) + " does not exist");
  return {it->second.omega, it->second.point};
}

SpinMatrices assembleSpin(const Model& model, const DofMap& dofs, const Spin& spin) {
  if (!spin.omega.allFinite() || !spin.point.allFinite())
    throw std::invalid_argument("spin: angular velocity or axis point is not finite");
  const MassFormulation form = detail::massFormulation(model);
  detail::Triplets g, kc;
  Eigen::VectorXd load = Eigen::VectorXd::Zero(dofs.size());
  auto add = [&](const std::vector<int>& grids, const SpinTerms& t) {
    detail::scatter(model, dofs, grids, t.G, g);
    detail::scatter(model, dofs, grids, t.Kc, kc);
    detail::scatter(model, dofs, grids, t.load, load);
  };

  detail::forEachLineElement(model, [&](const LineElement& e) {
    add({e.ga, e.gb}, detail::checked(*e.loc, e.card, e.id, [&] {
          detail::lineMatrices(e, form, detail::preloadOf(model, e.id)); // assemble's checks
          return lineSpinTerms(e.xa, e.xb, e.massPerLength(), interpolationOf(e, form), spin.omega,
                               spin.point);
        }));
  });

  for (const auto& [id, e] : model.membranes) {
    std::vector<Vec3> x;
    for (int gid : e.grids) x.push_back(model.grids.at(gid).position);
    add(e.grids, detail::checked(e.loc, e.cardName(), id, [&, &e = e] { // clang 14: no binding
          return membraneSpinTerms(x, membraneSection(model, e.pid).massPerArea, form, spin.omega,
                                   spin.point);
        }));
  }

  // CONM1 and CMASS have no rigid-body geometry to spin (M holds them): refused, not dropped.
  for (const auto& [id, c] : model.generalMasses)
    throw DeckError(c.loc, "CONM1", id, "spin terms of a CONM1 are not modelled (use CONM2)");
  for (const auto& [id, s] : model.scalarMasses)
    throw DeckError(s.loc, s.cardName(), id, "spin terms of a scalar mass are not modelled");

  for (const auto& [id, c] : model.masses)
    add({c.grid}, detail::checked(c.loc, "CONM2", id, [&, &c = c] { // clang 14: no binding
          const detail::RigidMass r = detail::rigidMassInBasic(model, c);
          return rigidBodySpinTerms(c.mass, model.grids.at(c.grid).position, r.offset, r.inertia,
                                    spin.omega, spin.point);
        }));

  // PARAM,WTMASS scales every term of the kinetic energy, as it scales M.
  const double wt = model.params.wtmass;
  return {wt * sparse(dofs.size(), g), wt * sparse(dofs.size(), kc), wt * load};
}

std::map<int, double> axialForces(const Model& model, const DofMap& dofs,
                                  const Eigen::VectorXd& u) {
  if (u.size() != dofs.size())
    throw std::invalid_argument("axial forces: displacement has " + std::to_string(u.size()) +
                                " entries, the g-set " + std::to_string(dofs.size()));
  std::map<int, double> out;
  detail::forEachLineElement(model, [&](const LineElement& e) {
    const double EA = e.axialStiffness(); // a CSTRING without EA keeps its tension
    const Eigen::VectorXd q = detail::gather(model, dofs, {e.ga, e.gb}, u);
    out[e.id] = EA > 0.0
                    ? detail::checked(
                          *e.loc, e.card, e.id,
                          [&] { return axialForce(e.xa, e.xb, EA, q.head<3>(), q.segment<3>(6)); })
                    : 0.0;
  });
  return out;
}

SparseMatrix geometricStiffness(const Model& model, const DofMap& dofs,
                                const std::map<int, double>& axialForce) {
  const MassFormulation form = detail::massFormulation(model);
  detail::Triplets kg;
  size_t used = 0;
  detail::forEachLineElement(model, [&](const LineElement& e) {
    const auto it = axialForce.find(e.id);
    if (it == axialForce.end()) return;
    ++used;
    const Eigen::MatrixXd k = detail::checked(*e.loc, e.card, e.id, [&] {
      if (e.kind != LineElement::Kind::String)
        return detail::lineMatrices(e, form, it->second).geometricStiffness;
      // A tension change dT stiffens the string as a rod's preload does: dT/L (I - e e^T).
      return rodMatrices(e.xa, e.xb, RodSection{1.0, 0.0, 0.0}, form, it->second)
          .geometricStiffness;
    });
    detail::scatter(model, dofs, {e.ga, e.gb}, k, kg);
  });
  if (used != axialForce.size())
    for (const auto& [id, n] : axialForce)
      if (!model.beams.count(id) && !model.rods.count(id) && !model.strings.count(id))
        throw std::invalid_argument("geometric stiffness: element " + std::to_string(id) +
                                    " is not a bar, beam, rod or CSTRING");
  return sparse(dofs.size(), kg);
}

} // namespace flexdyn::fem
