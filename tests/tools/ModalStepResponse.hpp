#pragma once
// The exact response of an undamped FE model to a unit step force, by superposition of every
// mode of its a-set (massless DOFs condensed statically, a dense eigen-solution): an
// independent reference, exact in time, for the direct transient and the synthesis.
//
// For a cut (a set of a-set rows) the inertial sum s^T M a(t) is
//   V(t) = sum_k c_k cos(w_k t),   c_k = (s^T M phi_k)(phi_k^T f)   (rigid modes: w_k = 0),
// and sum_k c_k = s^T f (zero when the load is not at the cut's rows).
#include "fem/ConstrainedSystem.hpp"
#include "fem/DeckReader.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexdyn::test {

class ModalStepResponse {
public:
  /// Every mode of `deck` (a-set), a unit step at `load`, the inertial sum over the rows `cut`.
  ModalStepResponse(const std::string& deck, fem::Dof load, const std::vector<fem::Dof>& cut) {
    const fem::Model model = fem::readDeck(deck);
    const fem::ConstrainedSystem a = fem::applyConstraints(model, fem::assemble(model));
    const Eigen::MatrixXd K(a.K), M(a.M);
    std::vector<Eigen::Index> m, z; // DOFs with mass, massless DOFs
    for (Eigen::Index i = 0; i < M.rows(); ++i)
      (M.row(i).cwiseAbs().maxCoeff() > 0.0 ? m : z).push_back(i);
    const Eigen::MatrixXd Kmm = K(m, m), Kmz = K(m, z), Kzz = K(z, z), Mmm = M(m, m);
    const Eigen::LDLT<Eigen::MatrixXd> Kzz_f(Kzz);
    Eigen::MatrixXd Kc = Kmm - Kmz * Kzz_f.solve(Kmz.transpose()); // exact for massless DOFs
    Kc = 0.5 * (Kc + Kc.transpose());
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kc, Mmm);
    if (es.info() != Eigen::Success)
      throw std::runtime_error(deck + ": dense eigen-solution failed");
    const Eigen::MatrixXd& phi = es.eigenvectors(); // M_mm-normalised

    Eigen::VectorXd f = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m.size()));
    Eigen::VectorXd s = f;
    f(position(a, m, load)) = 1.0;
    for (const fem::Dof& d : cut) s(position(a, m, d)) = 1.0;
    const double lmax = es.eigenvalues().maxCoeff();
    omega_.resize(phi.cols());
    c_.resize(phi.cols());
    const Eigen::VectorXd sM = Mmm * s; // M symmetric: s^T M phi = (M s)^T phi
    for (Eigen::Index k = 0; k < phi.cols(); ++k) {
      const double l = es.eigenvalues()(k);
      rigid_ += l < 1e-10 * lmax ? 1 : 0;
      omega_(k) = l < 1e-10 * lmax ? 0.0 : std::sqrt(l);
      c_(k) = sM.dot(phi.col(k)) * phi.col(k).dot(f);
    }
  }

  Eigen::Index modes() const { return omega_.size(); }
  Eigen::Index rigidModes() const { return rigid_; }
  double omega(Eigen::Index k) const { return omega_(k); }
  double coefficient(Eigen::Index k) const { return c_(k); }
  /// The elastic modes a step at the load excites and the cut sees (|c_k| above round-off).
  std::vector<Eigen::Index> respondingElasticModes() const {
    std::vector<Eigen::Index> r;
    const double cmax = c_.cwiseAbs().maxCoeff();
    for (Eigen::Index k = rigid_; k < modes(); ++k)
      if (std::abs(c_(k)) > 1e-9 * cmax) r.push_back(k);
    return r;
  }

  /// s^T M a(t) with the rigid modes and the elastic modes `kept` (all of them: the exact V(t));
  /// the modal acceleration method of a truncated modal model (the report's eq. 33).
  double byAcceleration(double t, const std::vector<Eigen::Index>& kept) const {
    double v = 0.0;
    for (Eigen::Index k = 0; k < rigid_; ++k) v += c_(k);
    for (Eigen::Index k : kept) v += c_(k) * std::cos(omega_(k) * t);
    return v;
  }
  double exact(double t) const {
    double v = 0.0;
    for (Eigen::Index k = 0; k < modes(); ++k) v += c_(k) * std::cos(omega_(k) * t);
    return v;
  }
  /// The same load from the kept modes' deflections, -sum_k w_k^2 (s^T M phi_k) xi_k(t) with
  /// xi_k = (phi_k^T f)(1 - cos w_k t) / w_k^2: the modal displacement method.
  double byDisplacement(double t, const std::vector<Eigen::Index>& kept) const {
    double v = 0.0;
    for (Eigen::Index k : kept) v -= c_(k) * (1.0 - std::cos(omega_(k) * t));
    return v;
  }

private:
  static Eigen::Index position(const fem::ConstrainedSystem& a, const std::vector<Eigen::Index>& m,
                               fem::Dof d) {
    const auto it = std::find(a.dofs.begin(), a.dofs.end(), d);
    if (it == a.dofs.end()) throw std::runtime_error(fem::toString(d) + " is not in the a-set");
    const auto i = std::find(m.begin(), m.end(), it - a.dofs.begin());
    if (i == m.end()) throw std::runtime_error(fem::toString(d) + " carries no mass");
    return i - m.begin();
  }

  Eigen::VectorXd omega_, c_;
  Eigen::Index rigid_ = 0;
};

} // namespace flexdyn::test
