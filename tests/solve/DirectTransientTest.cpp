// Direct transient (Newmark / HHT-α on the full FE model) against closed forms and independent
// computations: SDOF step response and Newmark's exact discrete solution, second-order
// convergence (the refinement study of docs/validation.md), HHT dissipation, energy
// conservation, a cantilever's static limit, SPC-force balance, element end forces, the
// report's Figure 14 beam, failure statuses, and a time loop without heap allocation.
#include "solve/DirectTransient.hpp"

#include "fem/DeckReader.hpp"
#include "fem/ModelGenerators.hpp"
#include "solve/ElementForces.hpp"
#include "solve/ResultsFile.hpp"
#include "solve/TransientResultsFile.hpp"
#include "synth/detail/Hdf5.hpp"
#include "tests/solve/AllocationCounter.hpp" // the time loop must not allocate

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <gtest/gtest.h>
#include <numbers>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace flexdyn;
using solve::ForceHistory;
using solve::Integrator;
using solve::NodalLoad;
using solve::TransientOptions;
using solve::TransientResult;

namespace {

constexpr double kPi = std::numbers::pi;

// SDOF: k = 400, m = 1 (omega = 20 rad/s) on T1 of grid 1.
const char* kSdofDeck = R"(
$ flexdyn units: length=ft mass=slug time=s force=lbf
BEGIN BULK
GRID,1,,0.,0.,0.,,23456
CELAS2,1,400.,1,1,0,0
CONM2,2,1,,1.0
ENDDATA
)";
constexpr double kK = 400.0, kM = 1.0, kOmega = 20.0;

struct Fe {
  fem::Model model;
  fem::StructuralMatrices g;
  fem::ConstrainedSystem a;
  explicit Fe(const std::string& text, const std::string& name = "test.bdf")
      : model(fem::readDeckText(text, name)), g(fem::assemble(model)),
        a(fem::applyConstraints(model, g)) {}
  TransientResult run(const std::vector<NodalLoad>& loads, const TransientOptions& o) const {
    return solve::solveDirectTransient(model, g, a, loads, o);
  }
};

TransientOptions options(double dt, double duration) {
  TransientOptions o;
  o.dt = dt;
  o.duration = duration;
  return o;
}

/// Displacement of output grid i, component c (1..6) at output row r.
double disp(const TransientResult& r, size_t row, size_t i, int c) {
  return r.displacement[(row * r.gridIds.size() + i) * 6 + (c - 1)];
}

/// Max |x_n - (F/k)(1 - cos ω t_n)| over the run.
double sdofStepError(const Fe& fe, Integrator method, double alpha, double dt, double duration) {
  TransientOptions o = options(dt, duration);
  o.method = method;
  o.alpha = alpha;
  const TransientResult r = fe.run({{1, 1, ForceHistory::parse("step:10")}}, o);
  EXPECT_EQ(r.status, solve::TransientStatus::Success) << r.message;
  double err = 0;
  for (size_t n = 0; n < r.time.size(); ++n)
    err = std::max(err,
                   std::abs(disp(r, n, 0, 1) - 10.0 / kK * (1.0 - std::cos(kOmega * r.time[n]))));
  return err;
}

fem::UniformBeamSpec cantileverSpec() {
  fem::UniformBeamSpec s; // the report's Table 2 beam: L = 10, M = 5, f1 = 2 Hz, 20 CBARs
  s.planar = true;
  return s;
}
double cantileverEI() {
  const double b = 1.8751040687;
  const double w = 2.0 * kPi * 2.0 / (b * b);
  return w * w * 0.5 * std::pow(10.0, 4);
}

} // namespace

TEST(DirectTransient, SdofStepMatchesNewmarkExactDiscreteSolution) {
  // Average acceleration is exact for x_n = (F/k)(1 - cos ω̄ t_n), tan(ω̄Δt/2) = ωΔt/2: the
  // period error (T̄ - T)/T ≈ (ωΔt)²/12 is the integrator's only error on a step.
  const Fe fe(kSdofDeck);
  const double dt = 0.01;
  const TransientResult r = fe.run({{1, 1, ForceHistory::parse("step:10")}}, options(dt, 2.0));
  ASSERT_EQ(r.status, solve::TransientStatus::Success) << r.message;
  EXPECT_TRUE(r.exactInitialAcceleration);
  ASSERT_EQ(r.time.size(), 201u);
  const double wbar = 2.0 / dt * std::atan(kOmega * dt / 2.0);
  double maxDiscrete = 0, maxExact = 0;
  for (size_t n = 0; n < r.time.size(); ++n) {
    const double x = disp(r, n, 0, 1);
    maxDiscrete = std::max(maxDiscrete, std::abs(x - 10.0 / kK * (1 - std::cos(wbar * r.time[n]))));
    maxExact = std::max(maxExact, std::abs(x - 10.0 / kK * (1 - std::cos(kOmega * r.time[n]))));
  }
  EXPECT_LT(maxDiscrete, 1e-12);
  EXPECT_GT(maxExact, 1e-4); // the period error is visible against the exact solution
  const double periodError = kOmega / wbar - 1.0;
  EXPECT_NEAR(periodError, std::pow(kOmega * dt, 2) / 12.0, 0.05 * periodError);
  // Velocity and acceleration of the first step: a0 = F/m.
  EXPECT_NEAR(r.acceleration[0], 10.0 / kM, 1e-12);
}

TEST(DirectTransient, NewmarkAndHhtConvergeAtSecondOrder) {
  const Fe fe(kSdofDeck);
  for (const auto& [method, alpha] :
       {std::pair{Integrator::Newmark, 0.0}, std::pair{Integrator::HHT, -0.1},
        std::pair{Integrator::HHT, -1.0 / 3.0}}) {
    double dt = 0.01, previous = sdofStepError(fe, method, alpha, dt, 1.0);
    for (int k = 0; k < 3; ++k) {
      dt /= 2;
      const double e = sdofStepError(fe, method, alpha, dt, 1.0);
      const double order = std::log2(previous / e);
      std::printf("%-7s alpha %+.4f  dt %.6f  max error %.3e  order %.3f\n",
                  solve::toString(method), alpha, dt, e, order);
      EXPECT_NEAR(order, 2.0, 0.1) << solve::toString(method) << " alpha " << alpha << " dt " << dt;
      previous = e;
    }
  }
}

TEST(DirectTransient, HhtDampsHighFrequenciesNewmarkDoesNot) {
  // Free vibration with ωΔt = 10 (under-resolved): Newmark keeps the amplitude, HHT-α with
  // α = -0.3 removes most of it within 20 steps (spectral radius ρ∞ = (1+α)/(1-α) ≈ 0.54).
  const Fe fe(kSdofDeck);
  TransientOptions o = options(0.5, 20.0);
  o.u0 = Eigen::VectorXd::Constant(1, 1.0);
  const TransientResult nm = fe.run({}, o);
  o.method = Integrator::HHT;
  o.alpha = -0.3;
  const TransientResult hht = fe.run({}, o);
  ASSERT_EQ(nm.status, solve::TransientStatus::Success);
  ASSERT_EQ(hht.status, solve::TransientStatus::Success);
  const double eNm = nm.strainEnergy.back() + nm.kineticEnergy.back();
  const double eHht = hht.strainEnergy.back() + hht.kineticEnergy.back();
  EXPECT_NEAR(eNm, 0.5 * kK, 1e-9 * kK);
  EXPECT_LT(eHht, 1e-6 * 0.5 * kK);
  // Well resolved (ωΔt = 0.02), HHT's numerical damping is tiny: energy kept to 1e-4.
  TransientOptions fine = options(0.001, 1.0);
  fine.method = Integrator::HHT;
  fine.alpha = -0.3;
  fine.u0 = o.u0;
  const TransientResult h2 = fe.run({}, fine);
  EXPECT_NEAR(h2.strainEnergy.back() + h2.kineticEnergy.back(), 0.5 * kK, 1e-4 * 0.5 * kK);
}

TEST(DirectTransient, UndampedNewmarkConservesEnergyOfABeam) {
  // Free vibration of the coupled-mass cantilever released from its static tip-load shape
  // v = P x² (3L - x)/(6EI), θz = dv/dx = P x (2L - x)/(2EI) (nodally exact for this mesh).
  fem::UniformBeamSpec spec = cantileverSpec();
  const Fe fe(fem::uniformBeamDeck(spec));
  const int n = static_cast<int>(fe.a.dofs.size());
  const double P = 10.0, L = 10.0, EI = cantileverEI();
  Eigen::VectorXd u0 = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    const double x = fe.model.grids.at(fe.a.dofs[i].grid).position.x();
    if (fe.a.dofs[i].component == 2) u0[i] = P * x * x * (3 * L - x) / (6 * EI);
    if (fe.a.dofs[i].component == 6) u0[i] = P * x * (2 * L - x) / (2 * EI);
  }
  TransientOptions o = options(0.002, 2.0);
  o.u0 = u0;
  const TransientResult r = fe.run({}, o);
  ASSERT_EQ(r.status, solve::TransientStatus::Success) << r.message;
  EXPECT_TRUE(r.exactInitialAcceleration);
  const double e0 = r.strainEnergy[0] + r.kineticEnergy[0];
  EXPECT_GT(e0, 0.0);
  double maxKinetic = 0;
  for (size_t k = 0; k < r.time.size(); ++k) {
    EXPECT_NEAR(r.strainEnergy[k] + r.kineticEnergy[k], e0, 1e-10 * e0) << r.time[k];
    maxKinetic = std::max(maxKinetic, r.kineticEnergy[k]);
  }
  EXPECT_GT(maxKinetic, 0.5 * e0); // energy does move between strain and kinetic
  EXPECT_NEAR(e0, 0.5 * P * P * L * L * L / (3 * EI), 1e-9 * e0); // ½ P δ_tip
  // Mass-proportional damping C = a M takes energy out as e^{-a t} in every mode.
  o.rayleighAlpha = 1.0;
  const TransientResult d = fe.run({}, o);
  const double e2 = d.strainEnergy.back() + d.kineticEnergy.back();
  EXPECT_LT(e2, 0.25 * e0);
  EXPECT_GT(e2, 0.05 * e0);
}

TEST(DirectTransient, CantileverStepTipLoadMeanIsStaticAndSpcForcesBalance) {
  const fem::UniformBeamSpec spec = cantileverSpec();
  const Fe fe(fem::uniformBeamDeck(spec));
  const double P = 10.0, L = 10.0;
  TransientOptions o = options(0.001, 10.0); // 20 fundamental periods
  o.outputInterval = 0.002;
  const TransientResult r = fe.run({{21, 2, ForceHistory::parse("step:10")}}, o);
  ASSERT_EQ(r.status, solve::TransientStatus::Success) << r.message;
  ASSERT_EQ(r.gridIds.size(), 21u);
  const size_t tip = 20;
  ASSERT_EQ(r.gridIds[tip], 21);

  // Time mean of the tip deflection (trapezoid) -> P L³ / 3EI.
  const double statics = P * L * L * L / (3.0 * cantileverEI());
  double mean = 0;
  for (size_t k = 0; k + 1 < r.time.size(); ++k)
    mean += 0.5 * (disp(r, k, tip, 2) + disp(r, k + 1, tip, 2)) * (r.time[k + 1] - r.time[k]);
  mean /= r.time.back();
  EXPECT_NEAR(mean, statics, 0.01 * statics);
  double peak = 0;
  for (size_t k = 0; k < r.time.size(); ++k) peak = std::max(peak, disp(r, k, tip, 2));
  EXPECT_GT(peak, 1.8 * statics); // dynamic overshoot of a suddenly applied load (≈ 2x)
  EXPECT_LT(peak, 2.1 * statics);

  // SPC force at the root T2 = -(applied - Σ m ü): with D_y the rigid y-translation,
  // Σ m ü = D_yᵀ M_gg ü_g, from the output accelerations and an independent assembly.
  int row = -1;
  for (size_t i = 0; i < r.spcDofs.size(); ++i)
    if (r.spcDofs[i] == fem::Dof{1, 2}) row = static_cast<int>(i);
  ASSERT_GE(row, 0);
  const int ng = fe.g.dofs.size();
  Eigen::VectorXd dy = Eigen::VectorXd::Zero(ng);
  for (int gi = 0; gi < ng; ++gi)
    if (fe.g.dofs.dof(gi).component == 2) dy[gi] = 1.0;
  const Eigen::VectorXd Mdy = fe.g.M * dy;
  double worst = 0;
  for (size_t k = 0; k < r.time.size(); ++k) {
    double inertia = 0;
    for (size_t i = 0; i < r.gridIds.size(); ++i)
      for (int c = 0; c < 6; ++c)
        inertia += Mdy[fe.g.dofs.index(r.gridIds[i], c + 1)] *
                   r.acceleration[(k * r.gridIds.size() + i) * 6 + c];
    const double reaction = r.spcForces[k * r.spcDofs.size() + row];
    worst = std::max(worst, std::abs(reaction + (P - inertia)));
  }
  EXPECT_LT(worst, 1e-8 * P);
}

TEST(DirectTransient, ElementEndForcesOfADampedCantileverReachStatics) {
  // Heavy Rayleigh damping (with HHT-α, whose numerical damping removes the stiff overdamped
  // roots that the trapezoidal rule would leave ringing): after 20 s the beam is at rest
  // under the tip load, so each
  // element's shear V1 = P and moment M1(x) = -P (L - x) (solve/ElementForces.hpp convention),
  // the root reactions are -P and -P L, and the tip deflection is P L³ / 3EI.
  const Fe fe(fem::uniformBeamDeck(cantileverSpec()));
  const double P = 10.0, L = 10.0;
  TransientOptions o = options(0.005, 20.0);
  o.method = Integrator::HHT;
  o.alpha = -0.3;
  o.rayleighAlpha = 5.0;
  o.rayleighBeta = 0.002;
  o.outputInterval = 1.0;
  const TransientResult r = fe.run({{21, 2, ForceHistory::parse("step:10")}}, o);
  ASSERT_EQ(r.status, solve::TransientStatus::Success) << r.message;
  ASSERT_EQ(r.elementIds.size(), 20u);
  const size_t last = r.time.size() - 1;
  EXPECT_DOUBLE_EQ(r.time[last], 20.0);
  const double* f = r.elementForces.data() + last * 20 * 12;
  for (size_t e = 0; e < 20; ++e) {
    const auto& bar = fe.model.beams.at(r.elementIds[e]);
    const double xa = fe.model.grids.at(bar.ga).position.x();
    const double xb = fe.model.grids.at(bar.gb).position.x();
    const double* fe12 = f + 12 * e;
    using solve::EndForce;
    auto at = [&](int end, EndForce q) { return fe12[6 * end + static_cast<int>(q)]; };
    for (int end = 0; end < 2; ++end) {
      EXPECT_NEAR(at(end, EndForce::Shear1), P, 1e-6 * P) << "element " << r.elementIds[e];
      EXPECT_NEAR(at(end, EndForce::Axial), 0.0, 1e-6 * P);
      EXPECT_NEAR(at(end, EndForce::Shear2), 0.0, 1e-6 * P);
      EXPECT_NEAR(at(end, EndForce::Moment2), 0.0, 1e-6 * P * L);
      EXPECT_NEAR(at(end, EndForce::Torque), 0.0, 1e-6 * P * L);
    }
    EXPECT_NEAR(at(0, EndForce::Moment1), -P * (L - xa), 1e-6 * P * L);
    EXPECT_NEAR(at(1, EndForce::Moment1), -P * (L - xb), 1e-6 * P * L);
  }
  const double statics = P * L * L * L / (3.0 * cantileverEI());
  EXPECT_NEAR(disp(r, last, 20, 2), statics, 1e-6 * statics);
  for (size_t i = 0; i < r.spcDofs.size(); ++i) {
    const double v = r.spcForces[last * r.spcDofs.size() + i];
    if (r.spcDofs[i] == fem::Dof{1, 2}) {
      EXPECT_NEAR(v, -P, 1e-6 * P);
    }
    if (r.spcDofs[i] == fem::Dof{1, 6}) {
      EXPECT_NEAR(v, -P * L, 1e-6 * P * L);
    }
  }
}

TEST(DirectTransient, ElementForcesAreFrameIndependent) {
  // The same cantilever along basic y with grids in a rotated CD frame: the end forces in
  // element axes must not change (checks the CD and element-axis rotations).
  const fem::UniformBeamSpec spec = cantileverSpec();
  const Fe ref(fem::uniformBeamDeck(spec));
  std::string text = R"(
$ flexdyn units: length=ft mass=slug time=s force=lbf
SPC = 1
BEGIN BULK
PARAM,COUPMASS,1
CORD2R,5,,0.,0.,0.,0.,0.,1.
,0.6,0.8,0.
MAT1,1,6.3868722232E+04,,0.3,5.0000000000E-01
PBAR,1,1,1.0,1.0,1.0,2.0
SPC1,1,123456,1
)";
  for (int i = 0; i <= 20; ++i)
    text += "GRID," + std::to_string(i + 1) + ",,0.," + std::to_string(0.5 * i) + ",0.,5\n";
  for (int i = 1; i <= 20; ++i) // orientation -x so that element y = -basic x, z = basic z
    text += "CBAR," + std::to_string(i) + ",1," + std::to_string(i) + "," + std::to_string(i + 1) +
            ",-0.6,0.8,0.\n";
  text += "ENDDATA\n";
  const Fe rot(text, "rotated.bdf");
  // Static-like check through the recovery map only: load the rotated model with the tip
  // load along element y (basic -x), expressed in the CD frame of grid 21 (axes x' = (0.6,0.8)
  // and y' = (-0.8, 0.6)): -x = -0.6 x' + 0.8 y'.
  TransientOptions o = options(0.01, 0.5);
  const TransientResult a = ref.run({{21, 2, ForceHistory::parse("step:1")}}, o);
  const TransientResult b = rot.run(
      {{21, 1, ForceHistory::parse("step:-0.6")}, {21, 2, ForceHistory::parse("step:0.8")}}, o);
  ASSERT_EQ(a.status, solve::TransientStatus::Success) << a.message;
  ASSERT_EQ(b.status, solve::TransientStatus::Success) << b.message;
  ASSERT_EQ(a.elementForces.size(), b.elementForces.size());
  double scale = 0, diff = 0;
  for (size_t i = 0; i < a.elementForces.size(); ++i) {
    scale = std::max(scale, std::abs(a.elementForces[i]));
    diff = std::max(diff, std::abs(a.elementForces[i] - b.elementForces[i]));
  }
  EXPECT_GT(scale, 1.0);
  EXPECT_LT(diff, 1e-8 * scale);
}

TEST(DirectTransient, Figure14FreeBeamQuarterSpanShear) {
  // The report's Figure 14 model (data/decks/fig14_free_beam.bdf): unit step at mid-span of a
  // free-free beam, 10 slug, 20 ft. The quarter-span shear oscillates about the rigid-body
  // value V = (outboard mass) * F / M = 2.5 * 1 / 10 = 0.25 (docs/validation.md).
  const fs::path deck = fs::path(FLEXDYN_SOURCE_DIR) / "data/decks/fig14_free_beam.bdf";
  const fem::Model model = fem::readDeck(deck.string());
  const fem::StructuralMatrices g = fem::assemble(model);
  const fem::ConstrainedSystem a = fem::applyConstraints(model, g);
  TransientOptions o = options(0.0005, 2.0);
  o.outputInterval = 0.001;
  o.elements = {10, 11};
  o.grids = {10, 11, 12, 21};
  const TransientResult r =
      solve::solveDirectTransient(model, g, a, {{21, 2, ForceHistory::parse("step:1")}}, o);
  ASSERT_EQ(r.status, solve::TransientStatus::Success) << r.message;
  const size_t nt = r.time.size();
  // V1 of element 10 at end B (x = 5-) and of element 11 at end A (x = 5+).
  auto shear = [&](size_t k, size_t e, int end) {
    return r.elementForces[(k * 2 + e) * 12 + 6 * end + static_cast<int>(solve::EndForce::Shear1)];
  };
  // Grid 11 in equilibrium: (M ü)_11,y + V1(10, B) - V1(11, A) = 0 at every output, with the
  // coupled mass row of grid 11 (grids 10, 11, 12) from an independent assembly.
  const int row = g.dofs.index(11, 2);
  double worst = 0, mean = 0, peak = 0;
  for (size_t k = 0; k < nt; ++k) {
    double inertia = 0;
    for (size_t i = 0; i < 3; ++i) // output grids 10, 11, 12
      for (int c = 0; c < 6; ++c)
        inertia += g.M.coeff(row, g.dofs.index(r.gridIds[i], c + 1)) *
                   r.acceleration[(k * r.gridIds.size() + i) * 6 + c];
    worst = std::max(worst, std::abs(inertia + shear(k, 0, 1) - shear(k, 1, 0)));
    if (k > 0) mean += 0.5 * (shear(k, 0, 1) + shear(k - 1, 0, 1)) * (r.time[k] - r.time[k - 1]);
    peak = std::max(peak, std::abs(shear(k, 0, 1)));
  }
  EXPECT_LT(worst, 1e-9);
  mean /= r.time.back();
  EXPECT_NEAR(mean, 0.2375, 0.02); // rigid share of grids 1..10: 2.375 slug x 0.1 ft/s^2
  EXPECT_GT(peak, 0.3);
  EXPECT_LT(peak, 0.8);
  // Rigid-body check: mean acceleration of the beam F/M = 0.1 -> mid-span displacement
  // ~ 0.05 t² plus the elastic part.
  const double yMid = r.displacement[((nt - 1) * 4 + 3) * 6 + 1];
  EXPECT_NEAR(yMid, 0.05 * 4.0, 0.1 * 0.2);
}

TEST(DirectTransient, LumpedMassUsesRegularisedInitialAcceleration) {
  fem::UniformBeamSpec spec = cantileverSpec();
  spec.coupledMass = false; // rotations massless: M singular
  const Fe fe(fem::uniformBeamDeck(spec));
  TransientOptions o = options(0.001, 4.0);
  const TransientResult r = fe.run({{21, 2, ForceHistory::parse("step:10")}}, o);
  ASSERT_EQ(r.status, solve::TransientStatus::Success) << r.message;
  EXPECT_FALSE(r.exactInitialAcceleration);
  double mean = 0;
  for (size_t k = 0; k + 1 < r.time.size(); ++k)
    mean += 0.5 * (disp(r, k, 20, 2) + disp(r, k + 1, 20, 2)) * 0.001;
  mean /= r.time.back();
  const double statics = 10.0 * 1000.0 / (3.0 * cantileverEI());
  EXPECT_NEAR(mean, statics, 0.02 * statics);
}

TEST(DirectTransient, TimeLoopDoesNotAllocate) {
  const Fe fe(fem::uniformBeamDeck(cantileverSpec()));
  TransientOptions o = options(0.001, 0.5);
  o.outputInterval = 0.01;
  o.rayleighAlpha = 0.1;
  o.rayleighBeta = 1e-4;
  o.method = Integrator::HHT;
  o.alpha = -0.1;
  long first = -1, last = -1;
  o.afterStep = [&](long step) {
    if (step == 1) first = test::allocationCount();
    last = test::allocationCount();
  };
  const TransientResult r =
      fe.run({{21, 2, ForceHistory::parse("step:1 + triangle:10:0.1@0.05")}}, o);
  ASSERT_EQ(r.status, solve::TransientStatus::Success) << r.message;
  EXPECT_EQ(r.steps, 500);
  EXPECT_EQ(r.time.size(), 51u);
  EXPECT_EQ(r.factorizations, 1);
  EXPECT_EQ(last - first, 0) << "allocations in steps 2.." << r.steps;
}

TEST(DirectTransient, BadInputIsTyped) {
  const Fe fe(kSdofDeck);
  auto throws = [&](const std::vector<NodalLoad>& l, const TransientOptions& o) {
    EXPECT_THROW(fe.run(l, o), solve::TransientInputError);
  };
  throws({{99, 1, ForceHistory::parse("step:1")}}, options(0.01, 1));
  throws({{1, 7, ForceHistory::parse("step:1")}}, options(0.01, 1));
  throws({}, options(0.0, 1));
  throws({}, options(0.01, -1));
  TransientOptions o = options(0.01, 1);
  o.outputInterval = 0.015;
  throws({}, o);
  o = options(0.01, 1);
  o.method = Integrator::HHT;
  o.alpha = -0.5;
  throws({}, o);
  o = options(0.01, 1);
  o.grids = {5};
  throws({}, o);
  o = options(0.01, 1);
  o.elements = {1}; // a CELAS2, not a bar
  throws({}, o);
  o = options(0.01, 1);
  o.u0 = Eigen::VectorXd::Zero(3);
  throws({}, o);
  // A load on a constrained DOF goes into its SPC force: r = -f.
  const TransientResult r = fe.run({{1, 2, ForceHistory::parse("step:3")}}, options(0.01, 0.1));
  ASSERT_EQ(r.status, solve::TransientStatus::Success);
  const size_t last = (r.time.size() - 1) * r.spcDofs.size();
  bool found = false;
  for (size_t i = 0; i < r.spcDofs.size(); ++i)
    if (r.spcDofs[i] == fem::Dof{1, 2}) {
      EXPECT_DOUBLE_EQ(r.spcForces[last + i], -3.0);
      found = true;
    }
  EXPECT_TRUE(found);
}

TEST(DirectTransient, NonFiniteLoadStopsWithStepAndTime) {
  // A table cannot hold NaN, but a huge load overflows: the run stops, names the step.
  const Fe fe(kSdofDeck);
  const TransientResult r =
      fe.run({{1, 1, ForceHistory::parse("step:1 + step:1.7e308@0.045 + step:1.7e308@0.045")}},
             options(0.01, 1.0));
  EXPECT_EQ(r.status, solve::TransientStatus::NonFinite);
  EXPECT_NE(r.message.find("step 5 (t = 0.05)"), std::string::npos) << r.message;
  EXPECT_EQ(r.time.size(), 5u); // t = 0 .. 0.04 kept, nothing non-finite stored
  for (double x : r.displacement) EXPECT_TRUE(std::isfinite(x));
}

TEST(DirectTransient, MechanismFailsFactorisation) {
  // A spring between two grids with mass on neither: K is singular (rigid translation) and
  // M is zero there, so K_eff = K - σM is singular whatever the step.
  const Fe fe(R"(
BEGIN BULK
PARAM,AUTOSPC,NO
GRID,1,,0.,0.,0.,,23456
GRID,2,,1.,0.,0.,,23456
CELAS2,1,400.,1,1,2,1
ENDDATA
)");
  const TransientResult r = fe.run({}, options(0.01, 0.1));
  EXPECT_EQ(r.status, solve::TransientStatus::FactorizationFailed);
  EXPECT_NE(r.message.find("CHOLMOD"), std::string::npos) << r.message;
}

TEST(DirectTransient, ResultsFileRoundTrip) {
  const Fe fe(fem::uniformBeamDeck(cantileverSpec()));
  TransientOptions o = options(0.01, 0.2);
  o.grids = {11, 21};
  const TransientResult r = fe.run({{21, 2, ForceHistory::parse("half-sine:5:0.1")}}, o);
  ASSERT_EQ(r.status, solve::TransientStatus::Success);
  const fs::path file =
      fs::temp_directory_path() / ("flexdyn-dt-" + std::to_string(::getpid()) + ".h5");
  solve::writeTransientResults(file, fe.model, o, r, {"flexdyn test", "21,2,half-sine:5:0.1", ""});
  namespace h5 = synth::detail;
  h5::Object f = h5::openReadOnly(file.string());
  const auto time = h5::readDoubles(f, "time");
  EXPECT_EQ(time.values, r.time);
  const h5::Object grids = h5::openChild(f, "grids");
  const auto d = h5::readDoubles(grids, "displacement");
  ASSERT_EQ(d.dims, (std::vector<hsize_t>{21, 2, 6}));
  EXPECT_EQ(d.values, r.displacement);
  EXPECT_EQ(h5::readInts(grids, "id").values, (std::vector<std::int64_t>{11, 21}));
  const h5::Object els = h5::openChild(f, "elements");
  const auto ef = h5::readDoubles(els, "forces");
  ASSERT_EQ(ef.dims, (std::vector<hsize_t>{21, 20, 12}));
  EXPECT_EQ(ef.values, r.elementForces);
  const h5::Object spc = h5::openChild(f, "spc_forces");
  const auto dofs = h5::readInts(spc, "dofs");
  ASSERT_EQ(dofs.dims, (std::vector<hsize_t>{r.spcDofs.size(), 2}));
  EXPECT_EQ(dofs.values[0], r.spcDofs[0].grid);
  EXPECT_EQ(h5::readDoubles(spc, "values").values, r.spcForces);
  EXPECT_EQ(h5::readStringAttribute(f, "method"), "newmark");
  EXPECT_EQ(h5::readStringAttribute(f, "units_length"), "ft");
  EXPECT_DOUBLE_EQ(h5::readDoubleAttribute(f, "dt"), 0.01);
  const h5::Object disp = h5::openChild(grids, "displacement");
  EXPECT_EQ(h5::readStringAttribute(disp, "units"), "ft (components 1-3), rad (components 4-6)");
  fs::remove(file);
  // A failed result is refused.
  TransientResult bad = r;
  bad.status = solve::TransientStatus::NonFinite;
  EXPECT_THROW(solve::writeTransientResults(file, fe.model, o, bad, {}), std::invalid_argument);
  EXPECT_FALSE(fs::exists(file));
}
