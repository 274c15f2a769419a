#include "synth/LinearAssembly.hpp"

#include "fem/CrossProductMatrix.hpp"
#include "synth/ModalInvariants.hpp"
#include "synth/StationBoundary.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <set>

namespace flexdyn::synth {

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// D_r^T M D_r of a component about `point` (used when no modes are retained).
Matrix6d componentRigidMass(const ComponentModes& c, const Eigen::Vector3d& point) {
  const Eigen::MatrixXd D = rigidBodyVectors(c, point);
  return D.transpose() * (c.mass * D);
}

/// Every mode index is a stored, elastic mode, listed once.
void checkModes(const ComponentModes& c, const std::vector<std::int64_t>& modes,
                const std::string& who) {
  std::set<std::int64_t> seen;
  for (std::int64_t m : modes) {
    if (m < 0 || m >= c.shapes.cols())
      throw AssemblyError(who + ": mode " + std::to_string(m + 1) + " is not among the " +
                          std::to_string(c.shapes.cols()) + " modes of component " + c.name);
    if (!seen.insert(m).second)
      throw AssemblyError(who + ": mode " + std::to_string(m + 1) + " is listed twice");
    if (!isElasticMode(c, m))
      throw AssemblyError(who + ": mode " + std::to_string(m + 1) + " of component " + c.name +
                          " is a rigid-body (zero-frequency) mode; the station's rigid "
                          "coordinates carry those motions");
  }
}

Eigen::Vector3d positionOf(const ComponentModes& c, std::int64_t grid, const std::string& who) {
  try {
    return gridPosition(c, grid);
  } catch (const std::invalid_argument&) {
    throw AssemblyError(who + ": grid " + std::to_string(grid) + " is not in component " + c.name);
  }
}

void checkRotation(const Eigen::Matrix3d& C, const std::string& who) {
  const double orth = (C.transpose() * C - Eigen::Matrix3d::Identity()).norm();
  if (!C.allFinite() || orth > 1e-6 || C.determinant() < 0)
    throw AssemblyError(who + ": the orientation C_SJ is not a proper rotation (|C^T C - I| = " +
                        std::to_string(orth) + ", det = " + std::to_string(C.determinant()) + ")");
}

std::string modeLabel(const std::string& body, std::int64_t mode) {
  return body + ".mode" + std::to_string(mode + 1);
}

} // namespace

const char* rigidDofName(int axis) {
  static const char* names[] = {"tx", "ty", "tz", "rx", "ry", "rz"};
  if (axis < 0 || axis > 5) throw std::out_of_range("rigid axis must be 0..5");
  return names[axis];
}

Eigen::MatrixXd LinearAssembly::gridShapes(const ComponentModes& c, std::int64_t grid,
                                           const std::vector<std::int64_t>& modes) {
  positionOf(c, grid, "component " + c.name);
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(6, static_cast<Eigen::Index>(modes.size()));
  for (std::size_t k = 0; k < c.dofs.size(); ++k) {
    if (c.dofs[k].grid != grid || c.dofs[k].component < 1 || c.dofs[k].component > 6) continue;
    for (std::size_t j = 0; j < modes.size(); ++j)
      P(c.dofs[k].component - 1, static_cast<Eigen::Index>(j)) =
          c.shapes(static_cast<Eigen::Index>(k), modes[j]);
  }
  return P;
}

LinearAssembly::LinearAssembly(StationModel station, std::vector<AppendageModel> appendages)
    : station_(std::move(station)) {
  for (int a = 0; a < 6; ++a)
    if (station_.rigidDofs[static_cast<std::size_t>(a)]) rigidAxes_.push_back(a);
  const auto nx = static_cast<Eigen::Index>(rigidAxes_.size());
  Eigen::MatrixXd select = Eigen::MatrixXd::Zero(6, nx); // retained rigid columns of [t; theta]
  for (Eigen::Index k = 0; k < nx; ++k) select(rigidAxes_[static_cast<std::size_t>(k)], k) = 1.0;

  // Station: rigid mass about O_B, and its elastic modes (eq. 13).
  const ComponentModes* sc = station_.component.get();
  Matrix6d stationRigid;
  ModalInvariants stationInv;
  std::optional<Units> units;
  const std::string sWho = "station " + station_.name;
  if (sc) {
    if (const auto problem = stationBoundaryProblem(*sc, station_.rigidDofs))
      throw AssemblyError(sWho + ": " + *problem);
    checkModes(*sc, station_.modes, sWho);
    units = sc->units;
    nStation_ = static_cast<Eigen::Index>(station_.modes.size());
    if (nStation_ > 0) {
      stationInv = modalInvariants(*sc, Eigen::Vector3d::Zero(), station_.modes);
      stationRigid = stationInv.rigidMass;
    } else {
      stationRigid = componentRigidMass(*sc, Eigen::Vector3d::Zero());
    }
  } else {
    if (!station_.modes.empty())
      throw AssemblyError(sWho + ": a rigid station has no modes to retain");
    const RigidProperties& p = station_.rigid;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> ie(p.inertia);
    if (!(p.mass >= 0) || !p.cg.allFinite() || !p.inertia.allFinite() ||
        (p.inertia - p.inertia.transpose()).norm() > 1e-9 * (1 + p.inertia.norm()) ||
        ie.eigenvalues().minCoeff() < -1e-12 * (1 + p.inertia.norm()))
      throw AssemblyError(sWho + ": rigid properties need mass >= 0 and a symmetric, positive "
                                 "semi-definite inertia tensor");
    stationRigid = rigidMassAboutOrigin(p);
  }

  // Appendages: invariants about the interface, rotated by C_SJ and moved to O_B.
  Eigen::Index offset = nx + nStation_;
  for (AppendageModel& a : appendages) {
    const std::string who = "appendage " + a.name;
    if (!a.component) throw AssemblyError(who + ": no component");
    const ComponentModes& c = *a.component;
    if (c.boundary != Boundary::Cantilever || !c.interfaceGrid)
      throw AssemblyError(who + ": component " + c.name +
                          " must have cantilever modes with an interface grid (it is " +
                          std::string(toString(c.boundary)) + ")");
    if (units && c.units != *units)
      throw AssemblyError(who + ": component " + c.name + " is in units (" + c.units.length + ", " +
                          c.units.mass + ", " + c.units.time + ", " + c.units.force +
                          "), the station's are (" + units->length + ", " + units->mass + ", " +
                          units->time + ", " + units->force + ")");
    units = c.units;
    checkModes(c, a.modes, who);
    checkRotation(a.orientation, who);

    Part part;
    part.offset = offset;
    part.interface = positionOf(c, *c.interfaceGrid, who);
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(6, nStation_);
    if (a.attachGrid) {
      if (!sc)
        throw AssemblyError(who + ": attached at grid " + std::to_string(*a.attachGrid) +
                            " but the station is rigid (give a point)");
      part.h = positionOf(*sc, *a.attachGrid, who + " attachment");
      P = gridShapes(*sc, *a.attachGrid, station_.modes);
    } else {
      if (sc && nStation_ > 0)
        throw AssemblyError(who + ": a flexible station's appendage must be attached at a grid");
      part.h = a.attachPoint;
    }
    Matrix6d T = Matrix6d::Identity(); // y = T [t; theta]: t_h = t + theta x h = t - h~ theta
    T.topRightCorner<3, 3>() = -fem::skew(part.h);
    part.B.resize(6, nx + nStation_);
    part.B << T * select, P;

    part.R.setZero();
    part.R.topLeftCorner<3, 3>() = a.orientation;
    part.R.bottomRightCorner<3, 3>() = a.orientation;
    if (a.modes.empty()) {
      part.rigidMassS = part.R * componentRigidMass(c, part.interface) * part.R.transpose();
      part.LS.resize(0, 6);
    } else {
      const ModalInvariants inv = modalInvariants(c, part.interface, a.modes);
      part.rigidMassS = part.R * inv.rigidMass * part.R.transpose();
      part.LS = inv.L * part.R.transpose(); // eq. 31: V_i, M_i in S axes about h_J
      part.generalizedMass = inv.generalizedMass;
      part.omega2 = inv.omega2;
    }
    part.model = std::move(a);
    offset += part.modeCount();
    parts_.push_back(std::move(part));
  }

  // Coupled mass and stiffness (Figure 3, eq. 30-31 in 3-D).
  const Eigen::Index n = offset, nxs = nx + nStation_;
  mass_ = Eigen::MatrixXd::Zero(n, n);
  stiffness_ = Eigen::MatrixXd::Zero(n, n);
  mass_.topLeftCorner(nx, nx) = select.transpose() * stationRigid * select;
  for (Eigen::Index k = 0; k < nx; ++k)
    coordinates_.push_back({Coordinate::Kind::Rigid, -1, rigidAxes_[static_cast<std::size_t>(k)],
                            rigidDofName(rigidAxes_[static_cast<std::size_t>(k)])});
  if (nStation_ > 0) {
    mass_.block(0, nx, nx, nStation_) = select.transpose() * stationInv.L.transpose();
    mass_.block(nx, 0, nStation_, nx) = stationInv.L * select;
    mass_.block(nx, nx, nStation_, nStation_) = stationInv.generalizedMass;
    for (Eigen::Index i = 0; i < nStation_; ++i) {
      stiffness_(nx + i, nx + i) = stationInv.omega2[i] * stationInv.generalizedMass(i, i);
      coordinates_.push_back(
          {Coordinate::Kind::StationMode, -1, station_.modes[static_cast<std::size_t>(i)],
           modeLabel(station_.name, station_.modes[static_cast<std::size_t>(i)])});
    }
  }
  for (std::size_t j = 0; j < parts_.size(); ++j) {
    const Part& p = parts_[j];
    const Eigen::Index o = p.offset, m = p.modeCount();
    mass_.topLeftCorner(nxs, nxs) += p.B.transpose() * p.rigidMassS * p.B;
    if (m == 0) continue;
    mass_.block(0, o, nxs, m) = p.B.transpose() * p.LS.transpose();
    mass_.block(o, 0, m, nxs) = p.LS * p.B;
    mass_.block(o, o, m, m) = p.generalizedMass;
    for (Eigen::Index i = 0; i < m; ++i) {
      stiffness_(o + i, o + i) = p.omega2[i] * p.generalizedMass(i, i); // eq. 12
      const std::int64_t mode = p.model.modes[static_cast<std::size_t>(i)];
      coordinates_.push_back({Coordinate::Kind::AppendageMode, static_cast<int>(j), mode,
                              modeLabel(p.model.name, mode)});
    }
  }
  mass_ = 0.5 * (mass_ + mass_.transpose()).eval();
}

void LinearAssembly::checkRigidMass(const Eigen::MatrixXd& Mxx) const {
  const Eigen::Index nx = Mxx.rows();
  if (nx == 0) return;
  Eigen::VectorXd d = Mxx.diagonal();
  const double dMax = d.cwiseAbs().maxCoeff();
  auto fail = [&](Eigen::Index k) {
    throw AssemblyError(std::string("the system has no mass in its rigid coordinate ") +
                        rigidDofName(rigidAxes_[static_cast<std::size_t>(k)]) +
                        ": neither the station nor any appendage carries mass (or inertia) in "
                        "that direction; retain fewer rigid coordinates (planar, rigid_dofs) or "
                        "give the station mass");
  };
  for (Eigen::Index k = 0; k < nx; ++k)
    if (!(d[k] > 1e-13 * dMax)) fail(k);
  const Eigen::VectorXd s = d.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd scaled = s.asDiagonal() * Mxx * s.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(scaled);
  if (es.eigenvalues()[0] < 1e-10) {
    Eigen::Index k;
    es.eigenvectors().col(0).cwiseAbs().maxCoeff(&k);
    fail(k);
  }
}

SystemModes LinearAssembly::modes() const {
  const Eigen::Index n = size(), nx = rigidCount(), ne = n - nx;
  const Eigen::MatrixXd Mxx = mass_.topLeftCorner(nx, nx);
  checkRigidMass(Mxx);
  const Eigen::MatrixXd Mxe = mass_.topRightCorner(nx, ne);
  const Eigen::MatrixXd Mee = mass_.bottomRightCorner(ne, ne);
  const Eigen::MatrixXd Kee = stiffness_.bottomRightCorner(ne, ne);

  SystemModes out;
  out.rigidBodyModes = nx;
  out.frequencyHz = Eigen::VectorXd::Zero(n);
  out.omega2 = Eigen::VectorXd::Zero(n);
  out.shapes = Eigen::MatrixXd::Zero(n, n);

  // Rigid-body modes: xi = 0, x along the principal directions of M_xx, unit modal mass.
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(nx, ne); // M_xx^-1 M_xe
  if (nx > 0) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> rig(Mxx);
    for (Eigen::Index k = 0; k < nx; ++k)
      out.shapes.col(k).head(nx) = rig.eigenvectors().col(k) / std::sqrt(rig.eigenvalues()[k]);
    X = Mxx.llt().solve(Mxe);
  }
  if (ne == 0) return out;

  // Elastic modes: the rigid coordinates follow x = -M_xx^-1 M_xe xi (free system, K_xx = 0),
  // so Kee phi = w^2 (M_ee - M_xe^T M_xx^-1 M_xe) phi, and v^T M v = phi^T M_red phi.
  Eigen::MatrixXd Mred = Mee - Mxe.transpose() * X;
  Mred = 0.5 * (Mred + Mred.transpose()).eval();
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ges(Kee, Mred);
  if (ges.info() != Eigen::Success)
    throw AssemblyError("the coupled mass matrix is not positive definite (its elastic part, "
                        "after condensing the rigid coordinates)");
  const double twoPi = 2.0 * 3.14159265358979323846;
  for (Eigen::Index i = 0; i < ne; ++i) {
    const double w2 = std::max(ges.eigenvalues()[i], 0.0);
    out.omega2[nx + i] = w2;
    out.frequencyHz[nx + i] = std::sqrt(w2) / twoPi;
    const Eigen::VectorXd phi = ges.eigenvectors().col(i);
    out.shapes.col(nx + i).head(nx) = -X * phi;
    out.shapes.col(nx + i).tail(ne) = phi;
  }
  return out;
}

Eigen::VectorXd LinearAssembly::stationLoad(std::optional<std::int64_t> grid,
                                            const Eigen::Vector3d& point,
                                            const Eigen::Vector3d& force,
                                            const Eigen::Vector3d& moment) const {
  const ComponentModes* sc = station_.component.get();
  Eigen::Vector3d p = point;
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(6, nStation_);
  if (grid) {
    if (!sc)
      throw AssemblyError("load at grid " + std::to_string(*grid) +
                          ": the station is rigid (give a point)");
    p = positionOf(*sc, *grid, "load");
    P = gridShapes(*sc, *grid, station_.modes);
  } else if (nStation_ > 0) {
    throw AssemblyError("a load on a flexible station must be at one of its grids");
  }
  Vector6d w;
  w << force, p.cross(force) + moment; // resultant and moment about O_B
  Eigen::VectorXd f = Eigen::VectorXd::Zero(size());
  for (std::size_t k = 0; k < rigidAxes_.size(); ++k)
    f[static_cast<Eigen::Index>(k)] = w[rigidAxes_[k]];
  Vector6d ft;
  ft << force, moment;
  f.segment(rigidCount(), nStation_) = P.transpose() * ft; // eq. 13: Phi_t^T F + Phi_r^T T
  return f;
}

Eigen::VectorXd LinearAssembly::appendageLoad(std::size_t j, std::int64_t grid,
                                              const Eigen::Vector3d& force,
                                              const Eigen::Vector3d& moment) const {
  const Part& part = parts_.at(j);
  const ComponentModes& c = *part.model.component;
  const Eigen::Vector3d rho = positionOf(c, grid, "load on " + part.model.name) - part.interface;
  const Eigen::Matrix3d& C = part.model.orientation;
  const Eigen::Vector3d FA = C.transpose() * force, TA = C.transpose() * moment;
  Vector6d wA; // wrench at the interface, appendage axes
  wA << FA, TA + rho.cross(FA);
  Vector6d ftA;
  ftA << FA, TA;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(size());
  const Eigen::Index nxs = rigidCount() + nStation_;
  f.head(nxs) = part.B.transpose() * (part.R * wA);
  f.segment(part.offset, part.modeCount()) =
      gridShapes(c, grid, part.model.modes).transpose() * ftA;
  return f;
}

InterfaceLoad LinearAssembly::interfaceLoad(std::size_t j, const Eigen::VectorXd& qdd) const {
  const Part& part = parts_.at(j);
  if (qdd.size() != size()) throw AssemblyError("interfaceLoad: acceleration vector size");
  const Eigen::Index nxs = rigidCount() + nStation_;
  const Vector6d ydd = part.B * qdd.head(nxs); // interface acceleration, S axes
  // Inertial resultant of the appendage about its interface, D_r^T M a (Figure 5):
  // M_rr y'' + L^T xi'' (in S); the appendage exerts its negative on the station.
  Vector6d wrench = part.rigidMassS * ydd;
  if (part.modeCount() > 0)
    wrench += part.LS.transpose() * qdd.segment(part.offset, part.modeCount());
  return {-wrench.head<3>(), -wrench.tail<3>()};
}

void LinearAssembly::checkMass() const {
  checkRigidMass(mass_.topLeftCorner(rigidCount(), rigidCount()));
  if (Eigen::LLT<Eigen::MatrixXd>(mass_).info() != Eigen::Success)
    throw AssemblyError("the coupled mass matrix is not positive definite");
}

InitialResponse LinearAssembly::initialResponse(const Eigen::VectorXd& f) const {
  if (f.size() != size()) throw AssemblyError("initialResponse: force vector size");
  checkRigidMass(mass_.topLeftCorner(rigidCount(), rigidCount()));
  const Eigen::LLT<Eigen::MatrixXd> llt(mass_);
  if (llt.info() != Eigen::Success)
    throw AssemblyError("the coupled mass matrix is not positive definite");
  InitialResponse r;
  r.acceleration = llt.solve(f); // eq. 34-35: at rest, M q'' = f
  for (std::size_t j = 0; j < parts_.size(); ++j)
    r.interfaceLoads.push_back(interfaceLoad(j, r.acceleration)); // eq. 37-38
  return r;
}

} // namespace flexdyn::synth
