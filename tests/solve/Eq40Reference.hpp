#pragma once
// The report's eq. 40 solved directly, for the Figure 19 tests: a mass M on a radial spring k1
// and a transverse spring k2 in a frame spinning at w, its base accelerated by a0 along the
// frame's y. s' = A s + b, s = [U; U'], s(t) = A^-1 (e^{At} - I) b by the eigen-decomposition of
// the 4 x 4 A (independent of flexdyn's complex modes).
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

namespace flexdyn::test {

class Eq40Reference {
public:
  Eq40Reference(double M, double k1, double k2, double w, double a0) : k1_(k1), k2_(k2) {
    Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
    A(0, 2) = A(1, 3) = 1;
    A(2, 0) = -(k1 - M * w * w) / M;
    A(3, 1) = -(k2 - M * w * w) / M;
    A(2, 3) = 2 * w; // -M^-1 G, G = [0 -2 M w; 2 M w 0]
    A(3, 2) = -2 * w;
    const Eigen::Vector4d b(0, 0, 0, -a0); // M^-1 [0; -M R''_o2]
    Eigen::EigenSolver<Eigen::Matrix4d> es(A);
    V_ = es.eigenvectors();
    Vi_ = V_.inverse();
    lam_ = es.eigenvalues();
    s0_ = A.partialPivLu().solve(b);
  }
  /// The spring forces on the centre at t: k1 U1, k2 U2.
  Eigen::Vector2d operator()(double t) const {
    const Eigen::Vector4cd e = (lam_ * t).array().exp();
    const Eigen::Vector4d s = (V_ * e.asDiagonal() * Vi_).real() * s0_ - s0_;
    return Eigen::Vector2d(k1_ * s[0], k2_ * s[1]);
  }

private:
  double k1_, k2_;
  Eigen::Matrix4cd V_, Vi_;
  Eigen::Vector4cd lam_;
  Eigen::Vector4d s0_;
};

} // namespace flexdyn::test
