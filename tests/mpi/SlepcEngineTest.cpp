// The SLEPc engine (mpi::SlepcModeSolver) against the default engine (eig::RealModeSolver) on
// lattice decks: frequencies to 1e-10 relative, MAC > 0.9999 for distinct modes, principal
// angles for repeated ones and the rigid-body subspace, the same Sturm counts; the three request
// kinds, a repeated last eigenvalue, and the synth hook. CTest runs it on one rank and under
// `mpirun -n 2` (SlepcEngine.mpirun2); skipped when the engine cannot start.
#include "eigen/EigenError.hpp"
#include "eigen/RealModeSolver.hpp"
#include "fem/DeckReader.hpp"
#include "fem/ModelGenerators.hpp"
#include "fem/StructuralMatrices.hpp"
#include "mpi/MpiSession.hpp"
#include "mpi/SlepcEngineError.hpp"
#include "mpi/SlepcModeSolver.hpp"
#include "synth/ComponentModeBuilder.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cstdlib>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace flexdyn;
using Eigen::Index;
using SparseMatrix = Eigen::SparseMatrix<double>;

/// One MPI/SLEPc session for the whole program (MPI can be initialised only once).
class SlepcEnvironment : public ::testing::Environment {
public:
  void SetUp() override {
    try {
      session = std::make_unique<mpi::MpiSession>();
    } catch (const mpi::SlepcEngineError& e) {
      absent = e.what();
    }
  }
  void TearDown() override { session.reset(); }

  std::unique_ptr<mpi::MpiSession> session;
  std::string absent;
};

SlepcEnvironment* const environment =
    static_cast<SlepcEnvironment*>(::testing::AddGlobalTestEnvironment(new SlepcEnvironment));

#define REQUIRE_SLEPC()                                                                            \
  if (!environment->session) GTEST_SKIP() << "SLEPc engine absent: " << environment->absent

fem::Model latticeModel(bool clampBase) {
  fem::LatticeSpec spec;
  spec.nx = 5;
  spec.ny = 5;
  spec.nz = 8;
  spec.clampBase = clampBase;
  return fem::readDeckText(fem::latticeDeck(spec), "lattice.bdf");
}

struct Pencil {
  SparseMatrix K, M;
};

/// The a-set K and M that `flexdyn modes` solves.
Pencil latticePencil(bool clampBase) {
  const fem::Model model = latticeModel(clampBase);
  const fem::StructuralMatrices g = fem::assemble(model);
  const fem::ConstrainedSystem a = synth::constrainForModes(model, g, {});
  return {a.K, a.M};
}

const Pencil& clamped() {
  static const Pencil p = latticePencil(true);
  return p;
}

const Pencil& freeFree() {
  static const Pencil p = latticePencil(false);
  return p;
}

eig::RealModeResult defaultEngine(const Pencil& p, const eig::ModeRequest& request) {
  eig::RealModeSolver solver(p.K, p.M);
  return solver.solve(request);
}

eig::RealModeResult slepcEngine(const Pencil& p, const eig::ModeRequest& request) {
  mpi::SlepcModeSolver solver(*environment->session, p.K, p.M);
  return solver.solve(request);
}

/// Cosines of the principal angles between the M-orthonormal column spaces of A and B.
Eigen::VectorXd principalCosines(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                 const SparseMatrix& M) {
  const Eigen::MatrixXd C = A.transpose() * (M * B);
  return Eigen::JacobiSVD<Eigen::MatrixXd>(C).singularValues();
}

/// The SLEPc result against the reference: same count and Sturm count, zero modes span the same
/// space, elastic frequencies to 1e-10 relative, MAC > 0.9999 (principal angles in clusters).
void expectSameModes(const eig::RealModeResult& ref, const eig::RealModeResult& got,
                     const SparseMatrix& M) {
  ASSERT_TRUE(ref.ok()) << ref.message;
  ASSERT_TRUE(got.ok()) << got.message;
  ASSERT_EQ(got.size(), ref.size());
  EXPECT_EQ(got.sturmCount, ref.sturmCount);
  EXPECT_EQ(got.sturmCount, got.size());
  EXPECT_LT(got.backwardErrors.maxCoeff(), 1e-12);
  const Index zeros = eig::countZeroModes(ref.frequenciesHz, 1e-4);
  EXPECT_EQ(eig::countZeroModes(got.frequenciesHz, 1e-4), zeros);
  const Index k = ref.size();
  for (Index i = 0; i < k;) {
    Index j = i + 1;
    if (i < zeros)
      j = zeros; // the rigid-body subspace as one cluster
    else
      while (j < k &&
             ref.frequenciesHz(j) - ref.frequenciesHz(j - 1) <= 1e-6 * ref.frequenciesHz(j))
        ++j;
    for (Index c = i; c < j && c >= zeros; ++c)
      EXPECT_NEAR(got.frequenciesHz(c), ref.frequenciesHz(c), 1e-10 * ref.frequenciesHz(c))
          << "mode " << c + 1;
    const Eigen::VectorXd cosines =
        principalCosines(ref.shapes.middleCols(i, j - i), got.shapes.middleCols(i, j - i), M);
    const double mac = cosines.minCoeff() * cosines.minCoeff(); // MAC for a single mode
    EXPECT_GT(mac, 0.9999) << "modes " << i + 1 << ".." << j;
    i = j;
  }
}

TEST(SlepcEngine, ClampedLowestMatchesDefaultEngine) {
  REQUIRE_SLEPC();
  const auto request = eig::ModeRequest::lowest(20);
  const eig::RealModeResult ref = defaultEngine(clamped(), request);
  const eig::RealModeResult got = slepcEngine(clamped(), request);
  expectSameModes(ref, got, clamped().M);
  EXPECT_EQ(eig::countZeroModes(got.frequenciesHz, 1e-4), 0);
}

TEST(SlepcEngine, FreeFreeLowestIncludesTheSixRigidBodyModes) {
  REQUIRE_SLEPC();
  const auto request = eig::ModeRequest::lowest(16);
  const eig::RealModeResult ref = defaultEngine(freeFree(), request);
  const eig::RealModeResult got = slepcEngine(freeFree(), request);
  expectSameModes(ref, got, freeFree().M);
  EXPECT_EQ(eig::countZeroModes(got.frequenciesHz, 1e-4), 6);
}

TEST(SlepcEngine, RepeatedLastEigenvalueIsCompleted) {
  REQUIRE_SLEPC();
  // Two unconnected copies of the clamped lattice: every frequency twice. The lowest 3 end on
  // the first member of the second pair, which both engines complete: 4 modes.
  const Pencil& one = clamped();
  const Index n = one.K.rows();
  Pencil two{SparseMatrix(2 * n, 2 * n), SparseMatrix(2 * n, 2 * n)};
  std::vector<Eigen::Triplet<double>> k, m;
  for (const auto& [from, to] : {std::pair{&one.K, &k}, std::pair{&one.M, &m}})
    for (Index c = 0; c < n; ++c)
      for (SparseMatrix::InnerIterator it(*from, c); it; ++it)
        for (Index copy : {Index{0}, n}) to->emplace_back(it.row() + copy, c + copy, it.value());
  two.K.setFromTriplets(k.begin(), k.end());
  two.M.setFromTriplets(m.begin(), m.end());
  const auto request = eig::ModeRequest::lowest(3);
  const eig::RealModeResult ref = defaultEngine(two, request);
  const eig::RealModeResult got = slepcEngine(two, request);
  EXPECT_EQ(ref.size(), 4);
  EXPECT_EQ(got.size(), 4);
  expectSameModes(ref, got, two.M);
}

TEST(SlepcEngine, BandMatchesDefaultEngine) {
  REQUIRE_SLEPC();
  const eig::RealModeResult modes = defaultEngine(clamped(), eig::ModeRequest::lowest(20));
  ASSERT_TRUE(modes.ok());
  const Eigen::VectorXd& f = modes.frequenciesHz;
  const auto request = eig::ModeRequest::band(0.5 * (f(3) + f(4)), 0.5 * (f(15) + f(16)));
  const eig::RealModeResult ref = defaultEngine(clamped(), request);
  const eig::RealModeResult got = slepcEngine(clamped(), request);
  expectSameModes(ref, got, clamped().M);
  EXPECT_EQ(got.size(), 12);
}

TEST(SlepcEngine, BelowFrequencyMatchesDefaultEngineWithRigidBodyModes) {
  REQUIRE_SLEPC();
  const eig::RealModeResult modes = defaultEngine(freeFree(), eig::ModeRequest::lowest(20));
  ASSERT_TRUE(modes.ok());
  const auto request =
      eig::ModeRequest::belowFrequency(0.5 * (modes.frequenciesHz(13) + modes.frequenciesHz(14)));
  const eig::RealModeResult ref = defaultEngine(freeFree(), request);
  const eig::RealModeResult got = slepcEngine(freeFree(), request);
  expectSameModes(ref, got, freeFree().M);
  EXPECT_EQ(got.size(), 14);
  if (const int ranks = environment->session->size(); ranks > 1) { // a slice per rank
    mpi::SlepcModeSolver split(*environment->session, freeFree().K, freeFree().M, {},
                               {.partitions = ranks});
    expectSameModes(ref, split.solve(request), freeFree().M);
  }
}

TEST(SlepcEngine, RunsOnEveryRankOfTheJob) {
  REQUIRE_SLEPC();
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE"); // set by Open MPI's mpirun
  if (!size) GTEST_SKIP() << "not started by Open MPI's mpirun";
  EXPECT_EQ(environment->session->size(), std::atoi(size));
}

TEST(SlepcEngine, ComponentModeBuilderHookGivesTheSameComponent) {
  REQUIRE_SLEPC();
  const fem::Model model = latticeModel(false);
  synth::ModeExtractionOptions o;
  o.component = "lattice";
  o.nmodes = 12;
  const synth::ComponentModes ref = synth::extractComponentModes(model, o);
  o.engine = [](const SparseMatrix& K, const SparseMatrix& M, const eig::ModeRequest& request,
                const eig::RealModeOptions& ro) {
    mpi::SlepcModeSolver solver(*environment->session, K, M, ro);
    return solver.solve(request);
  };
  synth::ModeExtractionReport report;
  const synth::ComponentModes got = synth::extractComponentModes(model, o, &report);
  ASSERT_EQ(got.frequencyHz.size(), ref.frequencyHz.size());
  EXPECT_EQ(got.rigidBodyModes, ref.rigidBodyModes);
  EXPECT_EQ(report.solve.sturmCount, 12);
  for (Index i = ref.rigidBodyModes; i < ref.frequencyHz.size(); ++i)
    EXPECT_NEAR(got.frequencyHz(i), ref.frequencyHz(i), 1e-10 * ref.frequencyHz(i));
}

TEST(SlepcEngine, ImpossibleRequestsThrowAsTheDefaultEngine) {
  REQUIRE_SLEPC();
  mpi::SlepcModeSolver solver(*environment->session, clamped().K, clamped().M);
  EXPECT_THROW(solver.solve(eig::ModeRequest::lowest(0)), eig::EigenArgumentError);
  EXPECT_THROW(solver.solve(eig::ModeRequest::band(5.0, 1.0)), eig::EigenArgumentError);
  EXPECT_THROW(solver.solve(eig::ModeRequest::belowFrequency(-1.0)), eig::EigenArgumentError);
}

} // namespace
