// Mode selection criteria (cumulative MPF target, per-mode threshold of Table 6, fmax, list,
// first N, modal-gain target) on the Table 2 cantilever and on hand-made rankings, their
// errors, and the HDF5 round trip of participation/ and selection/; a constrained (planar)
// component against the 3-D free-free beam: rigid-body modes are never candidates.
#include "tests/synth/DenseComponent.hpp"

#include "fem/ModelGenerators.hpp"
#include "synth/ModalDatabase.hpp"
#include "synth/ModeSelection.hpp"

#include <algorithm>
#include <filesystem>
#include <gtest/gtest.h>
#include <unistd.h>

using namespace flexdyn;
using synth::Criterion;
using synth::Direction;

namespace {

/// The planar Table 2 deck, every mode, unit tip deflection. Bending modes (y) are columns
/// 0, 2, 4, 7, 10, 14, ... (axial modes sit in between).
const synth::ComponentModes& beam() {
  static const synth::ComponentModes c = test::denseComponent(
      std::string(FLEXDYN_SOURCE_DIR) + "/data/decks/table2_cantilever_planar.bdf",
      {"beam", 1, std::make_pair(41, 2)});
  return c;
}

const synth::InterfaceParticipation& participation() {
  static const synth::InterfaceParticipation p = synth::interfaceParticipation(beam(), 1);
  return p;
}

synth::Selection select(const synth::Ranking& r, Criterion c, double target = 0, int n = 0,
                        std::vector<std::int64_t> modes = {}) {
  synth::SelectionRequest q;
  q.criterion = c;
  q.target = target;
  q.nmodes = n;
  q.modes = std::move(modes);
  return synth::selectModes(r, q);
}

using Modes = std::vector<std::int64_t>;

} // namespace

// Table 2: five modes hold 0.919 of the y mass (Figure 16), so a 0.9 target takes the first
// five bending modes, and 0.93 needs the sixth (0.9326).
TEST(ModeSelection, CumulativeMpfTargetIsReached) {
  const synth::Ranking r = synth::mpfRanking(participation(), {Direction::Y});
  const synth::Selection s = select(r, Criterion::Target, 0.9);
  EXPECT_EQ(s.modes, (Modes{0, 2, 4, 7, 10}));
  EXPECT_EQ(s.criterion, "mpf y");
  EXPECT_DOUBLE_EQ(s.target, 0.9);
  EXPECT_NEAR(s.achieved, 0.919209, 2e-3 * 0.919209);
  EXPECT_GE(s.achieved, 0.9);
  const synth::Selection s6 = select(r, Criterion::Target, 0.93);
  EXPECT_EQ(s6.modes, (Modes{0, 2, 4, 7, 10, 14}));
  EXPECT_NEAR(s6.achieved, 0.932607, 2e-3 * 0.932607);
  // y and rz together: rz (root moment) converges faster, so y decides.
  const synth::Selection both = select(
      synth::mpfRanking(participation(), {Direction::Y, Direction::RZ}), Criterion::Target, 0.9);
  EXPECT_EQ(both.modes, s.modes);
  EXPECT_EQ(both.criterion, "mpf y,rz");
}

// Per column, the fewest modes (largest share first) reach the target; the union is kept.
TEST(ModeSelection, TargetIsTheUnionOfPerDirectionMinimalSets) {
  synth::Ranking r;
  r.measure = "mpf";
  r.modes = {0, 1, 2, 3};
  r.frequencyHz = Eigen::Vector4d(1, 2, 3, 4);
  r.share.resize(4, 2);
  r.share << 0.05, 0.70, //
      0.80, 0.01,        //
      0.10, 0.20,        //
      0.05, 0.09;
  r.columns = {"y", "rz"};
  const synth::Selection s = select(r, Criterion::Target, 0.85);
  EXPECT_EQ(s.modes, (Modes{0, 1, 2})); // y: {1, 2}; rz: {0, 2}
  EXPECT_NEAR(s.achieved, std::min(0.95, 0.91), 1e-12);
  EXPECT_EQ(select(r, Criterion::Target, 1.0).modes, (Modes{0, 1, 2, 3}));
}

TEST(ModeSelection, UnreachableTargetSaysWhatIsAchievable) {
  // 14 stored modes (the builder's usual request) hold 0.9192 of the y mass.
  synth::ComponentModes c = beam();
  c.shapes.conservativeResize(Eigen::NoChange, 14);
  c.frequencyHz.conservativeResize(14);
  c.generalizedMass.conservativeResize(14);
  c.damping.conservativeResize(14);
  const synth::Ranking r = synth::mpfRanking(synth::interfaceParticipation(c, 1), {Direction::Y});
  try {
    select(r, Criterion::Target, 0.95);
    FAIL();
  } catch (const synth::SelectionError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("unreachable in y"), std::string::npos) << m;
    EXPECT_NE(m.find("achievable: 0.9192"), std::string::npos) << m;
  }
  try { // the target as given, not rounded to 6 digits ("target 1 is unreachable")
    select(r, Criterion::Target, 0.99999999);
    FAIL();
  } catch (const synth::SelectionError& e) {
    EXPECT_NE(std::string(e.what()).find("target 0.99999999 is unreachable"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(select(r, Criterion::Target, 0.0), synth::ParticipationError);
  EXPECT_THROW(select(r, Criterion::Target, 1.5), synth::ParticipationError);
}

// Table 6: "modes with the highest modal participation of interaction load".
TEST(ModeSelection, PerModeThreshold) {
  const synth::Ranking r = synth::mpfRanking(participation(), {Direction::Y});
  const synth::Selection s = select(r, Criterion::Threshold, 0.01);
  EXPECT_EQ(s.modes, (Modes{0, 2, 4, 7, 10, 14})); // MPF_6 = 0.0134, MPF_7 = 0.0096
  EXPECT_EQ(s.criterion, "threshold mpf y");
  EXPECT_NEAR(s.achieved, 0.013398, 2e-3 * 0.013398);
  EXPECT_EQ(select(r, Criterion::Threshold, 0.1).modes, (Modes{0, 2}));
  try {
    select(r, Criterion::Threshold, 0.7);
    FAIL();
  } catch (const synth::SelectionError& e) {
    EXPECT_NE(std::string(e.what()).find("the largest is 0.613"), std::string::npos) << e.what();
  }
}

// The report's forcing rule: a pulse of period T needs the modes up to and beyond 1/T.
TEST(ModeSelection, FrequencyCutOff) {
  const synth::Ranking r = synth::mpfRanking(participation(), {Direction::Y});
  const synth::Selection s = select(r, Criterion::Fmax, 40.0);
  EXPECT_EQ(s.modes, (Modes{0, 1, 2, 3, 4})); // 2, 8.9 (axial), 12.5, 26.8 (axial), 35.1 Hz
  EXPECT_EQ(s.criterion, "fmax");
  EXPECT_NEAR(s.achieved, 35.095, 0.01);
  EXPECT_THROW(select(r, Criterion::Fmax, 1.0), synth::SelectionError);
  EXPECT_THROW(select(r, Criterion::Fmax, -1.0), synth::ParticipationError);
}

TEST(ModeSelection, ExplicitListAndFirstN) {
  const synth::Ranking r = synth::mpfRanking(participation(), {Direction::Y});
  const synth::Selection l = select(r, Criterion::List, 0, 0, {7, 0, 2});
  EXPECT_EQ(l.modes, (Modes{0, 2, 7}));
  EXPECT_EQ(l.criterion, "list");
  EXPECT_EQ(l.achieved, 3);
  EXPECT_THROW(select(r, Criterion::List, 0, 0, {0, 9999}), synth::SelectionError);
  EXPECT_THROW(select(r, Criterion::List, 0, 0, {2, 2}), synth::ParticipationError);
  EXPECT_THROW(select(r, Criterion::List), synth::ParticipationError);

  const synth::Selection n = select(r, Criterion::NModes, 0, 3);
  EXPECT_EQ(n.modes, (Modes{0, 1, 2}));
  EXPECT_EQ(n.criterion, "nmodes");
  EXPECT_EQ(n.target, 3);
  try {
    select(r, Criterion::NModes, 0, 100000);
    FAIL();
  } catch (const synth::SelectionError& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(r.modes.size()) + " are available"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(select(r, Criterion::NModes, 0, 0), synth::ParticipationError);
}

// Free-free: the gain ranking keeps flexible modes only, and a target picks the coupled ones.
TEST(ModeSelection, GainRankingOfAFreeFreeBeam) {
  const synth::ComponentModes c = test::planarFreeBeam("free");
  const synth::ModalGain g = synth::modalGain(c, {11, 1, {Direction::Y}, {Direction::Y}});
  const synth::Ranking r = synth::gainRanking(g);
  EXPECT_EQ(r.measure, "gain");
  EXPECT_EQ(r.modes.front(), c.rigidBodyModes);
  const synth::Selection sel = select(r, Criterion::Target, 0.95);
  EXPECT_EQ(sel.criterion, "gain y/y");
  EXPECT_GE(sel.achieved, 0.95);
  EXPECT_EQ(sel.modes.front(), 3); // first symmetric bending mode
  for (const auto m : sel.modes) EXPECT_GT(std::abs(c.shapes(6 * 10 + 1, m)), 1e-6) << m;
  EXPECT_THROW(select(r, Criterion::List, 0, 0, {0}), synth::SelectionError); // rigid-body
}

TEST(ModeSelection, CriterionNames) {
  EXPECT_EQ(synth::criterionFromString("mpf"), Criterion::Target);
  EXPECT_EQ(synth::criterionFromString("gain"), Criterion::Target);
  EXPECT_EQ(synth::criterionFromString("threshold"), Criterion::Threshold);
  EXPECT_EQ(synth::criterionFromString("fmax"), Criterion::Fmax);
  EXPECT_EQ(synth::criterionFromString("list"), Criterion::List);
  EXPECT_EQ(synth::criterionFromString("nmodes"), Criterion::NModes);
  EXPECT_FALSE(synth::criterionFromString("best"));
}

TEST(ModeSelection, ParticipationAndSelectionRoundTripThroughHdf5) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("flexdyn-select-" + std::to_string(::getpid()) + ".h5");
  std::filesystem::remove(path);
  synth::ComponentModes c = beam();
  const synth::InterfaceParticipation& p = participation();
  c.participation = p.toSchema();
  c.selection = select(synth::mpfRanking(p, {Direction::Y, Direction::RZ}), Criterion::Target, 0.9);
  {
    synth::ModalDatabase db = synth::ModalDatabase::create(path, c.units);
    db.writeComponent(c);
  }
  const synth::ComponentModes back = synth::ModalDatabase::open(path).readComponent("beam");
  ASSERT_TRUE(back.participation && back.selection);
  EXPECT_EQ(back.participation->modalForce, c.participation->modalForce);
  EXPECT_EQ(back.participation->modalMoment, c.participation->modalMoment);
  EXPECT_EQ(back.participation->effectiveMass, c.participation->effectiveMass);
  EXPECT_EQ(back.participation->mpf, c.participation->mpf);
  EXPECT_EQ(back.selection->modes, c.selection->modes);
  EXPECT_EQ(back.selection->criterion, "mpf y,rz");
  EXPECT_EQ(back.selection->target, 0.9);
  EXPECT_EQ(back.selection->achieved, c.selection->achieved);
  std::filesystem::remove(path);
}

// Constrained components: a planar free-free beam (out-of-plane DOFs 3, 4, 5 SPC'd at every grid,
// so 3 rigid-body modes: tx, ty, rz) against the same beam built 3-D (free-free, 6 rigid-body
// modes) restricted to its in-plane modes, identified by their shapes (no z, rx, ry motion).

namespace {

/// The free-free uniform beam, 20 elements; I2 = 3.7 I1 separates the out-of-plane bending
/// frequencies from the in-plane ones, so that no 3-D mode mixes the two planes.
synth::ComponentModes freeBeam(bool planar) {
  fem::UniformBeamSpec s;
  s.elements = 20;
  s.planar = planar;
  s.ratioI2 = 3.7;
  s.boundary = fem::UniformBeamSpec::Boundary::Free;
  synth::ComponentModes c =
      test::denseComponent(fem::readDeckText(fem::uniformBeamDeck(s), "free.bdf"),
                           {planar ? "deck" : "beam3d", std::nullopt, std::nullopt});
  // What `flexdyn modes` writes for a deck with SPCs but no clamped interface.
  if (planar) c.boundary = synth::Boundary::Constrained;
  return c;
}

const synth::ComponentModes& planarBeam() {
  static const synth::ComponentModes c = freeBeam(true);
  return c;
}

const synth::ComponentModes& spatialBeam() {
  static const synth::ComponentModes c = freeBeam(false);
  return c;
}

/// Elastic modes of `c` whose shapes stay in the x-y plane, in mode order.
Modes inPlaneElasticModes(const synth::ComponentModes& c) {
  Modes out;
  for (Eigen::Index i = c.rigidBodyModes; i < c.shapes.cols(); ++i) {
    double in = 0, off = 0;
    for (size_t r = 0; r < c.dofs.size(); ++r) {
      const double v = c.shapes(static_cast<Eigen::Index>(r), i);
      const int k = c.dofs[r].component;
      (k == 1 || k == 2 || k == 6 ? in : off) += v * v;
    }
    if (off < 1e-16 * in) out.push_back(i);
  }
  return out;
}

/// The Table 2 cantilever with every mode, mass-normalised.
synth::ComponentModes cantilever() {
  return test::denseComponent(std::string(FLEXDYN_SOURCE_DIR) +
                                  "/data/decks/table2_cantilever_planar.bdf",
                              {"beam", 1, std::nullopt});
}

/// `f()` throws a ParticipationError whose message contains `text`.
template <class F> void expectErrorContaining(F f, const std::string& text) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one containing: " << text;
  } catch (const synth::ParticipationError& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

} // namespace

TEST(ConstrainedSelection, ThePlanarBeamIsTheInPlaneHalfOfThe3DBeam) {
  const synth::ComponentModes &c = planarBeam(), &b = spatialBeam();
  ASSERT_EQ(c.rigidBodyModes, 3);
  ASSERT_EQ(b.rigidBodyModes, 6);
  const Modes in = inPlaneElasticModes(b);
  ASSERT_EQ(static_cast<Eigen::Index>(in.size()), c.shapes.cols() - 3); // 21 x 3 - 3 = 60
  for (size_t k = 0; k < in.size(); ++k)
    EXPECT_NEAR(c.frequencyHz[static_cast<Eigen::Index>(k) + 3], b.frequencyHz[in[k]],
                1e-8 * b.frequencyHz[in[k]])
        << k;
}

// The rigid-body modes are never ranked or selected: the first `rigidBodyModes` (3 planar,
// 6 free-free, 0 cantilever) are left out of every ranking. Before the fix a constrained
// component's tx, ty, rz modes were MPF candidates (ty carries all of the y mass) and kept by
// fmax, nmodes and lists.
TEST(ConstrainedSelection, RigidBodyModesAreNeverCandidates) {
  const synth::ComponentModes &c = planarBeam(), &b = spatialBeam();
  const synth::InterfaceParticipation p = synth::interfaceParticipation(c, 1);
  const synth::InterfaceParticipation q = synth::interfaceParticipation(b, 1);
  EXPECT_EQ(p.elasticModes.front(), 3);
  EXPECT_EQ(p.elasticModes.size(), 60u);
  EXPECT_EQ(q.elasticModes.front(), 6);
  EXPECT_EQ(synth::elasticModes(cantilever()).front(), 0);

  // fmax and nmodes: the planar elastic modes are the 3-D beam's in-plane ones.
  const synth::Ranking r = synth::frequencyRanking(p);
  EXPECT_EQ(r.modes, p.elasticModes);
  const Modes in = inPlaneElasticModes(b);
  const synth::Selection f = select(r, Criterion::Fmax, 100.0);
  const synth::Selection g = select(synth::frequencyRanking(q), Criterion::Fmax, 100.0);
  Modes expected; // planar columns of the 3-D in-plane modes below 100 Hz
  for (size_t k = 0; k < in.size(); ++k)
    if (std::find(g.modes.begin(), g.modes.end(), in[k]) != g.modes.end())
      expected.push_back(static_cast<std::int64_t>(k) + 3);
  ASSERT_GE(expected.size(), 3u);
  EXPECT_EQ(f.modes, expected);
  EXPECT_GT(g.modes.size(), expected.size()); // out-of-plane bending and torsion too
  EXPECT_EQ(g.modes.front(), 6);
  EXPECT_EQ(select(r, Criterion::NModes, 0, 3).modes, (Modes{3, 4, 5}));
  expectErrorContaining(
      [&] {
        select(r, Criterion::List, 0, 0, {1, 4});
      },
      "mode 2 is not selectable (modes 4..63, rigid-body modes excluded)");
  EXPECT_THROW(select(r, Criterion::Target, 0.9), synth::ParticipationError); // no shares

  // MPF: the rigid-body modes carry all of the in-plane mass, the elastic modes none (they are
  // M-orthogonal to tx, ty, rz), and the out-of-plane DOFs are constrained. MPF does not rank
  // them, by default or in a direction asked for, for the planar and the 3-D beam alike.
  EXPECT_TRUE(synth::elasticDirections(p).empty());
  EXPECT_TRUE(synth::elasticDirections(q).empty());
  EXPECT_LT(synth::elasticMpf(p, Direction::Y), 1e-12);
  for (const auto* part : {&p, &q}) {
    EXPECT_THROW(synth::mpfRanking(*part), synth::ParticipationError);
    expectErrorContaining([&] { synth::mpfRanking(*part, {Direction::Y}); },
                          "rigid-body modes carry all of its interface mass in y");
  }
  expectErrorContaining([&] { synth::mpfRanking(p); },
                        "component 'deck' is constrained: its 3 rigid-body modes carry all of its "
                        "interface mass in x, y, rz");
}

// The modal gain of the planar (constrained) beam equals the 3-D free-free beam's on its
// in-plane modes, pair by pair; the 3-D out-of-plane modes give those pairs nothing, so the
// shares and the selection agree too. Forcing at grid 6 (quarter span) so that symmetric,
// antisymmetric and axial modes all couple.
TEST(ConstrainedSelection, ModalGainIsThe3DBeamsInPlaneGain) {
  const synth::ComponentModes &c = planarBeam(), &b = spatialBeam();
  const synth::ModalGainRequest q{
      6, 1, {Direction::X, Direction::Y}, {Direction::X, Direction::Y, Direction::RZ}};
  const synth::ModalGain g = synth::modalGain(c, q), h = synth::modalGain(b, q);
  const Modes in = inPlaneElasticModes(b);
  ASSERT_EQ(g.modes.size(), in.size());
  EXPECT_EQ(g.modes.front(), 3);
  EXPECT_EQ(h.modes.front(), 6);
  EXPECT_EQ(g.pairLabels, h.pairLabels);
  // Relative to the largest gain: pairs that no mode couples (x/y, y/x, rz/x: axial and bending
  // are uncoupled) hold round-off.
  const double scale = h.gain.cwiseAbs().maxCoeff();
  for (Eigen::Index j = 0; j < g.gain.cols(); ++j) {
    for (size_t k = 0; k < in.size(); ++k) {
      const auto row = static_cast<Eigen::Index>(in[k] - 6); // h.modes = 6, 7, ...
      ASSERT_EQ(h.modes[static_cast<size_t>(row)], in[k]);
      EXPECT_NEAR(g.gain(static_cast<Eigen::Index>(k), j), h.gain(row, j), 1e-9 * scale)
          << g.pairLabels[static_cast<size_t>(j)] << " mode " << k;
      EXPECT_NEAR(g.fraction(static_cast<Eigen::Index>(k), j), h.fraction(row, j), 1e-9);
    }
  }
  const synth::Ranking r = synth::gainRanking(g), s = synth::gainRanking(h);
  EXPECT_EQ(r.columns, s.columns);
  EXPECT_EQ(r.columns, (std::vector<std::string>{"x/x", "y/y", "rz/y"})); // axial, bending
  const synth::Selection sp = select(r, Criterion::Target, 0.95);
  const synth::Selection ss = select(s, Criterion::Target, 0.95);
  Modes mapped;
  for (const std::int64_t m : ss.modes) {
    const auto it = std::find(in.begin(), in.end(), m);
    ASSERT_NE(it, in.end()) << "3-D mode " << m << " is not in the plane";
    mapped.push_back(static_cast<std::int64_t>(it - in.begin()) + 3);
  }
  EXPECT_EQ(sp.modes, mapped);
  EXPECT_EQ(sp.criterion, "gain x/x,y/y,rz/y");
  EXPECT_NEAR(sp.achieved, ss.achieved, 1e-9);
  EXPECT_GE(sp.achieved, 0.95);
}

// The gain needs a free station: a cantilever, or a constrained component whose constraints
// leave no rigid-body mode, is refused naming the component and why.
TEST(ConstrainedSelection, ModalGainRefusesAHeldComponent) {
  synth::ComponentModes c = cantilever();
  const synth::ModalGainRequest q{41, 21, {Direction::Y}, {Direction::Y}};
  expectErrorContaining([&] { synth::modalGain(c, q); },
                        "component 'beam' is a cantilever clamped at grid 1");
  c.boundary = synth::Boundary::Constrained;
  c.interfaceGrid.reset();
  expectErrorContaining([&] { synth::modalGain(c, q); },
                        "'beam' is constrained without rigid-body modes");
}
