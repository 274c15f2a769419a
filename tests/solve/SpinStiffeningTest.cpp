// Spin stiffening in the zero-G solver (docs/theory.md "Spin stiffening in the zero-G solver"):
// a uniform cantilever (EI = mu = L = 1, 20 CBARs, coupled mass) on a station of very large
// inertia spinning about z, the axis normal to the plane of rotation, at a rate above the
// appendage's first bending frequency. With the motion-dependent terms only, the in-plane
// (lead-lag) mode diverges (K - Omega^2 M_c is indefinite); with the geometric-stiffness
// invariants it is bounded, and the linearised frequencies about the steady spin match the
// complex modes of the same deck (synth::extractComplexModes) and the published rotating-beam
// values (Wright et al. 1982; Banerjee 2000, Table 1).
#include "solve/CoupledSystem.hpp"
#include "solve/Simulation.hpp"

#include "AllocationCounter.hpp"

#include "fem/ConstrainedSystem.hpp"
#include "fem/DeckReader.hpp"
#include "synth/ComponentModeBuilder.hpp"
#include "synth/GeometricStiffnessInvariants.hpp"
#include "synth/SpinningSystem.hpp"

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <memory>
#include <numbers>
#include <sstream>
#include <unistd.h>

using namespace flexdyn;
using Eigen::Index;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kElements = 20;

/// The beam deck, written into a temporary folder and read back: along x from the root (grid 1,
/// the interface, at the origin), EA = 1e5 EI (inextensible for these purposes); flap (x-z) EI
/// = 1 as in the literature, lead-lag (x-y) EI = 1.25 so that no frequency is repeated (its
/// w0 = 3.93 is still below the spin rates that diverge).
std::filesystem::path writeDeck() {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("flexdyn_spin_stiffening_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "beam.bdf";
  std::ofstream d(file);
  d << "$ flexdyn units: length=m mass=kg time=s force=N\nPARAM,COUPMASS,1\n"
    << "MAT1,1,1.e5,,0.3,1.\nPBAR,1,1,1.,1.25e-5,1.e-5,1.e-5\n";
  for (int i = 0; i <= kElements; ++i)
    d << "GRID," << i + 1 << ",," << static_cast<double>(i) / kElements << ",0.,0.\n";
  for (int i = 1; i <= kElements; ++i)
    d << "CBAR," << i << ",1," << i << "," << i + 1 << ",0.,1.,0.\n";
  return file;
}

struct Beam {
  fem::Model model;
  fem::StructuralMatrices g;
  fem::ConstrainedSystem a;
  std::shared_ptr<synth::ComponentModes> modes;
  explicit Beam(fem::Model m) : model(std::move(m)), g(fem::assemble(model)) {}
};

const Beam& beam() {
  static const Beam b = [] {
    const std::filesystem::path deck = writeDeck();
    Beam out(fem::readDeck(deck.string()));
    std::filesystem::remove_all(deck.parent_path());
    synth::ModeExtractionOptions o;
    o.component = "beam";
    o.interfaceGrid = 1;
    o.nmodes = 6 * kElements; // every mode of the clamped beam
    out.a = synth::constrainForModes(out.model, out.g, o);
    auto c = std::make_shared<synth::ComponentModes>(
        synth::extractComponentModes(out.model, out.g, out.a, o));
    c->geometricStiffness = synth::geometricStiffnessInvariants(out.model, out.g, out.a, *c);
    out.modes = c;
    return out;
  }();
  return b;
}

/// Share of mode m's squared shape in components c1, c2 (1..6) of every grid.
double share(const Eigen::VectorXd& x, int c1, int c2) {
  double part = 0;
  for (Index i = 0; i < x.size(); i += 6)
    part += x[i + c1 - 1] * x[i + c1 - 1] + x[i + c2 - 1] * x[i + c2 - 1];
  return part / x.squaredNorm();
}

/// The lowest lead-lag (y, rz) real mode of the beam.
std::int64_t firstLagMode() {
  const synth::ComponentModes& c = *beam().modes;
  for (Index m = 0; m < c.shapes.cols(); ++m)
    if (share(c.shapes.col(m), 2, 6) > 0.9) return m;
  return -1;
}

/// A station of mass and inertia 1e9 (the beam's: 1) turning only about z, and the beam at its
/// origin along its x axis, `modes` retained.
std::unique_ptr<solve::CoupledSystem> spinningStation(const std::vector<std::int64_t>& modes,
                                                      bool stiffening) {
  synth::StationModel st;
  st.name = "hub";
  st.rigid.mass = 1e9;
  st.rigid.inertia = 1e9 * Eigen::Matrix3d::Identity();
  st.rigidDofs = {false, false, false, false, false, true};
  const synth::AppendageModel app{"blade",
                                  beam().modes,
                                  modes,
                                  std::nullopt,
                                  Eigen::Vector3d::Zero(),
                                  Eigen::Matrix3d::Identity()};
  solve::CoupledOptions o;
  o.motionDependentTerms = true;
  o.spinStiffening = stiffening;
  return std::make_unique<solve::CoupledSystem>(
      st, std::vector<solve::AppendageInput>{{app, {}, std::nullopt, {}}},
      std::vector<solve::StationForce>{}, std::vector<std::vector<solve::ForceHistory>>{}, o);
}

std::vector<std::int64_t> allModes() {
  std::vector<std::int64_t> m(static_cast<std::size_t>(beam().modes->shapes.cols()));
  for (std::size_t k = 0; k < m.size(); ++k) m[k] = static_cast<std::int64_t>(k);
  return m;
}

/// The modal amplitude history of mode `column` (0-based among the retained) from rest at spin
/// rate `rate` with that mode displaced by `x0`.
std::pair<std::vector<double>, std::vector<double>>
history(solve::CoupledSystem& sys, Index column, double rate, double x0, double duration) {
  Eigen::VectorXd y = sys.restState();
  y[sys.nq() + 5] = rate;
  y[sys.modeOffset(0) + 1 + column] = x0;
  solve::SimulationOptions so;
  so.duration = duration;
  so.outputInterval = 0.02;
  so.rtol = 1e-10;
  so.atol = 1e-14;
  const solve::SimulationResult r = solve::simulate(sys, y, so);
  EXPECT_EQ(r.status, solve::SimulationStatus::Success) << r.message;
  std::vector<double> x;
  for (const Eigen::VectorXd& s : r.states) x.push_back(s[sys.modeOffset(0) + 1 + column]);
  return {r.time, x};
}

/// Osborne balancing (powers of 2), then the eigenvalues: the Jacobian's entries span omega_max^2.
Eigen::VectorXcd balancedEigenvalues(Eigen::MatrixXd A) {
  const Index n = A.rows();
  for (bool changed = true; changed;) {
    changed = false;
    for (Index i = 0; i < n; ++i) {
      const double c = A.col(i).cwiseAbs().sum() - std::abs(A(i, i));
      const double r = A.row(i).cwiseAbs().sum() - std::abs(A(i, i));
      if (c == 0 || r == 0) continue;
      double f = 1;
      const double s = c + r;
      double cc = c, rr = r;
      while (cc < rr / 2) {
        cc *= 2;
        rr /= 2;
        f *= 2;
      }
      while (cc >= rr * 2) {
        cc /= 2;
        rr *= 2;
        f /= 2;
      }
      if ((cc + rr) < 0.95 * s) {
        changed = true;
        A.row(i) /= f;
        A.col(i) *= f;
      }
    }
  }
  return Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
}

/// Frequencies (positive imaginary parts, ascending) of the solver linearised about the steady
/// spin: the modal coordinates put at their static equilibrium (Newton on the modal
/// accelerations), then the Jacobian of derivatives() over (xi, omega_z, xi') by central
/// differences.
std::vector<double> linearisedFrequencies(solve::CoupledSystem& sys, double rate) {
  const Index nq = sys.nq(), n = sys.stateSize();
  Eigen::VectorXd y = sys.restState();
  y[nq + 5] = rate;
  const Index m0 = sys.modeOffset(0), nm = sys.modeCount(0);
  auto f = [&](const Eigen::VectorXd& s) {
    Eigen::VectorXd d(n);
    EXPECT_EQ(sys.derivatives(0.0, s.data(), d.data()), solve::EvaluationStatus::Ok);
    return d;
  };
  // Static deflection: modal accelerations zero (the modal rows are linear in xi at fixed rates).
  for (int it = 0; it < 2; ++it) {
    Eigen::MatrixXd J(nm, nm);
    const Eigen::VectorXd d0 = f(y);
    for (Index k = 0; k < nm; ++k) {
      Eigen::VectorXd s = y;
      s[m0 + 1 + k] += 1e-6;
      J.col(k) = (f(s) - d0).segment(nq + m0, nm) / 1e-6;
    }
    y.segment(m0 + 1, nm) -= J.partialPivLu().solve(d0.segment(nq + m0, nm));
  }
  std::vector<Index> idx; // xi, then every speed
  for (Index k = 0; k < nm; ++k) idx.push_back(m0 + 1 + k);
  // The station's free rotation rz and the modal speeds (the locked speeds stay out: a locked
  // translation's v_o' = C_0 (omega x v_S) would turn at Omega, an eigenvalue of no physics).
  for (Index k = 5; k < sys.nu(); ++k) idx.push_back(nq + k);
  const Index N = static_cast<Index>(idx.size());
  Eigen::MatrixXd A(N, N);
  for (Index j = 0; j < N; ++j) {
    const double h = 1e-6 * (1.0 + std::abs(y[idx[static_cast<std::size_t>(j)]]));
    Eigen::VectorXd sp = y, sm = y;
    sp[idx[static_cast<std::size_t>(j)]] += h;
    sm[idx[static_cast<std::size_t>(j)]] -= h;
    const Eigen::VectorXd dd = (f(sp) - f(sm)) / (2 * h);
    for (Index i = 0; i < N; ++i) A(i, j) = dd[idx[static_cast<std::size_t>(i)]];
  }
  const Eigen::VectorXcd ev = balancedEigenvalues(A);
  std::vector<std::complex<double>> up;
  for (Index i = 0; i < ev.size(); ++i)
    if (ev[i].imag() > 0.1) up.push_back(ev[i]);
  std::sort(up.begin(), up.end(), [](auto x, auto z) { return x.imag() < z.imag(); });
  std::vector<double> w;
  for (std::size_t i = 0; i < up.size(); ++i) {
    if (i < 2) { // conservative: the lowest pairs are on the imaginary axis
      EXPECT_LT(std::abs(up[i].real()), 1e-6 * std::abs(up[i])) << "eigenvalue " << up[i];
    }
    w.push_back(up[i].imag());
  }
  return w;
}

/// The lowest flap (z, ry) and lead-lag (y, rz) complex-mode frequencies of the clamped beam
/// spinning about z at `rate` (Coriolis, softening and stiffening).
std::pair<double, double> complexModeFundamentals(double rate) {
  const Beam& b = beam();
  synth::SpinOptions o;
  o.spin.omega = Eigen::Vector3d(0, 0, rate);
  const synth::ComplexModes x =
      synth::extractComplexModes(b.model, b.g, b.a, o, eig::ModeRequest::lowest(4), 0.0, {});
  double flap = std::nan(""), lag = std::nan("");
  for (Index k = 0; k < x.frequencyHz.size(); ++k) {
    double out = 0, in = 0;
    for (Index i = 0; i < x.shapes.rows(); i += 6) {
      out += std::norm(x.shapes(i + 2, k)) + std::norm(x.shapes(i + 4, k));
      in += std::norm(x.shapes(i + 1, k)) + std::norm(x.shapes(i + 5, k));
    }
    const double w = 2 * kPi * x.frequencyHz[k], s = x.shapes.col(k).squaredNorm();
    if (std::isnan(flap) && out > 0.9 * s) flap = w;
    if (std::isnan(lag) && in > 0.9 * s) lag = w;
  }
  return {flap, lag};
}

} // namespace

TEST(SpinStiffening, WithoutItTheInPlaneModeDivergesPastItsFrequency) {
  // Omega = 5 > w0 = 3.93: w^2 = w0^2 - Omega^2 < 0 in the plane of rotation without the
  // centrifugal tension (the known failure of modal floating-frame codes).
  const std::int64_t lag = firstLagMode();
  ASSERT_GE(lag, 0);
  std::vector<std::int64_t> modes;
  for (std::int64_t m = 0; m < 6; ++m) modes.push_back(m); // the lowest flap and lag modes
  const Index column = lag;                                // modes 0..5 retained in order
  auto sys = spinningStation(modes, false);
  const double rate = 5.0, x0 = 1e-6, duration = 6.0;
  const auto [t, x] = history(*sys, column, rate, x0, duration);
  double peak = 0;
  for (double v : x) peak = std::max(peak, std::abs(v));
  const double w0 = 2 * kPi * beam().modes->frequencyHz[lag];
  const double growth = std::sqrt(rate * rate - w0 * w0); // the softened oscillator's exponent
  // Measured exponent over the last half (x ~ cosh -> exp once grown).
  const std::size_t i1 = x.size() / 2, i2 = x.size() - 1;
  const double measured = std::log(std::abs(x[i2]) / std::abs(x[i1])) / (t[i2] - t[i1]);
  std::printf("no stiffening, Omega %.1f: |xi| grew x %.3g in %.1f (%.1f periods of the spin); "
              "exponent %.5f against sqrt(Omega^2 - w0^2) = %.5f\n",
              rate, peak / x0, duration, duration * rate / (2 * kPi), measured, growth);
  RecordProperty("growth_factor", std::to_string(peak / x0));
  EXPECT_GT(peak / x0, 1e6);
  EXPECT_NEAR(measured, growth, 2e-2 * growth); // Coriolis coupling with the axial modes aside
}

TEST(SpinStiffening, WithItTheInPlaneModeIsBounded) {
  const std::int64_t lag = firstLagMode();
  std::vector<std::int64_t> modes;
  for (std::int64_t m = 0; m < 6; ++m) modes.push_back(m);
  auto sys = spinningStation(modes, true);
  const double rate = 5.0, x0 = 1e-6, duration = 8.0;
  const auto [t, x] = history(*sys, lag, rate, x0, duration);
  double peak = 0;
  for (double v : x) peak = std::max(peak, std::abs(v));
  // Frequency from the zero crossings of the history (truncated basis: 6 modes).
  std::vector<double> crossings;
  for (std::size_t i = 1; i < x.size(); ++i)
    if ((x[i - 1] < 0) != (x[i] < 0))
      crossings.push_back(t[i - 1] + (t[i] - t[i - 1]) * x[i - 1] / (x[i - 1] - x[i]));
  ASSERT_GE(crossings.size(), 4u);
  const double w =
      kPi * static_cast<double>(crossings.size() - 1) / (crossings.back() - crossings.front());
  const double lagComplex = complexModeFundamentals(rate).second;
  std::printf("stiffening, Omega %.1f: max |xi| / xi0 = %.4f over %.1f; lag frequency from the "
              "zero crossings %.5f, complex modes %.5f\n",
              rate, peak / x0, duration, w, lagComplex);
  EXPECT_LT(peak / x0, 1.5);
  EXPECT_NEAR(w, lagComplex, 5e-3 * lagComplex); // 6 modes retained, crossings to 0.02 s
}

TEST(SpinStiffening, LinearisedFrequenciesMatchTheComplexModesAndThePublishedValues) {
  // Every real mode retained: the modal basis is complete, so the solver's linearisation about
  // the steady spin is the spinning deck's (up to the [G], [B] invariants' nodal mass and the
  // undeformed-geometry invariants, docs/theory.md).
  const std::vector<std::pair<double, double>> published = {{1, 3.6816}, {2, 4.1373}, {4, 5.5850}};
  for (const auto& [rate, flapPublished] : published) {
    auto sys = spinningStation(allModes(), true);
    const std::vector<double> w = linearisedFrequencies(*sys, rate);
    ASSERT_GE(w.size(), 2u);
    const auto [flap, lag] = complexModeFundamentals(rate);
    // The two lowest pairs are the fundamentals (flap below lag at rate 1, above it later).
    const bool lagFirst = std::abs(w[0] - lag) < std::abs(w[1] - lag);
    const double solverLag = lagFirst ? w[0] : w[1], solverFlap = lagFirst ? w[1] : w[0];
    std::printf("Omega %.0f: solver lag %.6f flap %.6f | complex modes lag %.6f flap %.6f | "
                "published flap %.4f | rel. diff. to complex %.1e %.1e, flap to published %.1e\n",
                rate, solverLag, solverFlap, lag, flap, flapPublished, solverLag / lag - 1,
                solverFlap / flap - 1, solverFlap / flapPublished - 1);
    EXPECT_NEAR(solverLag, lag, 1e-3 * lag) << "Omega " << rate;
    EXPECT_NEAR(solverFlap, flap, 1e-3 * flap) << "Omega " << rate;
    EXPECT_NEAR(solverFlap, flapPublished, 1e-3 * flapPublished) << "Omega " << rate;
  }
}

TEST(SpinStiffening, NeedsTheMotionDependentTermsAndTheInvariants) {
  synth::StationModel st;
  st.rigid.mass = 1e3;
  st.rigid.inertia = 1e3 * Eigen::Matrix3d::Identity();
  const synth::AppendageModel app{"blade",
                                  beam().modes,
                                  {0, 1},
                                  std::nullopt,
                                  Eigen::Vector3d::Zero(),
                                  Eigen::Matrix3d::Identity()};
  solve::CoupledOptions o;
  o.spinStiffening = true;
  EXPECT_THROW(solve::CoupledSystem(st, {{app, {}, std::nullopt, {}}}, {}, {}, o),
               solve::CoupledSystemError);
  auto bare = std::make_shared<synth::ComponentModes>(*beam().modes);
  bare->geometricStiffness.reset();
  const synth::AppendageModel plain{
      "blade", bare, {0, 1}, std::nullopt, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity()};
  o.motionDependentTerms = true;
  try {
    solve::CoupledSystem sys(st, {{plain, {}, std::nullopt, {}}}, {}, {}, o);
    FAIL() << "no error";
  } catch (const solve::CoupledSystemError& e) {
    EXPECT_NE(std::string(e.what()).find("blade"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("geometric stiffness"), std::string::npos) << e.what();
  }
}

TEST(SpinStiffening, EvaluationDoesNotAllocate) {
  // A hinged blade off the station's centre (Woodbury path, hinge kinematics in the frame's
  // accelerations), stiffening on: derivatives() allocates nothing.
  synth::StationModel st;
  st.rigid.mass = 10;
  st.rigid.inertia = 10 * Eigen::Matrix3d::Identity();
  const synth::AppendageModel app{"blade",
                                  beam().modes,
                                  {0, 1, 2, 3, 6},
                                  std::nullopt,
                                  Eigen::Vector3d(0.5, 0.1, 0),
                                  Eigen::Matrix3d::Identity()};
  solve::CoupledOptions o;
  o.motionDependentTerms = true;
  o.spinStiffening = true;
  solve::CoupledSystem sys(st, {{app, {{0, 0, 1}}, std::nullopt, {}}}, {}, {}, o);
  Eigen::VectorXd y = sys.restState();
  for (Index i = 7; i < y.size(); ++i) y[i] = 0.01 * std::sin(3.0 * static_cast<double>(i));
  Eigen::VectorXd yd(y.size());
  ASSERT_EQ(sys.derivatives(0.1, y.data(), yd.data()), solve::EvaluationStatus::Ok);
  const long before = test::allocationCount();
  for (int k = 0; k < 200; ++k) sys.derivatives(0.1 + 0.001 * k, y.data(), yd.data());
  EXPECT_EQ(test::allocationCount() - before, 0);
  EXPECT_TRUE(yd.allFinite());
}
