// The direct transient streamed to its results file (solve/TransientResultsFile.hpp): over
// several flushes the file holds, bit for bit, the run held in memory with the documented
// attributes; an interrupted run keeps its outputs and a checkpoint, and runs stopped at random
// steps and resumed from the file equal the uninterrupted run bit for bit (Newmark and HHT).
#include "solve/DirectTransient.hpp"

#include "fem/DeckReader.hpp"
#include "fem/ModelGenerators.hpp"
#include "solve/ResultsReader.hpp"
#include "solve/TransientResultsFile.hpp"
#include "synth/detail/Hdf5.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <csignal>
#include <filesystem>
#include <gtest/gtest.h>
#include <map>
#include <optional>
#include <random>

using namespace flexdyn;
namespace fs = std::filesystem;
namespace h5 = synth::detail;

namespace {

struct Fe {
  fem::Model model;
  fem::StructuralMatrices g;
  fem::ConstrainedSystem a;
  explicit Fe(fem::Model m)
      : model(std::move(m)), g(fem::assemble(model)), a(fem::applyConstraints(model, g)) {}
  solve::TransientResult run(const std::vector<solve::NodalLoad>& loads,
                             const solve::TransientOptions& o) const {
    return solve::solveDirectTransient(model, g, a, loads, o);
  }
};

using Contents = std::map<std::string, std::pair<std::vector<hsize_t>, std::vector<double>>>;

/// Every dataset of `file` but the checkpoint, with its dims and values (ids as doubles).
Contents contents(const fs::path& file) {
  Contents out;
  const solve::ResultsReader r(file);
  const h5::Object f = h5::openReadOnly(file.string());
  for (const std::string& p : r.datasets()) {
    if (p.rfind("/checkpoint/", 0) == 0) continue;
    if (p.ends_with("/id") || p.ends_with("/dofs")) {
      const size_t slash = p.rfind('/');
      const auto ints = h5::readInts(h5::openChild(f, p.substr(1, slash - 1)), p.substr(slash + 1));
      out[p] = {ints.dims, {ints.values.begin(), ints.values.end()}};
    } else {
      const auto x = r.read(p);
      out[p] = {{x.dims.begin(), x.dims.end()}, x.values};
    }
  }
  return out;
}

class TransientStreaming : public ::testing::Test {
protected:
  static void SetUpTestSuite() { dir_ = test::emptyDirectory("flexdyn-transient-streaming"); }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
};

fs::path TransientStreaming::dir_;

/// The interrupt flag, set as a signal handler would.
volatile std::sig_atomic_t stopFlag = 0;

TEST_F(TransientStreaming, StreamedFileEqualsTheRunHeldInMemory) {
  // Grids, scalar points, bars, SPCs and dampers; 701 outputs: two flushes of 256 and the rest.
  const Fe fe(fem::readDeck(std::string(FLEXDYN_SOURCE_DIR) +
                            "/data/decks/every_card/every_card_free.bdf"));
  const std::vector<solve::NodalLoad> loads{
      {5, 2, solve::ForceHistory::parse("step:1")},
      {101, 0, solve::ForceHistory::parse("half-sine:2:0.01")}};
  solve::TransientOptions o;
  o.dt = 0.001;
  o.duration = 0.7;
  const solve::TransientResult held = fe.run(loads, o);
  ASSERT_EQ(held.status, solve::TransientStatus::Success) << held.message;
  ASSERT_EQ(held.time.size(), 701u);
  ASSERT_FALSE(held.scalarPointIds.empty());
  ASSERT_FALSE(held.elementIds.empty());
  ASSERT_FALSE(held.spcDofs.empty());

  const fs::path file = dir_ / "streamed.h5";
  solve::TransientResult streamed;
  {
    solve::TransientResultsFile out(file, fe.model, o, {"flexdyn test", "5,2,step:1", "cmd"});
    solve::TransientOptions so = o;
    so.sink = &out;
    streamed = fe.run(loads, so);
    EXPECT_EQ(out.flushRows(), 256u);
    ASSERT_EQ(streamed.status, solve::TransientStatus::Success) << streamed.message;
    EXPECT_TRUE(streamed.time.empty()); // the history went to the file
    EXPECT_TRUE(streamed.displacement.empty());
    out.finish(streamed);
  }
  const auto c = contents(file);
  const auto expect = [&](const std::string& p, std::vector<hsize_t> dims,
                          const std::vector<double>& values) {
    ASSERT_TRUE(c.count(p)) << p;
    EXPECT_EQ(c.at(p).first, dims) << p;
    EXPECT_EQ(c.at(p).second, values) << p; // bit for bit
  };
  const hsize_t nt = 701, ng = held.gridIds.size(), np = held.scalarPointIds.size(),
                ne = held.elementIds.size(), ns = held.spcDofs.size();
  expect("/time", {nt}, held.time);
  expect("/grids/id", {ng}, {held.gridIds.begin(), held.gridIds.end()});
  expect("/grids/displacement", {nt, ng, 6}, held.displacement);
  expect("/grids/velocity", {nt, ng, 6}, held.velocity);
  expect("/grids/acceleration", {nt, ng, 6}, held.acceleration);
  expect("/scalar_points/id", {np}, {held.scalarPointIds.begin(), held.scalarPointIds.end()});
  expect("/scalar_points/displacement", {nt, np}, held.scalarDisplacement);
  expect("/scalar_points/velocity", {nt, np}, held.scalarVelocity);
  expect("/scalar_points/acceleration", {nt, np}, held.scalarAcceleration);
  expect("/elements/id", {ne}, {held.elementIds.begin(), held.elementIds.end()});
  expect("/elements/forces", {nt, ne, 12}, held.elementForces);
  expect("/spc_forces/values", {nt, ns}, held.spcForces);
  expect("/energy/kinetic", {nt}, held.kineticEnergy);
  expect("/energy/strain", {nt}, held.strainEnergy);
  std::vector<double> dofs;
  for (const fem::Dof& d : held.spcDofs)
    dofs.insert(dofs.end(), {double(d.grid), double(d.component)});
  expect("/spc_forces/dofs", {ns, 2}, dofs);
  EXPECT_EQ(c.size(), 15u);

  // The attributes of the layout, as the in-memory writer wrote them, and the status.
  const h5::Object f = h5::openReadOnly(file.string());
  EXPECT_EQ(h5::readStringAttribute(f, "status"), "complete");
  EXPECT_EQ(h5::readStringAttribute(f, "kind"), "direct-transient");
  EXPECT_EQ(h5::readStringAttribute(f, "format"), "flexdyn-results");
  EXPECT_EQ(h5::readIntAttribute(f, "schema_version"), 1);
  EXPECT_EQ(h5::readStringAttribute(f, "method"), "newmark");
  EXPECT_EQ(h5::readDoubleAttribute(f, "dt"), 0.001);
  EXPECT_EQ(h5::readDoubleAttribute(f, "duration"), 0.7);
  EXPECT_EQ(h5::readDoubleAttribute(f, "output_interval"), 0.001);
  EXPECT_EQ(h5::readDoubleAttribute(f, "newmark_beta"), 0.25);
  EXPECT_EQ(h5::readDoubleAttribute(f, "newmark_gamma"), 0.5);
  EXPECT_EQ(h5::readDoubleAttribute(f, "hht_alpha"), 0.0);
  EXPECT_EQ(h5::readIntAttribute(f, "steps"), 700);
  EXPECT_EQ(h5::readIntAttribute(f, "viscous_dampers"),
            static_cast<std::int64_t>(fe.model.dampers.size()));
  EXPECT_EQ(h5::readStringAttribute(f, "initial_acceleration"),
            held.exactInitialAcceleration ? "exact" : "regularised");
  EXPECT_EQ(h5::readStringAttribute(f, "loads"), "5,2,step:1");
  EXPECT_EQ(h5::readStringAttribute(f, "command"), "cmd");
  EXPECT_EQ(h5::readStringAttribute(h5::openChild(f, "elements"), "frame"),
            "element axes (CBAR/CBEAM x, y, z)");
  EXPECT_NE(
      h5::readStringAttribute(h5::openChild(h5::openChild(f, "elements"), "forces"), "columns")
          .find("axial_a"),
      std::string::npos);
  EXPECT_FALSE(h5::hasLink(f, "checkpoint")); // a complete run keeps none
}

/// Stops a run of the Table 2 cantilever at random steps through the interrupt flag, resumes
/// each from its results file and compares it with the uninterrupted run, bit for bit.
void stopAndResume(solve::Integrator method, const fs::path& dir, unsigned seed) {
  fem::UniformBeamSpec spec;
  spec.planar = true;
  const Fe fe(fem::readDeckText(fem::uniformBeamDeck(spec), "beam.bdf"));
  const std::vector<solve::NodalLoad> loads{
      {21, 2, solve::ForceHistory::parse("step:1 + triangle:10:0.05@0.02")}};
  solve::TransientOptions o;
  o.dt = 0.001;
  o.duration = 0.601; // the last output off the stride
  o.outputInterval = 0.003;
  o.method = method;
  o.alpha = method == solve::Integrator::HHT ? -0.1 : 0.0;
  o.rayleighBeta = 1e-4;
  o.checkpointInterval = 0.05;
  const auto write = [&](const fs::path& file, const solve::TransientState* from,
                         const volatile std::sig_atomic_t* flag) {
    std::optional<solve::TransientResultsFile> out;
    if (from)
      out.emplace(file, *from);
    else
      out.emplace(file, fe.model, o, solve::TransientRunInfo{"test", "", ""});
    solve::TransientOptions so = o;
    so.sink = &*out;
    so.resume = from;
    so.interrupt = flag;
    const solve::TransientResult r = fe.run(loads, so);
    out->finish(r);
    return r;
  };
  const fs::path whole = dir / "whole.h5";
  ASSERT_EQ(write(whole, nullptr, nullptr).status, solve::TransientStatus::Success);
  std::mt19937 random(seed);
  for (int k = 0; k < 12; ++k) {
    const long at = std::uniform_int_distribution<long>(1, 600)(random);
    const fs::path cut = dir / "cut.h5";
    stopFlag = 0;
    solve::TransientOptions stopping = o;
    {
      solve::TransientResultsFile out(cut, fe.model, o, {"test", "", ""});
      stopping.sink = &out;
      stopping.interrupt = &stopFlag;
      stopping.afterStep = [at](long step) {
        if (step == at) stopFlag = SIGINT;
      };
      const solve::TransientResult r = fe.run(loads, stopping);
      ASSERT_EQ(r.status, solve::TransientStatus::Interrupted) << "step " << at;
      EXPECT_EQ(r.steps, at);
      EXPECT_NE(r.message.find("interrupted at step " + std::to_string(at)), std::string::npos)
          << r.message;
      out.finish(r);
    }
    {
      const solve::ResultsReader r(cut);
      EXPECT_EQ(r.status(), "interrupted");
      EXPECT_LE(r.time().back(), at * o.dt);
    }
    const solve::TransientState state = solve::readTransientCheckpoint(cut);
    EXPECT_EQ(state.step, at);
    ASSERT_EQ(write(cut, &state, nullptr).status, solve::TransientStatus::Success);
    const solve::ResultsReader resumed(cut);
    EXPECT_EQ(resumed.status(), "complete");
    const auto a = contents(whole), b = contents(cut);
    ASSERT_EQ(a.size(), b.size());
    for (const auto& [p, x] : a) {
      EXPECT_EQ(x.first, b.at(p).first) << p << ", stopped at step " << at;
      EXPECT_EQ(x.second, b.at(p).second) << p << ", stopped at step " << at;
    }
  }
}

TEST_F(TransientStreaming, NewmarkRunsStoppedAtRandomStepsAndResumedAreBitForBit) {
  stopAndResume(solve::Integrator::Newmark, dir_, 16);
}

TEST_F(TransientStreaming, HhtRunsStoppedAtRandomStepsAndResumedAreBitForBit) {
  stopAndResume(solve::Integrator::HHT, dir_, 17);
}

TEST_F(TransientStreaming, AStateThatDoesNotFitTheRunIsRefused) {
  const Fe fe(fem::readDeck(std::string(FLEXDYN_SOURCE_DIR) + "/data/decks/sdof_spring_mass.bdf"));
  solve::TransientOptions o;
  o.dt = 0.01;
  o.duration = 1;
  solve::TransientState s{5,
                          6,
                          0.05,
                          Eigen::VectorXd::Zero(3),
                          Eigen::VectorXd::Zero(3),
                          Eigen::VectorXd::Zero(3),
                          Eigen::VectorXd::Zero(3)};
  o.resume = &s;
  EXPECT_THROW(fe.run({}, o), solve::TransientInputError); // 3 DOFs for 1
  const Eigen::Index na = static_cast<Eigen::Index>(fe.a.dofs.size());
  s.u = s.v = s.a = s.f = Eigen::VectorXd::Zero(na);
  s.outputs = 3; // step 5 has 6 outputs before it
  EXPECT_THROW(fe.run({}, o), solve::TransientInputError);
  s.step = 100; // the last step: nothing to continue
  s.outputs = 101;
  EXPECT_THROW(fe.run({}, o), solve::TransientInputError);
}

} // namespace
