#include "synth/StationBoundary.hpp"

#include "synth/LinearAssembly.hpp"
#include "synth/ModalInvariants.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace flexdyn::synth {

namespace {

std::string axisList(const std::vector<int>& axes, const char* open, const char* close) {
  std::string s;
  for (int a : axes) s += (s.empty() ? "" : ", ") + std::string(open) + rigidDofName(a) + close;
  return s;
}

/// The plane whose in-plane rigid coordinates are all allowed and whose locked ones hold every
/// blocked axis, or nothing.
std::optional<std::string> planeFor(const std::array<bool, 6>& allowed,
                                    const std::vector<int>& blocked) {
  struct Plane {
    const char* name;
    std::array<bool, 6> keeps;
  };
  static const Plane planes[] = {{"xy", {true, true, false, false, false, true}},
                                 {"yz", {false, true, true, true, false, false}},
                                 {"zx", {true, false, true, false, true, false}}};
  for (const Plane& p : planes) {
    bool fits = true;
    for (int a = 0; a < 6; ++a)
      if (p.keeps[static_cast<std::size_t>(a)] && !allowed[static_cast<std::size_t>(a)])
        fits = false;
    for (int a : blocked)
      if (p.keeps[static_cast<std::size_t>(a)]) fits = false;
    if (fits) return std::string(p.name);
  }
  return std::nullopt;
}

} // namespace

std::optional<std::string> stationBoundaryProblem(const ComponentModes& c,
                                                  const std::array<bool, 6>& rigidDofs) {
  if (c.boundary == Boundary::FreeFree) return std::nullopt;
  if (c.boundary == Boundary::Cantilever)
    return "component " + c.name +
           " has cantilever modes; the station needs free-free modes (or constrained modes "
           "whose constraints remove only rigid motions the scenario locks)";

  // Constrained: r = R_k - Phi_r G^-1 Phi_r^T M R_k, G = Phi_r^T M Phi_r (any normalisation).
  const Eigen::MatrixXd R = rigidBodyVectors(c, Eigen::Vector3d::Zero());
  const Eigen::MatrixXd MR = c.mass * R;
  const Eigen::Index nr = std::min<Eigen::Index>(c.rigidBodyModes, c.shapes.cols());
  const Eigen::MatrixXd Phi = c.shapes.leftCols(nr);
  const Eigen::MatrixXd MPhi = c.mass * Phi;
  const Eigen::MatrixXd G = Phi.transpose() * MPhi;
  const Eigen::MatrixXd coef = G.completeOrthogonalDecomposition().solve(MPhi.transpose() * R);
  const Eigen::MatrixXd res = R - Phi * coef;
  const Eigen::MatrixXd Mres = c.mass * res;

  std::array<bool, 6> allowed{};
  std::vector<int> blocked, massless;
  for (int k = 0; k < 6; ++k) {
    const double whole = R.col(k).dot(MR.col(k));
    const double off = std::max(res.col(k).dot(Mres.col(k)), 0.0);
    const bool ok = whole > 0 && std::sqrt(off) <= kRigidSpanTolerance * std::sqrt(whole);
    allowed[static_cast<std::size_t>(k)] = ok;
    if (ok || !rigidDofs[static_cast<std::size_t>(k)]) continue;
    (whole > 0 ? blocked : massless).push_back(k);
  }
  if (blocked.empty() && massless.empty()) return std::nullopt;

  std::vector<int> keep; // what the component allows among the retained axes
  for (int k = 0; k < 6; ++k)
    if (allowed[static_cast<std::size_t>(k)] && rigidDofs[static_cast<std::size_t>(k)])
      keep.push_back(k);
  std::string fix = blocked.size() + massless.size() > 1 ? "lock them with " : "lock it with ";
  if (const auto plane = planeFor(allowed, blocked)) fix += "planar = \"" + *plane + "\" or ";
  fix += "rigid_dofs = [" + axisList(keep, "\"", "\"") + "]";

  std::string s = "component " + c.name + " has constrained modes";
  if (!blocked.empty())
    s += std::string(" whose constraints block the rigid motion") +
         (blocked.size() > 1 ? "s " : " ") + axisList(blocked, "", "");
  if (!massless.empty())
    s += std::string(blocked.empty() ? " with" : " and") + " no mass in the rigid motion" +
         (massless.size() > 1 ? "s " : " ") + axisList(massless, "", "");
  return s + " kept by the scenario; " + fix;
}

} // namespace flexdyn::synth
