// Independent test generator (does not use fem/): Euler–Bernoulli beam stiffness and mass
// matrices, assembled sparse with both triangles stored.
//  * planarBeam: 2 DOF per node (w, θ), uniform, consistent or lumped mass (lumped: m h/2 on
//    the translations, massless rotations → singular M), cantilever (node 0 clamped) or free.
//  * oneDof: a spring and a mass.
//  * spaceBeam: 6 DOF per node, square section (I_y = I_z) along an arbitrary axis, so every
//    bending frequency is an exact pair whose eigenvectors are not aligned with global axes.
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <array>
#include <cmath>
#include <vector>

namespace flexdyn::eig::test {

using SparseMatrix = Eigen::SparseMatrix<double>;

enum class MassModel { Consistent, Lumped };
enum class Support { Cantilever, FreeFree };

struct BeamMatrices {
  SparseMatrix K, M;
};

namespace detail {

// Planar bending element on (w_a, θ_a, w_b, θ_b), θ = dw/dx.
inline Eigen::Matrix4d bendingStiffness(double EI, double h) {
  Eigen::Matrix4d k;
  k << 12, 6 * h, -12, 6 * h, 6 * h, 4 * h * h, -6 * h, 2 * h * h, -12, -6 * h, 12, -6 * h, 6 * h,
      2 * h * h, -6 * h, 4 * h * h;
  return k * (EI / (h * h * h));
}

inline Eigen::Matrix4d bendingMass(double m, double h, MassModel model) {
  Eigen::Matrix4d mm = Eigen::Matrix4d::Zero();
  if (model == MassModel::Lumped) {
    mm(0, 0) = mm(2, 2) = 0.5 * m * h;
    return mm;
  }
  mm << 156, 22 * h, 54, -13 * h, 22 * h, 4 * h * h, 13 * h, -3 * h * h, 54, 13 * h, 156, -22 * h,
      -13 * h, -3 * h * h, -22 * h, 4 * h * h;
  return mm * (m * h / 420.0);
}

// Assemble element matrices given as (global dof list, dense block); dofs < 0 are removed.
template <int N>
void scatter(std::vector<Eigen::Triplet<double>>& t, const std::array<int, N>& dofs,
             const Eigen::Matrix<double, N, N>& e) {
  for (int a = 0; a < N; ++a)
    for (int b = 0; b < N; ++b)
      if (dofs[a] >= 0 && dofs[b] >= 0 && e(a, b) != 0.0) t.emplace_back(dofs[a], dofs[b], e(a, b));
}

} // namespace detail

inline BeamMatrices planarBeam(int elements, double length, double EI, double massPerLength,
                               MassModel model, Support support) {
  const double h = length / elements;
  const int fixed = support == Support::Cantilever ? 2 : 0;
  const int n = 2 * (elements + 1) - fixed;
  std::vector<Eigen::Triplet<double>> tk, tm;
  const Eigen::Matrix4d ke = detail::bendingStiffness(EI, h);
  const Eigen::Matrix4d me = detail::bendingMass(massPerLength, h, model);
  for (int e = 0; e < elements; ++e) {
    std::array<int, 4> dofs{2 * e - fixed, 2 * e + 1 - fixed, 2 * e + 2 - fixed, 2 * e + 3 - fixed};
    detail::scatter<4>(tk, dofs, ke);
    detail::scatter<4>(tm, dofs, me);
  }
  BeamMatrices out{SparseMatrix(n, n), SparseMatrix(n, n)};
  out.K.setFromTriplets(tk.begin(), tk.end());
  out.M.setFromTriplets(tm.begin(), tm.end());
  return out;
}

/// 3-D beam of square section (I_y = I_z = I) from the origin along `axis`.
/// rotaryInertiaPerLength = ρ J (torsional mass moment per length) for the consistent model.
inline BeamMatrices spaceBeam(int elements, double length, double EA, double EI, double GJ,
                              double massPerLength, double rotaryInertiaPerLength, MassModel model,
                              Support support, Eigen::Vector3d axis) {
  const double h = length / elements;
  const int fixed = support == Support::Cantilever ? 6 : 0;
  const int n = 6 * (elements + 1) - fixed;
  // Local frame: x along the axis, y, z any orthonormal completion (the section is square).
  axis.normalize();
  Eigen::Vector3d helper =
      std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d ey = axis.cross(helper).normalized();
  const Eigen::Vector3d ez = axis.cross(ey);
  Eigen::Matrix3d R; // local = R · global
  R.row(0) = axis.transpose();
  R.row(1) = ey.transpose();
  R.row(2) = ez.transpose();

  using Mat12 = Eigen::Matrix<double, 12, 12>;
  Mat12 k = Mat12::Zero(), m = Mat12::Zero();
  auto put2 = [](Mat12& a, int i, int j, double d, double o) {
    a(i, i) += d;
    a(j, j) += d;
    a(i, j) += o;
    a(j, i) += o;
  };
  put2(k, 0, 6, EA / h, -EA / h); // axial
  put2(k, 3, 9, GJ / h, -GJ / h); // torsion
  const Eigen::Matrix4d kb = detail::bendingStiffness(EI, h);
  const Eigen::Matrix4d mb = detail::bendingMass(massPerLength, h, model);
  // xy plane: (v, θz) with θz = dv/dx; xz plane: (w, θy) with θy = −dw/dx.
  const std::array<int, 4> xy{1, 5, 7, 11}, xz{2, 4, 8, 10};
  const std::array<double, 4> sxz{1, -1, 1, -1};
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) {
      k(xy[a], xy[b]) += kb(a, b);
      m(xy[a], xy[b]) += mb(a, b);
      k(xz[a], xz[b]) += sxz[a] * sxz[b] * kb(a, b);
      m(xz[a], xz[b]) += sxz[a] * sxz[b] * mb(a, b);
    }
  if (model == MassModel::Consistent) {
    put2(m, 0, 6, massPerLength * h / 3, massPerLength * h / 6);
    put2(m, 3, 9, rotaryInertiaPerLength * h / 3, rotaryInertiaPerLength * h / 6);
  } else {
    m(0, 0) = m(6, 6) = 0.5 * massPerLength * h;
  }
  Mat12 T = Mat12::Zero();
  for (int b = 0; b < 4; ++b) T.block<3, 3>(3 * b, 3 * b) = R;
  const Mat12 kg = T.transpose() * k * T, mg = T.transpose() * m * T;

  std::vector<Eigen::Triplet<double>> tk, tm;
  for (int e = 0; e < elements; ++e) {
    std::array<int, 12> dofs{};
    for (int q = 0; q < 12; ++q) dofs[q] = 6 * e + q - fixed;
    detail::scatter<12>(tk, dofs, kg);
    detail::scatter<12>(tm, dofs, mg);
  }
  BeamMatrices out{SparseMatrix(n, n), SparseMatrix(n, n)};
  out.K.setFromTriplets(tk.begin(), tk.end());
  out.M.setFromTriplets(tm.begin(), tm.end());
  return out;
}

/// ω_i = (βL)_i² √(EI / (m L⁴)).
inline double beamOmega(double betaL, double length, double EI, double massPerLength) {
  return betaL * betaL * std::sqrt(EI / (massPerLength * std::pow(length, 4)));
}

inline constexpr std::array<double, 5> kCantileverBetaL{1.8751040687, 4.6940911330, 7.8547574382,
                                                        10.9955407349, 14.1371683910};
/// One DOF, K = [k], M = [m]: a spring and a mass.
inline BeamMatrices oneDof(double k, double m) {
  BeamMatrices out{SparseMatrix(1, 1), SparseMatrix(1, 1)};
  out.K.insert(0, 0) = k;
  out.M.insert(0, 0) = m;
  return out;
}

inline constexpr std::array<double, 5> kFreeFreeBetaL{4.7300407449, 7.8532046241, 10.9956078380,
                                                      14.1371654913, 17.2787596574};

} // namespace flexdyn::eig::test
