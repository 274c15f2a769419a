#include "solve/CoupledSystem.hpp"

#include "synth/ModalInvariants.hpp"
#include "synth/StationBoundary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace flexdyn::solve {

namespace {

/// First moment sum m r of a rigid block [m I, -S~; S~, I].
Eigen::Vector3d firstMoment(const Matrix6d& M) {
  return {M(5, 1), M(3, 2), M(4, 0)};
}

/// e~_a applied to the translations and rotations of every grid of `Psi`'s rows.
Eigen::MatrixXd crossShapes(const synth::ComponentModes& c, const Eigen::MatrixXd& Psi, int a) {
  std::map<std::pair<std::int64_t, int>, Eigen::Index> row;
  for (std::size_t k = 0; k < c.dofs.size(); ++k)
    row[{c.dofs[k].grid, c.dofs[k].component}] = static_cast<Eigen::Index>(k);
  const Eigen::Matrix3d E = skew(Eigen::Vector3d::Unit(a));
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(Psi.rows(), Psi.cols());
  for (std::size_t k = 0; k < c.dofs.size(); ++k) {
    const int comp = c.dofs[k].component, base = comp <= 3 ? 1 : 4, i = comp - base;
    for (int j = 0; j < 3; ++j) {
      if (E(i, j) == 0.0) continue;
      const auto it = row.find({c.dofs[k].grid, base + j});
      if (it != row.end()) out.row(static_cast<Eigen::Index>(k)) += E(i, j) * Psi.row(it->second);
    }
  }
  return out;
}

/// Psi^T f of the d'Alembert load of the undeformed positions per b_j b_k (columns xx yy zz xy
/// yz zx, synth::geometricLoadNames() 6..11) from the nodal mass matrix: translations
/// -W_j W_k rho (symmetrised, rho from `point`), rotations zero. Exact for a lumped mass and for
/// the linear axial interpolation of straight members; the stored invariants' loads (element
/// mass interpolation, CONM2 offsets) are used instead when the component has them.
Eigen::MatrixXd nodalCentrifugalLoads(const synth::ComponentModes& c, const Eigen::MatrixXd& Psi,
                                      const Eigen::Vector3d& point) {
  std::map<std::int64_t, Eigen::Index> node;
  for (std::size_t i = 0; i < c.nodes.id.size(); ++i)
    node[c.nodes.id[i]] = static_cast<Eigen::Index>(i);
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(Psi.rows(), 6);
  for (std::size_t k = 0; k < c.dofs.size(); ++k) {
    const int comp = c.dofs[k].component;
    if (comp > 3) continue;
    const Eigen::Vector3d rho = c.nodes.xyz.row(node.at(c.dofs[k].grid)).transpose() - point;
    for (int q = 0; q < 6; ++q) {
      const int j = q < 3 ? q : q - 3, l = q < 3 ? q : (q - 2) % 3;
      const Eigen::Matrix3d Wj = skew(Eigen::Vector3d::Unit(j)),
                            Wl = skew(Eigen::Vector3d::Unit(l));
      const Eigen::Vector3d w =
          q < 3 ? Eigen::Vector3d(-Wj * Wj * rho) : Eigen::Vector3d(-(Wj * Wl + Wl * Wj) * rho);
      V(static_cast<Eigen::Index>(k), q) = w[comp - 1];
    }
  }
  return Psi.transpose() * (c.mass * V);
}

/// Rows and columns `modes` of m.
Eigen::MatrixXd retained(const Eigen::MatrixXd& m, const std::vector<std::int64_t>& modes) {
  const auto n = static_cast<Eigen::Index>(modes.size());
  Eigen::MatrixXd out(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      out(i, j) = m(modes[static_cast<std::size_t>(i)], modes[static_cast<std::size_t>(j)]);
  return out;
}

} // namespace

Eigen::Matrix3d CoupledSystem::attitude(const double* y) {
  Eigen::Quaterniond q(y[3], y[4], y[5], y[6]);
  q.normalize();
  return q.toRotationMatrix(); // eq. 4: X_N = C_0 X_S
}

CoupledSystem::CoupledSystem(synth::StationModel station, std::vector<AppendageInput> appendages,
                             std::vector<StationForce> forces,
                             std::vector<std::vector<ForceHistory>> hinge, CoupledOptions options)
    : stationName_(station.name), stationModes_(station.modes),
      motionDependent_(options.motionDependentTerms), spinStiffening_(options.spinStiffening) {
  if (spinStiffening_ && !motionDependent_)
    throw CoupledSystemError("spin stiffening needs the motion-dependent terms "
                             "(include_motion_dependent_terms = true)");
  for (int a = 0; a < 6; ++a)
    locked_[static_cast<std::size_t>(a)] = !station.rigidDofs[static_cast<std::size_t>(a)];
  const synth::ComponentModes* sc = station.component.get();
  stationComponent_ = station.component; // stationPoint() reads it from here on
  ns_ = sc ? static_cast<Eigen::Index>(station.modes.size()) : 0;
  S_ = 6 + ns_;
  if (sc) {
    if (const auto problem = synth::stationBoundaryProblem(*sc, station.rigidDofs))
      throw CoupledSystemError("station " + station.name + ": " + *problem);
    const BodyInvariants si = bodyInvariants(*sc, Eigen::Vector3d::Zero(), station.modes);
    Mst_ = si.Mz;
    const ModalProperties mp = modalProperties(*sc, station.modes, si);
    ModalProperties m = mp;
    if (options.stationDamping) {
      if (options.stationDamping->size() != ns_)
        throw CoupledSystemError("station " + station.name + ": damping has " +
                                 std::to_string(options.stationDamping->size()) + " values for " +
                                 std::to_string(ns_) + " modes");
      m.damping = *options.stationDamping;
    }
    Ks_ = m.stiffness();
    Ds_ = m.viscous();
  } else {
    Mst_ = synth::rigidMassAboutOrigin(station.rigid);
    Ks_.resize(0);
    Ds_.resize(0);
  }
  totalMass_ = Mst_(0, 0);

  if (hinge.size() > appendages.size())
    throw CoupledSystemError("more hinge-torque lists than appendages");
  Eigen::Index offset = S_;
  for (std::size_t j = 0; j < appendages.size(); ++j) {
    AppendageInput& in = appendages[j];
    const synth::AppendageModel& a = in.model;
    const std::string who = "appendage " + a.name;
    if (!a.component) throw CoupledSystemError(who + ": no component");
    const synth::ComponentModes& c = *a.component;
    if (c.boundary != synth::Boundary::Cantilever || !c.interfaceGrid)
      throw CoupledSystemError(who + ": component " + c.name +
                               " must have cantilever modes with an interface grid");
    if (in.hingeAxes.size() > 3) throw CoupledSystemError(who + ": at most 3 hinge axes");
    Part p;
    p.name = a.name;
    p.modes = a.modes;
    p.n = static_cast<Eigen::Index>(a.modes.size());
    p.nh = static_cast<Eigen::Index>(in.hingeAxes.size());
    for (const Eigen::Vector3d& ax : in.hingeAxes) {
      if (!(ax.norm() > 1e-12)) throw CoupledSystemError(who + ": zero-length hinge axis");
      p.axes.push_back(ax.normalized());
    }
    p.hU = offset;
    p.mU = offset + p.nh;
    offset += p.nh + p.n;
    p.Csj = a.orientation;
    if ((p.Csj.transpose() * p.Csj - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
        p.Csj.determinant() < 0)
      throw CoupledSystemError(who + ": orientation is not a rotation");

    const StationPoint attach = stationPoint(a.attachGrid, a.attachPoint, who + " attachment");
    p.h = attach.position;
    const Eigen::MatrixXd& P = attach.shapes;
    p.B = Eigen::MatrixXd::Zero(6, S_); // y = [I, -h~, Phi_t; 0, I, Phi_r] [v; omega; xi_s']
    p.B.topLeftCorner<3, 3>().setIdentity();
    p.B.block<3, 3>(0, 3) = -skew(p.h);
    p.B.block<3, 3>(3, 3).setIdentity();
    p.B.rightCols(ns_) = P;

    const Eigen::Vector3d iface = synth::gridPosition(c, *c.interfaceGrid);
    p.inv = bodyInvariants(c, iface, a.modes);
    p.Mrr = p.inv.Mz.topLeftCorner<6, 6>();
    p.Lm = p.inv.Mz.bottomLeftCorner(p.n, 6);
    ModalProperties mp = modalProperties(c, a.modes, p.inv);
    if (in.damping) {
      if (in.damping->size() != p.n)
        throw CoupledSystemError(who + ": damping has " + std::to_string(in.damping->size()) +
                                 " values for " + std::to_string(p.n) + " modes");
      mp.damping = *in.damping;
    }
    p.K = mp.stiffness();
    p.D = mp.viscous();
    totalMass_ += p.Mrr(0, 0);

    for (const SectionCut& cut : in.cuts) {
      try {
        p.cutPoint.push_back(synth::gridPosition(c, cut.grid) - iface);
        p.cutInv.push_back(partInvariants(c, iface, a.modes, cut.outboard));
      } catch (const std::invalid_argument& e) {
        throw CoupledSystemError(who + ": cut " + cut.name + ": " + e.what());
      }
    }
    p.cuts = in.cuts;
    if (j < hinge.size()) {
      if (static_cast<Eigen::Index>(hinge[j].size()) > p.nh)
        throw CoupledSystemError(who + ": " + std::to_string(hinge[j].size()) +
                                 " hinge torques for " + std::to_string(p.nh) + " hinge axes");
      p.torque = hinge[j];
    }
    p.torque.resize(static_cast<std::size_t>(p.nh));

    const synth::GeometricStiffness* gs = c.geometricStiffness ? &*c.geometricStiffness : nullptr;
    if (spinStiffening_ && !gs)
      throw CoupledSystemError(who + ": component " + c.name +
                               " has no geometric stiffness invariants, which spin stiffening "
                               "needs (flexdyn modes computes them for a cantilever unless "
                               "--no-geometric-stiffness)");
    if (gs && (gs->point - iface).norm() > 1e-9 * (1.0 + iface.norm()))
      throw CoupledSystemError(who + ": component " + c.name +
                               ": the geometric stiffness invariants are not about the "
                               "interface grid");
    if (motionDependent_ && p.n > 0) {
      Eigen::MatrixXd Psi(c.shapes.rows(), p.n);
      for (Eigen::Index k = 0; k < p.n; ++k)
        Psi.col(k) = c.shapes.col(a.modes[static_cast<std::size_t>(k)]);
      std::array<Eigen::MatrixXd, 3> EP;
      for (int ax = 0; ax < 3; ++ax) EP[static_cast<std::size_t>(ax)] = crossShapes(c, Psi, ax);
      for (int ax = 0; ax < 3; ++ax)
        p.gyro.push_back(Psi.transpose() * (c.mass * EP[static_cast<std::size_t>(ax)]));
      const Eigen::MatrixXd D = synth::rigidBodyVectors(c.dofs, c.nodes, iface);
      p.momentum = firstOrderMomentum(c, c.mass, Psi, EP, D);
      for (const SectionCut& cut : in.cuts)
        p.cutMomentum.push_back(firstOrderMomentum(c, partMass(c, cut.outboard), Psi, EP, D));
      for (int ax = 0; ax < 3; ++ax)
        for (int bx = 0; bx < 3; ++bx) // sum m Psi^T e~_a e~_b Psi = -(e~_a Psi)^T M (e~_b Psi)
          p.centrifugal.push_back(-EP[static_cast<std::size_t>(ax)].transpose() *
                                  (c.mass * EP[static_cast<std::size_t>(bx)]));
      p.fc.resize(p.n, 6);
      if (gs) {
        for (Eigen::Index k = 0; k < p.n; ++k)
          p.fc.row(k) = gs->modalLoads.row(a.modes[static_cast<std::size_t>(k)]).segment<6>(6);
      } else {
        p.fc = nodalCentrifugalLoads(c, Psi, iface);
      }
      if (spinStiffening_)
        for (const Eigen::MatrixXd& k : gs->invariants) p.kg.push_back(retained(k, a.modes));
      if (spinStiffening_)
        for (const Eigen::MatrixXd& r : gs->reactions) {
          Eigen::MatrixXd kept(6, p.n);
          for (Eigen::Index k = 0; k < p.n; ++k)
            kept.col(k) = r.col(a.modes[static_cast<std::size_t>(k)]);
          p.kgReaction.push_back(kept);
        }
      p.kgXi = Eigen::VectorXd::Zero(p.n);
    }

    p.A = p.Csj;
    p.g.setZero();
    p.Omega.setZero();
    p.Gdot.setZero();
    p.W.resize(6, S_);
    p.X.resize(6, S_);
    p.Y.resize(p.n, S_);
    p.z.setZero();
    p.p.setZero();
    p.zdv.setZero();
    parts_.push_back(std::move(p));
  }
  nu_ = offset;
  nq_ = nu_ + 1;

  for (StationForce& f : forces) {
    Force F;
    const StationPoint at = stationPoint(f.grid, f.point, "force");
    F.h = at.position;
    F.P = at.shapes;
    F.spec = std::move(f);
    forces_.push_back(std::move(F));
  }

  // Constant part of M: the station and every fixed appendage (Figure 3 blocks).
  Mfixed_ = Eigen::MatrixXd::Zero(nu_, nu_);
  Mfixed_.topLeftCorner(S_, S_) = Mst_;
  for (Part& p : parts_) {
    Mfixed_.block(p.mU, p.mU, p.n, p.n) = p.inv.Mz.bottomRightCorner(p.n, p.n);
    if (p.nh == 0) addAppendageMass(p, Mfixed_);
  }
  M_ = Mfixed_;
  F_ = Eigen::MatrixXd::Identity(nu_, nu_);
  llt_.emplace(F_);
  uS_ = Eigen::VectorXd::Zero(nu_);
  rhs_ = Eigen::VectorXd::Zero(nu_);
  udS_ = Eigen::VectorXd::Zero(nu_);
  rows3_ = Eigen::MatrixXd::Zero(3, nu_);
  control_ = Eigen::VectorXd::Zero(nu_);
  holding_ = heldR_ = Eigen::VectorXd::Zero(0);
  C0_.setIdentity();
  lowRank_ = setUpLowRank();
}

StationPoint CoupledSystem::stationPoint(std::optional<std::int64_t> grid,
                                         const Eigen::Vector3d& point,
                                         const std::string& who) const {
  StationPoint at;
  if (!grid) {
    if (ns_ > 0) throw CoupledSystemError(who + " on a flexible station must be at a grid");
    at.position = point;
    at.shapes = Eigen::MatrixXd::Zero(6, 0);
    return at;
  }
  const std::string g = " at grid " + std::to_string(*grid);
  if (!stationComponent_)
    throw CoupledSystemError(who + g + ": the station is rigid (give a point)");
  try {
    at.position = synth::gridPosition(*stationComponent_, *grid);
  } catch (const std::invalid_argument&) {
    throw CoupledSystemError(who + g + ": grid is not in the station");
  }
  at.shapes = gridModeShapes(*stationComponent_, *grid, stationModes_);
  return at;
}

void CoupledSystem::addWrench(const StationPoint& at, const Eigen::Vector3d& f,
                              const Eigen::Vector3d& m, Eigen::VectorXd& g) {
  g.head<3>() += f;
  g.segment<3>(3) += at.position.cross(f) + m;
  const Eigen::Index ns = at.shapes.cols();
  if (ns > 0)
    g.segment(6, ns).noalias() +=
        at.shapes.topRows<3>().transpose() * f + at.shapes.bottomRows<3>().transpose() * m;
}

void CoupledSystem::holdHinge(std::size_t j, Eigen::Index k, bool held) {
  const Part& p = parts_.at(j);
  if (k < 0 || k >= p.nh)
    throw CoupledSystemError("appendage " + p.name + ": no hinge axis " + std::to_string(k + 1));
  const Eigen::Index i = p.hU + k;
  const auto at = std::lower_bound(held_.begin(), held_.end(), i);
  const bool was = at != held_.end() && *at == i;
  if (was == held) return;
  if (held)
    held_.insert(at, i);
  else
    held_.erase(at);
  const auto m = static_cast<Eigen::Index>(held_.size());
  heldY_ = Eigen::MatrixXd::Zero(nu_, m);
  heldA_ = Eigen::MatrixXd::Identity(m, m);
  holding_ = heldR_ = Eigen::VectorXd::Zero(m);
  heldE_ = heldU_ = Eigen::VectorXd::Zero(nu_);
  heldLlt_.reset();
  if (m > 0) heldLlt_.emplace(heldA_);
}

bool CoupledSystem::hingeHeld(std::size_t j, Eigen::Index k) const {
  const Eigen::Index i = parts_.at(j).hU + k;
  return std::binary_search(held_.begin(), held_.end(), i);
}

double CoupledSystem::holdingTorque(std::size_t j, Eigen::Index k) const {
  const Eigen::Index i = parts_.at(j).hU + k;
  const auto at = std::lower_bound(held_.begin(), held_.end(), i);
  return at != held_.end() && *at == i ? holding_[at - held_.begin()] : 0.0;
}

void CoupledSystem::restoreHoldingTorque(std::size_t j, Eigen::Index k, double torque) {
  const Eigen::Index i = parts_.at(j).hU + k;
  const auto at = std::lower_bound(held_.begin(), held_.end(), i);
  if (at == held_.end() || *at != i)
    throw CoupledSystemError("appendage " + parts_[j].name + ": hinge axis " +
                             std::to_string(k + 1) + " is not held");
  holding_[at - held_.begin()] = torque;
}

std::string CoupledSystem::speedName(Eigen::Index i) const {
  if (i < 6) return "station " + stationName_ + " " + synth::rigidDofName(static_cast<int>(i));
  if (i < 6 + ns_)
    return "station " + stationName_ + " mode " +
           std::to_string(stationModes_[static_cast<std::size_t>(i - 6)]);
  for (const Part& p : parts_) {
    if (i >= p.hU && i < p.hU + p.nh) return p.name + " hinge " + std::to_string(i - p.hU + 1);
    if (i >= p.mU && i < p.mU + p.n)
      return p.name + " mode " + std::to_string(p.modes[static_cast<std::size_t>(i - p.mU)]);
  }
  return "speed " + std::to_string(i);
}

bool CoupledSystem::setUpLowRank() {
  nw_ = 0;
  for (Part& p : parts_) {
    if (p.nh == 0) continue;
    p.wRow = nw_;
    p.nw = 6 + p.nh + p.n;
    nw_ += p.nw;
    p.Q = Eigen::MatrixXd::Zero(p.nw, p.nw);
  }
  const Eigen::VectorXd y0 = restState();
  prepare(y0.data(), false); // M_ = M(0); F_ = its locked form, factored in place
  // Finite inputs whose products overflow (m |r|^2 beyond 1e308) leave M with inf or NaN.
  if (!M_.allFinite())
    throw CoupledSystemError("the system mass matrix is not finite: an attach point, a CG, a mass "
                             "or an inertia is far out of scale");
  if (!factored_) return false;
  McFull_ = M_;
  McInv_ = llt_->solve(Eigen::MatrixXd::Identity(nu_, nu_));
  McInv_ = 0.5 * (McInv_ + McInv_.transpose()).eval();
  // The mass a speed keeps when every other one moves freely, 1 / (M^-1)_ii, against M_ii: a
  // coordinate with none (a massless centre's rotation once the appendages' modes are complete)
  // is an infinite frequency, which no integrator follows.
  for (Eigen::Index i = 0; i < nu_; ++i) {
    if (i < 6 && locked_[static_cast<std::size_t>(i)]) continue;
    const double kept = 1.0 / (McInv_(i, i) * M_(i, i));
    if (!(kept > 1e-9)) {
      char ratio[32];
      std::snprintf(ratio, sizeof ratio, "%.1e", kept);
      throw CoupledSystemError(speedName(i) + " has almost no mass of its own (" + ratio +
                               " of M_ii once the others move): an infinite frequency; lock it, "
                               "give the station inertia, or keep fewer modes");
    }
  }
  factored_ = false;
  Efull_ = Eigen::MatrixXd::Zero(nw_, nu_);
  for (Part& p : parts_) {
    if (p.nh == 0) continue;
    Efull_.block(p.wRow, 0, 6, S_) = p.B;
    for (Eigen::Index k = 0; k < p.nh; ++k) Efull_(p.wRow + 6 + k, p.hU + k) = 1.0;
    for (Eigen::Index i = 0; i < p.n; ++i) Efull_(p.wRow + 6 + p.nh + i, p.mU + i) = 1.0;
    hingeBlock(p);
    p.Q0 = p.Q;
  }
  E_ = Efull_;
  for (int a = 0; a < 6; ++a)
    if (locked_[static_cast<std::size_t>(a)]) E_.col(a).setZero();
  H_ = McInv_ * E_.transpose();
  C_ = E_ * H_;
  dQ_ = Eigen::MatrixXd::Zero(nw_, nw_);
  Cap_ = capFormed_ = Eigen::MatrixXd::Identity(nw_, nw_);
  if (nw_ > 0) capLu_.emplace(Cap_);
  wv_ = Eigen::VectorXd::Zero(nw_);
  sv_ = Eigen::VectorXd::Zero(nw_);
  capT_ = Eigen::VectorXd::Zero(nw_);
  capR_ = Eigen::VectorXd::Zero(nw_);
  capFactored_ = false;
  return true;
}

void CoupledSystem::hingeBlock(Part& p) const {
  // z_J = T w_J with w_J = [B u_S; theta'; xi'] (constant E_J) and T = [R^T, [0; G], 0; 0, 0, I],
  // R = diag(A, A), so Z^T Mz Z = E^T Q E with Q = T^T Mz T, formed here by 3 x 3 blocks:
  //   Q_ww = R Mrr R^T, Q_wh = R Mrr [0; G], Q_hh = G^T Mrr_rr G, Q_wn = R Lm^T, Q_hn = G^T Lm_r^T,
  //   Q_nn = the generalized masses (constant).
  const Eigen::Matrix3d& A = p.A;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      p.Q.block<3, 3>(3 * i, 3 * j).noalias() = A * p.Mrr.block<3, 3>(3 * i, 3 * j) * A.transpose();
  const auto G = p.g.leftCols(p.nh);
  const Eigen::Index h = 6, n0 = 6 + p.nh;
  for (int i = 0; i < 2; ++i) {
    const Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 3> MG =
        p.Mrr.block<3, 3>(3 * i, 3) * G; // Mrr [0; G], rows of block i
    p.Q.block(3 * i, h, 3, p.nh).noalias() = A * MG;
  }
  p.Q.block(h, 0, p.nh, 6) = p.Q.block(0, h, 6, p.nh).transpose();
  p.Q.block(h, h, p.nh, p.nh).noalias() = G.transpose() * (p.Mrr.block<3, 3>(3, 3) * G);
  if (p.n > 0) {
    p.Q.block(0, n0, 3, p.n).noalias() = A * p.Lm.leftCols<3>().transpose();
    p.Q.block(3, n0, 3, p.n).noalias() = A * p.Lm.rightCols<3>().transpose();
    p.Q.block(h, n0, p.nh, p.n).noalias() = G.transpose() * p.Lm.rightCols<3>().transpose();
    p.Q.block(n0, 0, p.n, n0) = p.Q.block(0, n0, n0, p.n).transpose();
    p.Q.bottomRightCorner(p.n, p.n) = p.inv.Mz.bottomRightCorner(p.n, p.n);
  }
}

EvaluationStatus CoupledSystem::prepareLowRank(const double* y, bool allowFrozen) {
  kinematicsAll(y);
  if (nw_ == 0) return EvaluationStatus::Ok; // M is constant
  if (allowFrozen && frozen_ && capFactored_) return EvaluationStatus::Ok;
  for (Part& p : parts_) {
    if (p.nh == 0) continue;
    hingeBlock(p);
    dQ_.block(p.wRow, p.wRow, p.nw, p.nw) = p.Q - p.Q0;
  }
  if (!capFactored_ || capStale_) return factorCapacitance();
  return EvaluationStatus::Ok;
}

EvaluationStatus CoupledSystem::factorCapacitance() {
  for (const Part& p : parts_) // rows of part J: dQ_J C(rows J, :)
    if (p.nh > 0)
      Cap_.middleRows(p.wRow, p.nw).noalias() =
          dQ_.block(p.wRow, p.wRow, p.nw, p.nw) * C_.middleRows(p.wRow, p.nw);
  Cap_.diagonal().array() += 1.0;
  capFormed_ = Cap_;
  return luCapacitance();
}

EvaluationStatus CoupledSystem::luCapacitance() {
  capLu_->compute(Cap_);
  capStale_ = false;
  // det M(theta) = det M_c det(I + dQ C): a vanishing pivot is a singular mass matrix.
  const auto piv = capLu_->matrixLU().diagonal().cwiseAbs();
  const double lo = piv.minCoeff(), hi = piv.maxCoeff();
  capFactored_ = std::isfinite(hi) && lo > 1e-12 * hi;
  return capFactored_ ? EvaluationStatus::Ok : EvaluationStatus::SingularMass;
}

std::size_t CoupledSystem::factorStateSize() const {
  return lowRank_ && nw_ > 0 ? 2 + static_cast<std::size_t>(nw_ * nw_) : 0;
}

void CoupledSystem::saveFactor(std::vector<double>& out) const {
  if (factorStateSize() == 0) return;
  out.push_back(capFactored_ ? 1 : 0);
  out.push_back(capStale_ ? 1 : 0);
  out.insert(out.end(), capFormed_.data(), capFormed_.data() + capFormed_.size());
}

void CoupledSystem::restoreFactor(const double* at) {
  if (factorStateSize() == 0) return;
  const bool factored = at[0] != 0, stale = at[1] != 0;
  std::copy(at + 2, at + 2 + capFormed_.size(), capFormed_.data());
  if (!capFormed_.allFinite()) throw CoupledSystemError("the saved mass factor is not finite");
  Cap_ = capFormed_;
  if (luCapacitance() != EvaluationStatus::Ok && factored)
    throw CoupledSystemError("the saved mass factor is singular");
  capFactored_ = factored; // never factored: the next evaluation factors, as the saved run's
  capStale_ = stale;
}

EvaluationStatus CoupledSystem::solveCapacitance(const Eigen::VectorXd& s, Eigen::VectorXd& x) {
  // (I + dQ C) x = s with the factor of a nearby configuration and iterative refinement: each
  // correction contracts the residual by about the relative change of dQ since the factor, so a
  // start within 1e-4 reaches round-off (1e-13) in three; refinement that contracts slowly, or
  // a start farther off, renews the factor at once (a second correction renews it at the next
  // evaluation: the configuration is drifting away from the factor's).
  x = capLu_->solve(s);
  double previous = 0;
  for (int k = 0;; ++k) {
    capT_.noalias() = C_ * x;
    applyBlocks(capT_, capR_);
    capR_ += x; // (I + dQ C) x
    const double scale = std::max(s.norm(), capR_.norm());
    capR_ = s - capR_;
    const double r = capR_.norm();
    if (r <= 1e-13 * scale) return EvaluationStatus::Ok;
    if (k == 3 || (k == 0 && r > 1e-4 * scale) || (k > 0 && r > 0.01 * previous)) {
      const EvaluationStatus st = factorCapacitance();
      if (st == EvaluationStatus::Ok) x = capLu_->solve(s);
      return st;
    }
    if (k >= 1) capStale_ = true;
    previous = r;
    capT_ = capLu_->solve(capR_);
    x += capT_;
  }
}

void CoupledSystem::applyE(const Eigen::VectorXd& x, Eigen::VectorXd& w) const {
  for (const Part& p : parts_) // w_J = [B_J x_S; x_theta; x_xi]
    if (p.nh > 0) {
      w.segment<6>(p.wRow).noalias() = p.B.lazyProduct(x.head(S_));
      w.segment(p.wRow + 6, p.nh) = x.segment(p.hU, p.nh);
      w.segment(p.wRow + 6 + p.nh, p.n) = x.segment(p.mU, p.n);
    }
}

void CoupledSystem::applyBlocks(const Eigen::VectorXd& w, Eigen::VectorXd& s) const {
  for (const Part& p : parts_)
    if (p.nh > 0)
      s.segment(p.wRow, p.nw).noalias() =
          dQ_.block(p.wRow, p.wRow, p.nw, p.nw).lazyProduct(w.segment(p.wRow, p.nw));
}

Eigen::VectorXd CoupledSystem::restState() const {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(stateSize());
  y[3] = 1.0;
  return y;
}

void CoupledSystem::kinematics(Part& p, const double* q, const double* u) {
  const Eigen::Map<const Eigen::VectorXd> ust(u, S_);
  if (p.nh > 0) {
    const double* th = q + p.hU + 1;
    const double* thd = u + p.hU;
    Eigen::Matrix3d R[3];
    for (Eigen::Index k = 0; k < p.nh; ++k)
      R[k] = Eigen::AngleAxisd(th[k], p.axes[static_cast<std::size_t>(k)]).toRotationMatrix();
    // C_J(theta) = R(a1, th1) R(a2, th2) R(a3, th3); g_k = (R_k+1 ... R_n)^T a_k, so that
    // A' = A (G theta')~ and dA/dth_k = A g_k~.
    Eigen::Matrix3d Q = Eigen::Matrix3d::Identity();
    for (Eigen::Index k = p.nh - 1; k >= 0; --k) {
      p.g.col(k) = Q.transpose() * p.axes[static_cast<std::size_t>(k)];
      Q = R[k] * Q;
    }
    p.A = p.Csj * Q;
    p.Omega.setZero();
    p.Gdot.setZero();
    for (Eigen::Index k = 0; k < p.nh; ++k) {
      p.Omega += p.g.col(k) * thd[k];
      for (Eigen::Index j = 0; j < k; ++j) // dg_j/dth_k = g_j x g_k (k > j)
        p.Gdot += p.g.col(j).cross(p.g.col(k)) * (thd[j] * thd[k]);
    }
  }
  p.z = interfaceMotion(p, ust); // [a0; b0]
  const Eigen::Vector3d a0 = p.z.head<3>(), b0 = p.z.tail<3>();
  p.z.tail<3>() += p.Omega; // b = A^T(omega + Phi_r xi_s') + G theta'
  p.p.noalias() = p.Mrr * p.z;
  if (p.n > 0)
    p.p.noalias() += p.Lm.transpose().lazyProduct(Eigen::Map<const Eigen::VectorXd>(u + p.mU, p.n));
  p.zdv.head<3>() = -p.Omega.cross(a0); // (Z' u)_ab: d(A^T)/dt = -Omega~ A^T
  p.zdv.tail<3>() = -p.Omega.cross(b0) + p.Gdot;
}

Vector6d CoupledSystem::interfaceMotion(const Part& p,
                                        const Eigen::Ref<const Eigen::VectorXd>& x) const {
  const Vector6d bx = p.B.lazyProduct(x.head(S_)); // W x = diag(A^T, A^T) B x
  Vector6d w;
  w.head<3>().noalias() = p.A.transpose() * bx.head<3>();
  w.tail<3>().noalias() = p.A.transpose() * bx.tail<3>();
  return w;
}

void CoupledSystem::addAppendageMass(const Part& p, Eigen::MatrixXd& M) const {
  // M += Z^T Mz Z with Z = [A^T B, [0; G], 0; 0, 0, I] (station, hinge, modal columns).
  Eigen::MatrixXd& W = const_cast<Eigen::MatrixXd&>(p.W);
  Eigen::MatrixXd& X = const_cast<Eigen::MatrixXd&>(p.X);
  Eigen::MatrixXd& Y = const_cast<Eigen::MatrixXd&>(p.Y);
  W.topRows(3).noalias() = p.A.transpose() * p.B.topRows(3);
  W.bottomRows(3).noalias() = p.A.transpose() * p.B.bottomRows(3);
  X.noalias() = p.Mrr.lazyProduct(p.W);
  M.topLeftCorner(S_, S_).noalias() += p.W.transpose().lazyProduct(X);
  if (p.n > 0) {
    Y.noalias() = p.Lm.lazyProduct(p.W); // eq. 30: modal force and moment coefficients
    M.block(p.mU, 0, p.n, S_) += Y;
    M.block(0, p.mU, S_, p.n) += Y.transpose();
  }
  for (Eigen::Index k = 0; k < p.nh; ++k) {
    const Vector6d col = p.Mrr.rightCols<3>() * p.g.col(k); // Mz [0; g_k]
    const Eigen::Index r = p.hU + k;
    for (Eigen::Index i = 0; i < S_; ++i) {
      const double v = p.W.col(i).dot(col);
      M(r, i) += v;
      M(i, r) += v;
    }
    for (Eigen::Index l = 0; l < p.nh; ++l) M(r, p.hU + l) += p.g.col(l).dot(col.tail<3>());
    for (Eigen::Index i = 0; i < p.n; ++i) {
      const double v = p.Lm.row(i).tail<3>().dot(p.g.col(k));
      M(r, p.mU + i) += v;
      M(p.mU + i, r) += v;
    }
  }
}

void CoupledSystem::kinematicsAll(const double* y) {
  const double* u = y + nq_;
  C0_ = attitude(y);
  uS_ = Eigen::Map<const Eigen::VectorXd>(u, nu_);
  uS_.head<3>() = C0_.transpose() * Eigen::Vector3d(u[0], u[1], u[2]); // v_S = C_0^T v_o
  for (Part& p : parts_) // a fixed part's z, p enter only the loads and [G], [B]
    if (p.nh > 0 || motionDependent_ || loadKinematics_) kinematics(p, y, uS_.data());
}

void CoupledSystem::buildMass() {
  M_ = Mfixed_;
  for (const Part& p : parts_)
    if (p.nh > 0) addAppendageMass(p, M_);
}

EvaluationStatus CoupledSystem::prepare(const double* y, bool allowFrozen) {
  kinematicsAll(y);
  if (allowFrozen && frozen_ && factored_) return EvaluationStatus::Ok;
  buildMass();
  F_ = M_;
  for (int a = 0; a < 6; ++a)
    if (locked_[static_cast<std::size_t>(a)]) { // a retained-DOF mask: the speed stays zero
      F_.row(a).setZero();
      F_.col(a).setZero();
      F_(a, a) = 1.0;
    }
  llt_->compute(F_);
  factored_ = llt_->info() == Eigen::Success;
  return factored_ ? EvaluationStatus::Ok : EvaluationStatus::SingularMass;
}

EvaluationStatus CoupledSystem::evaluate(double t, const double* y) {
  const EvaluationStatus st = lowRank_ ? prepareLowRank(y, true) : prepare(y, true);
  if (st != EvaluationStatus::Ok) return st;
  const double* q = y;
  const Eigen::Vector3d v = uS_.head<3>(), w = uS_.segment<3>(3);
  // The rigid rows of the generalized momenta dT/du = (M_c + E^T dQ E) u (all f_vel needs).
  Vector6d pr;
  if (lowRank_) {
    pr.noalias() = McFull_.topRows<6>() * uS_;
    if (nw_ > 0) {
      applyE(uS_, wv_);
      applyBlocks(wv_, sv_);
      pr.noalias() += Efull_.leftCols<6>().transpose() * sv_;
    }
  } else {
    pr.noalias() = M_.topRows<6>() * uS_;
  }
  rhs_.setZero(); // becomes f_ext + f_control - f_vel - K q - D u

  // Rigid rows (Boltzmann-Hamel, eq. 1-2): omega x p_v and omega x p_w + v x p_v.
  rhs_.head<3>() -= w.cross(pr.head<3>());
  rhs_.segment<3>(3) -= w.cross(pr.tail<3>()) + v.cross(pr.head<3>());

  for (Part& p : parts_) {
    const Eigen::Vector3d f = p.p.head<3>(), tau = p.p.tail<3>();
    if (p.nh > 0) { // f_vel = M'u - dT/dtheta from the hinge motion (eq. 3, Figure 5)
      const Vector6d wab = p.Mrr * p.zdv;
      Vector6d s = wab;
      s.head<3>() += p.Omega.cross(f);
      s.tail<3>() += p.Omega.cross(tau);
      Vector6d Rs; // W^T s = B^T diag(A, A) s
      Rs.head<3>().noalias() = p.A * s.head<3>();
      Rs.tail<3>().noalias() = p.A * s.tail<3>();
      rhs_.head(S_).noalias() -= p.B.transpose().lazyProduct(Rs);
      const Eigen::Vector3d a0 = p.z.head<3>(), b0 = p.z.tail<3>() - p.Omega;
      const double* thd = uS_.data() + p.hU;
      for (Eigen::Index k = 0; k < p.nh; ++k) {
        const Eigen::Vector3d gk = p.g.col(k);
        double fv = gk.dot(wab.tail<3>());
        for (Eigen::Index j = k + 1; j < p.nh; ++j) fv += gk.cross(p.g.col(j)).dot(tau) * thd[j];
        double dT = -gk.dot(a0.cross(f) + b0.cross(tau));
        for (Eigen::Index j = 0; j < k; ++j) dT += p.g.col(j).cross(gk).dot(tau) * thd[j];
        rhs_[p.hU + k] -= fv - dT;
        rhs_[p.hU + k] += p.torque[static_cast<std::size_t>(k)](t); // drive on the appendage
      }
      if (p.n > 0) rhs_.segment(p.mU, p.n).noalias() -= p.Lm.lazyProduct(p.zdv);
    }
    if (p.n > 0) {
      const Eigen::Map<const Eigen::VectorXd> xi(q + p.mU + 1, p.n);
      const auto xid = uS_.segment(p.mU, p.n);
      auto r = rhs_.segment(p.mU, p.n);
      r.array() -= p.K.array() * xi.array() + p.D.array() * xid.array(); // eq. 12
      if (motionDependent_) { // eq. 12: [B] xi' = 2 S(b) xi', [G] xi = C(b) xi
        const Eigen::Vector3d b = p.z.tail<3>();
        for (int a = 0; a < 3; ++a) {
          r.noalias() -= (2.0 * b[a]) * p.gyro[static_cast<std::size_t>(a)].lazyProduct(xid);
          for (int c = 0; c < 3; ++c)
            r.noalias() -=
                (b[a] * b[c]) * p.centrifugal[static_cast<std::size_t>(3 * a + c)].lazyProduct(xi);
        }
        // The undeformed positions' inertial load: -Psi^T M (b~ a + b~ b~ rho).
        Vector6d bb;
        bb << b[0] * b[0], b[1] * b[1], b[2] * b[2], b[0] * b[1], b[1] * b[2], b[2] * b[0];
        r.noalias() += p.fc.lazyProduct(bb);
        r.noalias() -= p.Lm.leftCols<3>().lazyProduct(b.cross(Eigen::Vector3d(p.z.head<3>())));
        if (spinStiffening_) // centrifugal tension: sum b_j b_k K_hat_jk xi
          for (int k = 0; k < 6; ++k) {
            p.kgXi.noalias() = p.kg[static_cast<std::size_t>(6 + k)].lazyProduct(xi);
            r -= bb[k] * p.kgXi;
          }
      }
    }
  }
  if (ns_ > 0) { // eq. 13
    const Eigen::Map<const Eigen::VectorXd> xs(q + 7, ns_);
    rhs_.segment(6, ns_).array() -=
        Ks_.array() * xs.array() + Ds_.array() * uS_.segment(6, ns_).array();
  }
  for (const Force& F : forces_) { // resultant, h x F + T, Phi_t^T F + Phi_r^T T
    const double s = F.spec.history(t);
    if (s == 0.0) continue;
    Eigen::Vector3d f = s * F.spec.force, m = s * F.spec.torque;
    if (F.spec.inertialAxes) {
      f = C0_.transpose() * f;
      m = C0_.transpose() * m;
    }
    rhs_.head<3>() += f;
    rhs_.segment<3>(3) += F.h.cross(f) + m;
    if (ns_ > 0)
      rhs_.segment(6, ns_).noalias() +=
          F.P.topRows(3).transpose().lazyProduct(f) + F.P.bottomRows(3).transpose().lazyProduct(m);
  }
  rhs_ += control_;
  EvaluationStatus ss = solveAccelerations();
  if (ss != EvaluationStatus::Ok || !spinStiffening_) return ss;
  addAccelerationStiffening(y);
  return solveAccelerations();
}

void CoupledSystem::addAccelerationStiffening(const double* y) {
  for (Part& p : parts_) {
    if (p.n == 0) continue;
    // z' = Z u' + Z' u (as modalAcceleration); the origin's acceleration is a' + b x a.
    Vector6d zd = interfaceMotion(p, udS_);
    for (Eigen::Index k = 0; k < p.nh; ++k) zd.tail<3>() += p.g.col(k) * udS_[p.hU + k];
    zd += p.zdv;
    zd.head<3>() += p.z.tail<3>().cross(p.z.head<3>());
    const Eigen::Map<const Eigen::VectorXd> xi(y + p.mU + 1, p.n);
    auto r = rhs_.segment(p.mU, p.n);
    for (int k = 0; k < 6; ++k) {
      p.kgXi.noalias() = p.kg[static_cast<std::size_t>(k)].lazyProduct(xi);
      r -= zd[k] * p.kgXi;
    }
  }
}

EvaluationStatus CoupledSystem::solveMass(const Eigen::VectorXd& r, Eigen::VectorXd& out) {
  if (lowRank_) { // Woodbury: M^-1 r = z - H (I + dQ C)^-1 dQ E z, z = M_c^-1 r
    out.noalias() = McInv_ * r;
    if (nw_ > 0) {
      applyE(out, wv_); // = E z: its locked speeds are zero
      applyBlocks(wv_, sv_);
      const EvaluationStatus cs = solveCapacitance(sv_, wv_);
      if (cs != EvaluationStatus::Ok) return cs;
      out.noalias() -= H_ * wv_;
    }
  } else {
    out = r;
    llt_->solveInPlace(out);
  }
  return EvaluationStatus::Ok;
}

EvaluationStatus CoupledSystem::solveAccelerations() {
  for (int a = 0; a < 6; ++a)
    if (locked_[static_cast<std::size_t>(a)]) rhs_[a] = 0.0;
  EvaluationStatus st = solveMass(rhs_, udS_);
  if (st == EvaluationStatus::Ok && !held_.empty()) {
    // Held hinges: u' = M^-1 (r + E_h lambda) with E_h^T u' = 0, so
    // lambda = -(E_h^T M^-1 E_h)^-1 E_h^T M^-1 r, the hinges' constraint torques.
    const auto m = static_cast<Eigen::Index>(held_.size());
    for (Eigen::Index c = 0; c < m && st == EvaluationStatus::Ok; ++c) {
      heldE_.setZero();
      heldE_[held_[static_cast<std::size_t>(c)]] = 1.0;
      st = solveMass(heldE_, heldU_);
      heldY_.col(c) = heldU_;
    }
    if (st != EvaluationStatus::Ok) return st;
    for (Eigen::Index a = 0; a < m; ++a) {
      heldR_[a] = -udS_[held_[static_cast<std::size_t>(a)]];
      for (Eigen::Index b = 0; b < m; ++b)
        heldA_(a, b) = heldY_(held_[static_cast<std::size_t>(a)], b);
    }
    heldLlt_->compute(heldA_);
    if (heldLlt_->info() != Eigen::Success) return EvaluationStatus::SingularMass;
    holding_ = heldR_;
    heldLlt_->solveInPlace(holding_);
    udS_.noalias() += heldY_ * holding_;
  }
  if (st != EvaluationStatus::Ok) return st;
  if (!udS_.allFinite()) return EvaluationStatus::NonFinite;
  return EvaluationStatus::Ok;
}

EvaluationStatus CoupledSystem::derivatives(double t, const double* y, double* ydot) {
  const EvaluationStatus st = evaluate(t, y);
  if (st != EvaluationStatus::Ok) return st;
  const double* u = y + nq_;
  for (int i = 0; i < 3; ++i) ydot[i] = u[i];
  const double qw = y[3], qx = y[4], qy = y[5], qz = y[6];
  const double wx = uS_[3], wy = uS_[4], wz = uS_[5];
  ydot[3] = -0.5 * (qx * wx + qy * wy + qz * wz); // q' = 1/2 q (0, omega): eq. 7 as a quaternion
  ydot[4] = 0.5 * (qw * wx + qy * wz - qz * wy);
  ydot[5] = 0.5 * (qw * wy + qz * wx - qx * wz);
  ydot[6] = 0.5 * (qw * wz + qx * wy - qy * wx);
  for (Eigen::Index i = 6; i < nu_; ++i) ydot[i + 1] = u[i];
  const Eigen::Vector3d vd =
      C0_ * (udS_.head<3>() + uS_.segment<3>(3).cross(uS_.head<3>())); // v_o' in N
  double* ud = ydot + nq_;
  for (int i = 0; i < 3; ++i) ud[i] = vd[i];
  for (Eigen::Index i = 3; i < nu_; ++i) ud[i] = udS_[i];
  return EvaluationStatus::Ok;
}

CoupledSystem::FirstOrderMomentum
CoupledSystem::firstOrderMomentum(const synth::ComponentModes& c,
                                  const Eigen::SparseMatrix<double>& Mp, const Eigen::MatrixXd& Psi,
                                  const std::array<Eigen::MatrixXd, 3>& EP,
                                  const Eigen::MatrixXd& D) {
  FirstOrderMomentum m;
  for (int ax = 0; ax < 3; ++ax) // D^T M_p e~_a Psi
    m.cross[static_cast<std::size_t>(ax)] = D.transpose() * (Mp * EP[static_cast<std::size_t>(ax)]);
  const Eigen::MatrixXd MD = Mp * D;
  const Eigen::Index n = Psi.cols();
  m.arm = Eigen::MatrixXd::Zero(3, 6 * n);
  for (std::size_t i = 0; i < c.dofs.size(); ++i) { // translations of each grid, T1 first
    if (c.dofs[i].component != 1 || i + 2 >= c.dofs.size() ||
        c.dofs[i + 2].grid != c.dofs[i].grid || c.dofs[i + 2].component != 3)
      continue;
    const auto r = static_cast<Eigen::Index>(i);
    for (Eigen::Index k = 0; k < n; ++k)
      for (int col = 0; col < 6; ++col)
        m.arm.col(6 * k + col) +=
            Eigen::Vector3d(Psi.block<3, 1>(r, k)).cross(Eigen::Vector3d(MD.block<3, 1>(r, col)));
  }
  return m;
}

Wrench CoupledSystem::modalAcceleration(const Part& p, const BodyInvariants& inv,
                                        const FirstOrderMomentum* m, const double* y) const {
  // Figure 5: -(d/dt p + b x p) and -(d/dt tau + b x tau + a x f), p = Mz z, z' = Z u' + Z' u.
  const Matrix6d Mrr = inv.Mz.topLeftCorner<6, 6>();
  const auto Lt = inv.Mz.topRightCorner(6, p.n); // L^T; rows only for a part (partInvariants)
  Vector6d zd = interfaceMotion(p, udS_);
  for (Eigen::Index k = 0; k < p.nh; ++k) zd.tail<3>() += p.g.col(k) * udS_[p.hU + k];
  zd += p.zdv;
  Vector6d mom = Mrr * p.z;
  Vector6d E = Mrr * zd;
  if (p.n > 0) {
    const Eigen::Map<const Eigen::VectorXd> xid(y + nq_ + p.mU, p.n);
    mom.noalias() += Lt * xid;
    E.noalias() += Lt * udS_.segment(p.mU, p.n);
  }
  const Eigen::Vector3d a = p.z.head<3>(), b = p.z.tail<3>();
  if (motionDependent_ && p.n > 0 && m) {
    // Terms of first order in xi, consistent with [G] and [B] (docs/theory.md): the momentum of
    // b x w and the moment arm w of the rigid velocity, Delta = sum_a b_a X_a xi + [0; H(xi, z)],
    // and its rate d/dt Delta (body axes) from z' = zd and xi'.
    const Eigen::Map<const Eigen::VectorXd> xi(y + p.mU + 1, p.n), xid(y + nq_ + p.mU, p.n);
    Vector6d dp = Vector6d::Zero(), ddp = Vector6d::Zero();
    for (int ax = 0; ax < 3; ++ax) {
      const Eigen::MatrixXd& X = m->cross[static_cast<std::size_t>(ax)];
      dp.noalias() += b[ax] * (X * xi);
      ddp.noalias() += zd[3 + ax] * (X * xi) + b[ax] * (X * xid);
    }
    for (Eigen::Index k = 0; k < p.n; ++k) {
      const auto Hk = m->arm.middleCols(6 * k, 6);
      dp.tail<3>().noalias() += xi[k] * (Hk * p.z);
      ddp.tail<3>().noalias() += xid[k] * (Hk * p.z) + xi[k] * (Hk * zd);
    }
    mom += dp;
    E += ddp;
  }
  E.head<3>() += b.cross(mom.head<3>());
  E.tail<3>() += b.cross(mom.tail<3>()) + a.cross(mom.head<3>());
  return {-E.head<3>(), -E.tail<3>()};
}

EvaluationStatus CoupledSystem::snapshot(double t, const Eigen::VectorXd& y, Snapshot& out) {
  if (y.size() != stateSize()) throw CoupledSystemError("snapshot: state size");
  const bool wasFrozen = frozen_;
  frozen_ = false;
  loadKinematics_ = true;
  Eigen::VectorXd yd(stateSize());
  const EvaluationStatus st = derivatives(t, y.data(), yd.data());
  frozen_ = wasFrozen;
  loadKinematics_ = false;
  if (st != EvaluationStatus::Ok) return st;
  out.acceleration = yd.tail(nu_);
  out.modalAcceleration.clear();
  out.modalDisplacement.clear();
  out.sections.clear();
  out.sectionsModalDisplacement.clear();
  out.hingeTorques.clear();
  for (const Part& p : parts_) {
    const Wrench wA = modalAcceleration(p, p.inv, &p.momentum, y.data());
    out.modalAcceleration.push_back({p.A * wA.force, p.A * wA.moment});

    // Modal displacement: [F; T] = sum_k L_k (w_k^2 xi_k + g_k w_k xi_k'), appendage axes.
    Eigen::VectorXd c = Eigen::VectorXd::Zero(p.n);
    if (p.n > 0) {
      const Eigen::Map<const Eigen::VectorXd> xi(y.data() + p.mU + 1, p.n);
      const Eigen::Map<const Eigen::VectorXd> xid(y.data() + nq_ + p.mU, p.n);
      c = ((p.K.array() * xi.array() + p.D.array() * xid.array()) /
           p.inv.Mz.diagonal().tail(p.n).array())
              .matrix();
    }
    Vector6d e = p.Lm.transpose() * c;
    if (spinStiffening_ && p.n > 0 && !p.kgReaction.empty()) {
      // The centrifugal tension's part of the clamp reaction: sum_p lambda_p R_p xi, lambda as in
      // the modal rows (the frame's accelerations, then the products b_j b_k).
      const Eigen::Map<const Eigen::VectorXd> xi(y.data() + p.mU + 1, p.n);
      Vector6d zd = interfaceMotion(p, udS_);
      for (Eigen::Index k = 0; k < p.nh; ++k) zd.tail<3>() += p.g.col(k) * udS_[p.hU + k];
      zd += p.zdv;
      zd.head<3>() += p.z.tail<3>().cross(p.z.head<3>());
      const Eigen::Vector3d b = p.z.tail<3>();
      Vector6d bb;
      bb << b[0] * b[0], b[1] * b[1], b[2] * b[2], b[0] * b[1], b[1] * b[2], b[2] * b[0];
      for (int k = 0; k < 6; ++k)
        e += zd[k] * (p.kgReaction[static_cast<std::size_t>(k)] * xi) +
             bb[k] * (p.kgReaction[static_cast<std::size_t>(6 + k)] * xi);
    }
    Wrench md{p.A * e.head<3>(), p.A * e.tail<3>()};
    Eigen::VectorXd torques(p.nh);
    for (Eigen::Index k = 0; k < p.nh; ++k) // histories, drives and held hinges' constraints
      torques[k] = p.torque[static_cast<std::size_t>(k)](t) + control_[p.hU + k] +
                   holdingTorque(static_cast<std::size_t>(&p - parts_.data()), k);
    if (p.nh > 0) { // about the hinge axes the drive carries the moment: its reaction, -T_k
      Eigen::MatrixXd U(3, p.nh);
      for (Eigen::Index k = 0; k < p.nh; ++k) U.col(k) = p.A * p.g.col(k);
      const Eigen::MatrixXd Ginv = (U.transpose() * U).inverse();
      md.moment += -U * (Ginv * (U.transpose() * md.moment)) - U * (Ginv * torques);
    }
    out.modalDisplacement.push_back(md);
    out.hingeTorques.push_back(torques);

    // Sections: the same two formulas with the outboard part's invariants (its rows of M), the
    // moment moved to the cut point. Modal displacement: the internal load of each cantilever
    // mode at the cut, w_k^2 L_k^cut per unit xi_k (zero for the rigid motion).
    std::vector<Wrench> cuts, cutsMd;
    for (std::size_t k = 0; k < p.cutInv.size(); ++k) {
      const FirstOrderMomentum* m = k < p.cutMomentum.size() ? &p.cutMomentum[k] : nullptr;
      Wrench w = modalAcceleration(p, p.cutInv[k], m, y.data());
      w.moment -= p.cutPoint[k].cross(w.force);
      cuts.push_back(w);
      const Vector6d ec = p.cutInv[k].Mz.topRightCorner(6, p.n) * c;
      cutsMd.push_back({ec.head<3>(), ec.tail<3>() - p.cutPoint[k].cross(ec.head<3>())});
    }
    out.sections.push_back(std::move(cuts));
    out.sectionsModalDisplacement.push_back(std::move(cutsMd));
  }
  out.forces.clear();
  for (const Force& F : forces_) out.forces.push_back(appliedWrench(F.spec, t, C0_));
  return EvaluationStatus::Ok;
}

Wrench appliedWrench(const StationForce& f, double t, const Eigen::Matrix3d& C0) {
  const double s = f.history(t);
  Wrench w{s * f.force, s * f.torque};
  if (f.inertialAxes) {
    w.force = C0.transpose() * w.force;
    w.moment = C0.transpose() * w.moment;
  }
  return w;
}

Eigen::MatrixXd CoupledSystem::massMatrix(const Eigen::VectorXd& y) {
  if (y.size() != stateSize()) throw CoupledSystemError("massMatrix: state size");
  Eigen::MatrixXd out(nu_, nu_);
  massMatrix(y.data(), out);
  return out;
}

void CoupledSystem::massAt(const double* y) {
  kinematicsAll(y);
  buildMass();
  factored_ = false; // the direct path's factor no longer belongs to M_
}

void CoupledSystem::massMatrix(const double* y, Eigen::MatrixXd& out) {
  massAt(y);
  // u_S = T u with T = diag(C_0^T, I): T^T M T changes the v rows and columns only.
  out = M_;
  rows3_.noalias() = C0_ * M_.topRows<3>();
  out.topRows<3>() = rows3_;
  rows3_.noalias() = C0_ * out.leftCols<3>().transpose();
  out.leftCols<3>() = rows3_.transpose();
}

std::vector<double> CoupledSystem::forceJumps() const {
  return forceTimes(&ForceHistory::jumps);
}

std::vector<double> CoupledSystem::forceBreakpoints() const {
  return forceTimes(&ForceHistory::breakpoints);
}

std::vector<double> CoupledSystem::forceTimes(HistoryTimes of) const {
  std::vector<double> t;
  auto add = [&t, of](const ForceHistory& h) {
    const std::vector<double> j = (h.*of)();
    t.insert(t.end(), j.begin(), j.end());
  };
  for (const Force& F : forces_) add(F.spec.history);
  for (const Part& p : parts_)
    for (const ForceHistory& h : p.torque) add(h);
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

Eigen::VectorXd CoupledSystem::speedStiffness() const {
  Eigen::VectorXd k = Eigen::VectorXd::Zero(nu_);
  k.segment(6, ns_) = Ks_;
  for (const Part& p : parts_) k.segment(p.mU, p.n) = p.K;
  return k;
}

Eigen::VectorXd CoupledSystem::speedDamping() const {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(nu_);
  d.segment(6, ns_) = Ds_;
  for (const Part& p : parts_) d.segment(p.mU, p.n) = p.D;
  return d;
}

double CoupledSystem::energyOfMass(const Eigen::VectorXd& y) const {
  double e = 0.5 * uS_.dot(M_ * uS_);
  if (ns_ > 0) e += 0.5 * (Ks_.array() * y.segment(7, ns_).array().square()).sum();
  for (const Part& p : parts_)
    if (p.n > 0) e += 0.5 * (p.K.array() * y.segment(p.mU + 1, p.n).array().square()).sum();
  return e;
}

Eigen::Vector3d CoupledSystem::angularMomentumOfMass(const Eigen::VectorXd& y,
                                                     const Eigen::Vector3d& c) const {
  const Eigen::VectorXd p = M_ * uS_;
  const Eigen::Vector3d P = C0_ * p.head<3>();
  // Noether: about N's origin R_o x P + C_0 p_w; about c subtract c x P.
  return (y.head<3>() - c).cross(P) + C0_ * p.segment<3>(3);
}

double CoupledSystem::energy(const Eigen::VectorXd& y) {
  massAt(y.data());
  return energyOfMass(y);
}

Eigen::Vector3d CoupledSystem::linearMomentum(const Eigen::VectorXd& y) {
  massAt(y.data());
  return C0_ * (M_.topRows<3>() * uS_);
}

Eigen::Vector3d CoupledSystem::angularMomentum(const Eigen::VectorXd& y, const Eigen::Vector3d& c) {
  massAt(y.data());
  return angularMomentumOfMass(y, c);
}

CoupledSystem::Invariants CoupledSystem::invariants(const Eigen::VectorXd& y) {
  const Eigen::Vector3d c = centreOfMass(y);
  massAt(y.data());
  return {energyOfMass(y), C0_ * (M_.topRows<3>() * uS_), angularMomentumOfMass(y, c)};
}

Eigen::Vector3d CoupledSystem::centreOfMass(const Eigen::VectorXd& y) {
  kinematicsAll(y.data());
  Eigen::Vector3d s = firstMoment(Mst_.topLeftCorner<6, 6>());
  for (const Part& p : parts_) s += p.Mrr(0, 0) * p.h + p.A * firstMoment(p.Mrr);
  return y.head<3>() + C0_ * s / totalMass_;
}

} // namespace flexdyn::solve
