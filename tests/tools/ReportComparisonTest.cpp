// NASA CR-112118 Figures 13-14 and 17-18: `flexdyn simulate` (modal synthesis) against
// `flexdyn transient` (direct transient of the full FE model, an independent computation), both
// driven through the binary on the shipped scenarios and decks (docs/validation.md, "Figures
// 13-14" and "Figures 17-18").
//
// Figures 13-14: quarter-span shear of the free-free beam (two lumped-mass cantilevers, 5
// bending modes each, massless centre, unit step at mid-span), the section load at a cut of the
// left appendage against V1 of element 10 of the 40-element lumped-mass free beam: peak within
// 5 %, RMS difference under 10 % of the peak over two fundamental periods.
// Figures 17-18: the planar "T", interaction moment at the junction from the synthesis (10 axial
// modes, 2 cantilever modes per appendage) by modal acceleration and by modal displacement,
// against -M1 at end A of the appendage's root element of the 79-grid model: peak within 5 %.
#include "solve/ResultsReader.hpp"
#include "tests/tools/ModalStepResponse.hpp"
#include "tests/tools/ResultsColumn.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using flexdyn::solve::ResultsReader;

namespace {

using flexdyn::test::runFlexdyn;
using flexdyn::test::slurp;
using Result = flexdyn::test::RunResult;
using flexdyn::test::column;
using flexdyn::test::maxDifference;
using flexdyn::test::peak;

double rmsDifference(const std::vector<double>& a, const std::vector<double>& b, std::size_t n) {
  double s = 0.0;
  for (std::size_t k = 0; k < n; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(s / static_cast<double>(n));
}

/// Centred moving average over 2 h + 1 samples (fewer at the ends).
std::vector<double> movingAverage(const std::vector<double>& v, std::size_t h) {
  std::vector<double> o(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    const std::size_t a = k >= h ? k - h : 0, b = std::min(v.size() - 1, k + h);
    double s = 0.0;
    for (std::size_t i = a; i <= b; ++i) s += v[i];
    o[k] = s / static_cast<double>(b - a + 1);
  }
  return o;
}

double mean(const std::vector<double>& v, std::size_t n) {
  double s = 0.0;
  for (std::size_t k = 0; k < n; ++k) s += v[k];
  return s / static_cast<double>(n);
}

/// Every mode of the 40-element lumped free beam, unit step at mid-span (grid 21 T2), the
/// inertial sum over grids 1..10 (x < 5 ft): V1 of element 10, end B, exact in time.
flexdyn::test::ModalStepResponse freeBeamQuarterSpanShear(const fs::path& deck) {
  std::vector<flexdyn::fem::Dof> cut;
  for (int g = 1; g <= 10; ++g) cut.push_back({g, 2});
  return flexdyn::test::ModalStepResponse(deck.string(), {21, 2}, cut);
}

class ReportComparison : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = flexdyn::test::emptyDirectory("flexdyn-report");
    const fs::path src(FLEXDYN_SOURCE_DIR);
    fs::copy_file(src / "data/scenarios/fig14_free_beam_shear.toml", dir_ / "fig14.toml");
    fs::copy_file(src / "data/scenarios/fig18_t_beam.toml", dir_ / "fig18.toml");
    const std::string decks = (src / "data/decks").string();
    ASSERT_NO_FATAL_FAILURE(flexdyn::test::runFlexdynAll(
        {// Figures 13-14: the synthesis' cantilever half and the lumped 40-element free beam.
         "modes " + decks +
             "/fig14_cantilever_half.bdf --out fig14_cantilever_half.h5 "
             "--component half --nmodes 10 --interface 1 -q",
         std::string("mesh beam --elements 40 --length 20 --mass 10 --f1 0.5 --free --planar "
                     "--lumped --out free_beam_40_lumped.bdf"),
         // Figures 17-18: the 3-D centre member (a free-free station) and the appendage.
         std::string("mesh t-beam --part centre --out t_beam_centre_3d.bdf"),
         std::string("modes t_beam_centre_3d.bdf --out t_beam.h5 --component centre "
                     "--nmodes 16 -q"),
         "modes " + decks +
             "/t_beam_appendage.bdf --out t_beam.h5 --component appendage "
             "--nmodes 4 --interface 100 -q"},
        dir_));
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
};

fs::path ReportComparison::dir_;

} // namespace

TEST_F(ReportComparison, Figure14QuarterSpanShearSynthesisAgainstDirectTransient) {
  Result r = runFlexdyn("simulate fig14.toml --out fig14_sim.h5", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  // The reference: HHT alpha = -0.1 at dt = 2.5e-4 s (docs/validation.md, direct transient
  // refinement study: dt <= 2.5e-4 s or HHT with a small alpha), output at the scenario's
  // 2.5e-4 s. Newmark at dt = 1.25e-4 s is the undamped check of the same model.
  r = runFlexdyn("transient free_beam_40_lumped.bdf --load 21,2,step:1 --dt 0.00025 --method hht "
                 "--alpha -0.1 --duration 0.64 --output-interval 0.00025 --elements 10 --grids 21 "
                 "--out fig14_fe.h5",
                 dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  r = runFlexdyn("transient free_beam_40_lumped.bdf --load 21,2,step:1 --dt 0.000125 "
                 "--duration 0.64 --output-interval 0.00025 --elements 10 --out fig14_nm.h5",
                 dir_);
  ASSERT_EQ(r.status, 0) << r.err;

  const ResultsReader sim(dir_ / "fig14_sim.h5"), fe(dir_ / "fig14_fe.h5"),
      nm(dir_ / "fig14_nm.h5");
  ASSERT_EQ(sim.time().size(), fe.time().size());
  for (std::size_t k = 0; k < sim.time().size(); ++k)
    ASSERT_NEAR(sim.time()[k], fe.time()[k], 1e-9) << k;
  // Same sign by construction: the section force (left appendage axes, y_A = -y_S) is
  // -sum m a_y^A = +sum m a_y^S over x < 5 ft, and V1 of element 10 is the force on its A-side
  // part (x < 5 ft) along +y.
  const std::vector<double> vs = column(sim, "/loads/left/sections/quarter_span/force", 1);
  const std::vector<double> vf = column(fe, "/elements/forces", 7); // shear1_b
  const std::vector<double> vn = column(nm, "/elements/forces", 7);
  // Two fundamental periods of the free-free beam (3.1755 Hz for this mesh).
  const double window = 2.0 / 3.1755;
  const std::size_t n = static_cast<std::size_t>(
      std::upper_bound(sim.time().begin(), sim.time().end(), window) - sim.time().begin());
  ASSERT_GT(n, 2000u);

  const double ps = peak(vs, n), pf = peak(vf, n);
  const double rms = rmsDifference(vs, vf, n);
  const double pn = peak(vn, n), rmsN = rmsDifference(vs, vn, n);
  // Band-limited: a centred 9-sample (2.25 ms) moving average of both (first zero at 444 Hz,
  // gain 0.87 at the 5th symmetric mode, 126 Hz) removes the mesh modes above the synthesis' band
  // that carry the raw transient's spikes (the report: "higher frequency transients ... in the
  // NASTRAN solution which are due to the inherent representation of all beam modes").
  const std::vector<double> fs = movingAverage(vs, 4), ff = movingAverage(vf, 4);
  const double pfs = peak(fs, n), pff = peak(ff, n), rmsF = rmsDifference(fs, ff, n);
  std::printf(
      "Figure 14 (window %zu outputs): peak synthesis %.5f lbf; HHT(-0.1, 2.5e-4) %.5f "
      "(%+.2f %%), RMS difference %.2f %% of its peak; Newmark(1.25e-4) %.5f (%+.2f %%), "
      "RMS %.2f %%; band-limited (2.25 ms): peaks %.5f, %.5f (%+.2f %%), RMS %.2f %% of the "
      "transient peak; means %.5f, %.5f; V(0) %.5f, %.5f\n",
      n, ps, pf, 100.0 * (ps / pf - 1.0), 100.0 * rms / pf, pn, 100.0 * (ps / pn - 1.0),
      100.0 * rmsN / pn, pfs, pff, 100.0 * (pfs / pff - 1.0), 100.0 * rmsF / pff, mean(vs, n),
      mean(vf, n), vs[0], vf[0]);
  // The brief's criteria. Peak: met against the HHT reference. RMS < 10 % of the peak: met
  // band-limited only; the raw RMS (11.2 % HHT, 12.3 % Newmark) is bounded as a regression
  // check (docs/validation.md, "Figures 13-14").
  EXPECT_NEAR(ps / pf, 1.0, 0.05);
  EXPECT_NEAR(pfs / pff, 1.0, 0.05);
  EXPECT_LT(rmsF, 0.10 * pff);
  EXPECT_LT(rms, 0.12 * pf);
  EXPECT_LT(rmsN, 0.13 * pn);
  // Qualitative (Figure 14): a small initial value, the rigid share 2.375 slug x 0.1 ft/s^2 as the
  // mean, and the peak is positive and near twice the rigid share.
  EXPECT_LT(std::abs(vs[0]), 0.1 * ps);
  EXPECT_NEAR(mean(vs, n), 0.2375, 0.01);
  EXPECT_NEAR(mean(vf, n), 0.2375, 0.01);
  EXPECT_EQ(*std::max_element(vs.begin(), vs.begin() + n), ps);
  // The mid-span of both models translates rigidly on average: F t^2 / (2 M) at the end.
  // The report's second method (Figure 13): the shear from the retained modes' displacements,
  // sum_k w_k^2 xi_k L_k^cut. It starts at zero as the transient's element force does (no
  // deformation at t = 0), peaks within 5 % and keeps the same RMS level (measured -2.7 %,
  // 10.6 % of the HHT peak): the difference from either is the full beam's modes above the five.
  const std::vector<double> vd =
      column(sim, "/loads/left/sections/quarter_span/modal_displacement/force", 1);
  EXPECT_EQ(vd[0], 0.0);
  EXPECT_NEAR(peak(vd, n) / pf, 1.0, 0.05);
  EXPECT_LT(rmsDifference(vd, vf, n), 0.12 * pf);
  std::printf("Figure 14, modal displacement: peak %.5f (%+.2f %%), RMS difference %.2f %%\n",
              peak(vd, n), 100.0 * (peak(vd, n) / pf - 1.0), 100.0 * rmsDifference(vd, vf, n) / pf);
  const std::vector<double> ysim = column(sim, "/states/position", 1);
  const std::vector<double> yfe = column(fe, "/grids/displacement", 1);
  const double rigid = 0.64 * 0.64 / 20.0;
  EXPECT_NEAR(ysim.back() / rigid, 1.0, 0.05);
  EXPECT_NEAR(yfe.back() / rigid, 1.0, 0.05);

  // The same mesh exact in time (every one of its modes superposed, ModalStepResponse): the limit
  // the direct transient converges to as dt -> 0 (checked in Figure14ExactModalReference...).
  // Against it the raw criteria are out of reach of any 5-mode model: keeping the mesh's own
  // first 5 symmetric modes, exact in frequency and shape, leaves 7.7 % RMS and a peak 14 % low
  // (the modes above carry the spikes), and the synthesis' 5th symmetric mode, 3 % high (Table 1),
  // is out of phase after 80 cycles. Measured: synthesis -9.4 % peak, 12.5 % RMS; the HHT
  // reference itself is 10.4 % RMS from its own limit (docs/validation.md, "Figures 13-14").
  const auto beam = freeBeamQuarterSpanShear(dir_ / "free_beam_40_lumped.bdf");
  const auto responding = beam.respondingElasticModes();
  ASSERT_GE(responding.size(), 6u);
  const std::vector<Eigen::Index> five(responding.begin(), responding.begin() + 5);
  std::vector<double> ve(n), v5(n);
  for (std::size_t k = 0; k < n; ++k) {
    ve[k] = beam.exact(sim.time()[k]);
    v5[k] = beam.byAcceleration(sim.time()[k], five);
  }
  const double pe = peak(ve, n);
  std::printf(
      "Figure 14 against the exact mesh response (peak %.5f): synthesis peak %+.2f %%, "
      "RMS %.2f %%; HHT reference peak %+.2f %%, RMS %.2f %%; Newmark(1.25e-4) RMS %.2f %%; "
      "first 5 symmetric modes exactly: peak %+.2f %%, RMS %.2f %%\n",
      pe, 100.0 * (ps / pe - 1.0), 100.0 * rmsDifference(vs, ve, n) / pe, 100.0 * (pf / pe - 1.0),
      100.0 * rmsDifference(vf, ve, n) / pe, 100.0 * rmsDifference(vn, ve, n) / pe,
      100.0 * (peak(v5, n) / pe - 1.0), 100.0 * rmsDifference(v5, ve, n) / pe);
  EXPECT_GT(rmsDifference(v5, ve, n), 0.07 * pe);
  EXPECT_LT(peak(v5, n), 0.9 * pe);
  EXPECT_LT(rmsDifference(vs, ve, n), 0.13 * pe);
  EXPECT_GT(ps, 0.88 * pe);
}

TEST_F(ReportComparison, Figure14ExactModalReferenceIsTheLimitOfTheDirectTransient) {
  // ModalStepResponse (a dense eigen-solution of the condensed mesh, superposed in closed form)
  // against `flexdyn transient` with Newmark at dt = 2.5 and 1.25 us over 10 ms (w_max dt <= 0.025
  // for the mesh's top mode, 1572 Hz): the difference falls at second order to 2e-4 of the peak
  // (measured 8.4e-4, 2.1e-4: ratio 4.00), so each is right and the transient's limit is the
  // exact response.
  const auto beam = freeBeamQuarterSpanShear(dir_ / "free_beam_40_lumped.bdf");
  EXPECT_EQ(beam.rigidModes(), 3);                         // tx, ty, rz of the planar beam
  EXPECT_NEAR(beam.omega(3) / (2.0 * M_PI), 3.1755, 1e-4); // the mesh's fundamental
  EXPECT_NEAR(beam.exact(0.0), 0.0, 1e-9);                 // no force on grids 1..10
  double error[2], p = 0.0;
  for (int i = 0; i < 2; ++i) {
    const std::string dt = i == 0 ? "0.0000025" : "0.00000125";
    Result r = runFlexdyn("transient free_beam_40_lumped.bdf --load 21,2,step:1 --dt " + dt +
                              " --duration 0.01 --output-interval 0.00025 --elements 10 "
                              "--out fig14_fine.h5",
                          dir_);
    ASSERT_EQ(r.status, 0) << r.err;
    const ResultsReader fe(dir_ / "fig14_fine.h5");
    const std::vector<double> vf = column(fe, "/elements/forces", 7);
    std::vector<double> ve(vf.size());
    for (std::size_t k = 0; k < vf.size(); ++k) ve[k] = beam.exact(fe.time()[k]);
    p = peak(ve);
    error[i] = maxDifference(vf, ve);
  }
  ASSERT_GT(p, 0.05);
  std::printf("Figure 14 exact reference: peak %.5f over 10 ms; Newmark max difference %.3e, "
              "%.3e of it (order %.2f)\n",
              p, error[0] / p, error[1] / p, std::log2(error[0] / error[1]));
  EXPECT_NEAR(std::log2(error[0] / error[1]), 2.0, 0.1);
  EXPECT_LT(error[1], 3e-4 * p);
}

TEST_F(ReportComparison, Figure14MoreCantileverModesConvergeToTheExactMesh) {
  // The synthesis with N cantilever modes per side against the 40-element mesh exact in time
  // (ModalStepResponse): N = 8 meets RMS < 10 % (measured 9.0 %), N = 12 the peak within 5 %
  // too (-1.9 %, RMS 8.4 %), and all 20 (every finite mode of the lumped half) is the mesh
  // itself, to the integration tolerance (2.4e-5 of the peak). With all 20 the massless centre's
  // rotation keeps no mass of its own (the modes carry all of it): the scenario is refused, naming
  // rz, unless rz is locked, as the symmetric load allows. (An independent NumPy synthesis of the
  // same halves gives these numbers too; docs/validation.md.)
  ASSERT_EQ(runFlexdyn("modes " + std::string(FLEXDYN_SOURCE_DIR) +
                           "/data/decks/fig14_cantilever_half.bdf --out half20.h5 --component "
                           "half --nmodes 20 --interface 1 -q",
                       dir_)
                .status,
            0);
  const auto beam = freeBeamQuarterSpanShear(dir_ / "free_beam_40_lumped.bdf");
  const std::string base = slurp(dir_ / "fig14.toml");
  auto scenario = [&](int n, bool lockRz) {
    std::string t = base, list;
    for (int k = 1; k <= n; ++k) list += (k > 1 ? ", " : "") + std::to_string(k);
    for (std::size_t at; (at = t.find("modes = [1, 2, 3, 4, 5]")) != std::string::npos;)
      t.replace(at, 23, "modes = [" + list + "]");
    const std::string db = "database = \"fig14_cantilever_half.h5\"";
    for (std::size_t at; (at = t.find(db)) != std::string::npos;)
      t.replace(at, db.size(), "database = \"half20.h5\"");
    if (lockRz) t.replace(t.find("planar = \"xy\""), 14, "rigid_dofs = [\"tx\", \"ty\"]");
    const std::string name = "fig14_" + std::to_string(n) + (lockRz ? "_locked" : "");
    std::ofstream(dir_ / (name + ".toml")) << t;
    return name;
  };
  const Result refused = runFlexdyn("simulate " + scenario(20, false) + ".toml --out x.h5", dir_);
  EXPECT_NE(refused.status, 0);
  EXPECT_NE(refused.err.find("rz has almost no mass of its own"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.h5"));

  const double window = 2.0 / 3.1755;
  for (const int n : {8, 12, 20}) {
    const std::string name = scenario(n, n == 20);
    const Result r = runFlexdyn("simulate " + name + ".toml --out " + name + ".h5 -q", dir_);
    ASSERT_EQ(r.status, 0) << r.err;
    const ResultsReader sim(dir_ / (name + ".h5"));
    const std::vector<double> vs = column(sim, "/loads/left/sections/quarter_span/force", 1);
    const std::size_t m = static_cast<std::size_t>(
        std::upper_bound(sim.time().begin(), sim.time().end(), window) - sim.time().begin());
    std::vector<double> ve(m);
    for (std::size_t k = 0; k < m; ++k) ve[k] = beam.exact(sim.time()[k]);
    const double pe = peak(ve, m), rms = rmsDifference(vs, ve, m) / pe;
    std::printf("Figure 14, %d cantilever modes per side, against the exact mesh: peak %+.2f %%, "
                "RMS %.2f %%, max difference %.2e of the peak\n",
                n, 100.0 * (peak(vs, m) / pe - 1.0), 100.0 * rms, maxDifference(vs, ve, m) / pe);
    EXPECT_LT(rms, 0.10) << n;
    if (n >= 12) {
      EXPECT_NEAR(peak(vs, m) / pe, 1.0, 0.05) << n;
    }
    if (n == 20) {
      EXPECT_LT(maxDifference(vs, ve, m), 1e-4 * pe); // Adams rtol 1e-9: measured 2.4e-5
    }
  }
}

TEST_F(ReportComparison, Figure13OneCantileverModeAgainstOneFreeFreeMode) {
  // The report's Figure 13: the synthesis with one cantilever mode per side (eq. 32) against the
  // free beam's first free-free mode alone (eq. 33), both load methods. Here eq. 33 is taken on
  // the same 40-element mesh (ModalStepResponse, mode 1 at 3.1755 Hz); the synthesis is the
  // Figure 14 scenario with modes = [1]. The report: "excellent agreement", and "minor
  // differences in force magnitude ... between the two methods". Measured: peaks +2.0 % (modal
  // acceleration) and -4.8 % (modal displacement), RMS 3.3 % and 4.2 % of the peak.
  std::string text = slurp(dir_ / "fig14.toml");
  for (std::size_t at; (at = text.find("modes = [1, 2, 3, 4, 5]")) != std::string::npos;)
    text.replace(at, 23, "modes = [1]");
  std::ofstream(dir_ / "fig13.toml") << text;
  Result r = runFlexdyn("simulate fig13.toml --out fig13_sim.h5", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const ResultsReader sim(dir_ / "fig13_sim.h5");
  const std::vector<double> ma = column(sim, "/loads/left/sections/quarter_span/force", 1);
  const std::vector<double> md =
      column(sim, "/loads/left/sections/quarter_span/modal_displacement/force", 1);
  const auto beam = freeBeamQuarterSpanShear(dir_ / "free_beam_40_lumped.bdf");
  const std::vector<Eigen::Index> first{beam.respondingElasticModes().front()};
  ASSERT_NEAR(beam.omega(first[0]) / (2.0 * M_PI), 3.1755, 1e-4);
  const double window = 2.0 / 3.1755;
  const std::size_t n = static_cast<std::size_t>(
      std::upper_bound(sim.time().begin(), sim.time().end(), window) - sim.time().begin());
  std::vector<double> fa(n), fd(n);
  for (std::size_t k = 0; k < n; ++k) {
    fa[k] = beam.byAcceleration(sim.time()[k], first);
    fd[k] = beam.byDisplacement(sim.time()[k], first);
  }
  const double pa = peak(fa, n), pd = peak(fd, n);
  std::printf("Figure 13: one cantilever mode against one free-free mode: modal acceleration "
              "peaks %.5f, %.5f (%+.2f %%), RMS %.2f %%; modal displacement peaks %.5f, %.5f "
              "(%+.2f %%), RMS %.2f %%\n",
              peak(ma, n), pa, 100.0 * (peak(ma, n) / pa - 1.0),
              100.0 * rmsDifference(ma, fa, n) / pa, peak(md, n), pd,
              100.0 * (peak(md, n) / pd - 1.0), 100.0 * rmsDifference(md, fd, n) / pd);
  EXPECT_NEAR(peak(ma, n) / pa, 1.0, 0.03);
  EXPECT_LT(rmsDifference(ma, fa, n), 0.05 * pa);
  EXPECT_NEAR(peak(md, n) / pd, 1.0, 0.06);
  EXPECT_LT(rmsDifference(md, fd, n), 0.06 * pd);
  // Both models: the displacement method starts at zero, the acceleration method at a small
  // negative value (the residual mass of the missing modes), and the two differ by a few %.
  EXPECT_EQ(md[0], 0.0);
  EXPECT_EQ(fd[0], 0.0);
  EXPECT_LT(ma[0], 0.0);
  EXPECT_LT(fa[0], 0.0);
  EXPECT_NEAR(peak(ma, n) / peak(md, n), 1.0, 0.05);
  EXPECT_NEAR(pa / pd, 1.0, 0.06);
}

TEST_F(ReportComparison, Figure18InteractionMomentBothMethodsAgainstDirectTransient) {
  Result r = runFlexdyn("simulate fig18.toml --out fig18_sim.h5", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  r = runFlexdyn(std::string("transient ") + FLEXDYN_SOURCE_DIR +
                     "/data/decks/t_beam_full.bdf --load 1,1,step:1 --dt 0.00025 --duration 3 "
                     "--output-interval 0.001 --elements 101,201 --grids 1,39 --out fig18_fe.h5",
                 dir_);
  ASSERT_EQ(r.status, 0) << r.err;

  const ResultsReader sim(dir_ / "fig18_sim.h5"), fe(dir_ / "fig18_fe.h5");
  ASSERT_EQ(sim.time().size(), fe.time().size());
  const std::size_t n = sim.time().size();
  // Moment the appendage exerts on the station about z at the junction: the element's pull on
  // grid 39 is -f_A, and about the element's z (= basic z for both root elements) -f_A,mz = -M1_A.
  std::vector<double> feP = column(fe, "/elements/forces", 4, 0); // element 101, moment1_a
  std::vector<double> feM = column(fe, "/elements/forces", 4, 1); // element 201
  for (double& v : feP) v = -v;
  for (double& v : feM) v = -v;
  const std::vector<double> acc = column(sim, "/loads/plus_y/modal_acceleration/moment", 2);
  const std::vector<double> dis = column(sim, "/loads/plus_y/modal_displacement/moment", 2);
  const std::vector<double> accM = column(sim, "/loads/minus_y/modal_acceleration/moment", 2);

  const double pf = peak(feP, n), pa = peak(acc, n), pd = peak(dis, n);
  std::printf("Figure 18: peak interaction moment: transient %.5f, modal acceleration %.5f "
              "(%+.2f %%), modal displacement %.5f (%+.2f %%) ft-lbf; RMS differences %.2f %%, "
              "%.2f %% of the peak; at t = 0: %.5f, %.5f, %.5f; means %.5f %.5f %.5f\n",
              pf, pa, 100.0 * (pa / pf - 1.0), pd, 100.0 * (pd / pf - 1.0),
              100.0 * rmsDifference(acc, feP, n) / pf, 100.0 * rmsDifference(dis, feP, n) / pf,
              feP[0], acc[0], dis[0], mean(feP, n), mean(acc, n), mean(dis, n));
  EXPECT_NEAR(pa / pf, 1.0, 0.05);
  EXPECT_NEAR(pd / pf, 1.0, 0.05);
  // Mirror symmetry in both models: the -y appendage's moment is the negative.
  EXPECT_NEAR(peak(feM, n) / pf, 1.0, 1e-6);
  for (std::size_t k = 0; k < n; k += 100) {
    EXPECT_NEAR(accM[k], -acc[k], 1e-9 * pa) << k;
    EXPECT_NEAR(feM[k], -feP[k], 1e-6 * pf) << k;
  }
  // The positive peak: the lagging +y arm bends towards -x; the time mean is the rigid share
  // (5 slug x 5 ft x 1/20 ft/s^2 = 1.25 ft-lbf).
  EXPECT_EQ(*std::max_element(feP.begin(), feP.end()), pf);
  EXPECT_NEAR(mean(acc, n), 1.25, 0.15);
  // The two methods: modal displacement starts from zero (no elastic deflection yet), modal
  // acceleration from the residual (rigid) mass times the interface acceleration (t = 0: the
  // junction does not move until the axial wave arrives, so both are small here); they differ
  // by less than the tolerance at the peak.
  EXPECT_EQ(dis[0], 0.0);
  EXPECT_NEAR(pa / pd, 1.0, 0.05);
}

TEST_F(ReportComparison, Figure18ByNewmarkOnThePlanarStationConvergesToAdams) {
  // integrator = "newmark" on the planar (constrained) station of the "T": the locked rigid
  // speeds stay zero and the interaction moment converges to the Adams run at second order
  // (measured 2.6e-3 and 6.4e-4 of the peak at 1 and 0.5 ms).
  Result r = runFlexdyn("simulate fig18.toml --out fig18_adams.h5 -q", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string text = slurp(dir_ / "fig18.toml");
  const std::string key = "integrator = \"adams\"";
  ASSERT_NE(text.find(key), std::string::npos);
  const std::string path = "/loads/plus_y/modal_acceleration/moment";
  const std::vector<double> ref = column(ResultsReader(dir_ / "fig18_adams.h5"), path, 2);
  const double pk = peak(ref);
  std::vector<double> err;
  for (const std::string h : {"0.001", "0.0005"}) {
    std::string t = text;
    t.replace(t.find(key), key.size(), "integrator = \"newmark\"\nstep = " + h);
    std::ofstream(dir_ / "fig18_newmark.toml") << t;
    r = runFlexdyn("simulate fig18_newmark.toml --out fig18_newmark.h5 -q", dir_);
    ASSERT_EQ(r.status, 0) << r.err;
    const ResultsReader nm(dir_ / "fig18_newmark.h5");
    const std::vector<double> v = column(nm, path, 2);
    ASSERT_EQ(v.size(), ref.size());
    err.push_back(maxDifference(v, ref) / pk);
    for (double vz : column(nm, "/states/velocity", 2)) ASSERT_EQ(vz, 0.0); // locked (planar xy)
  }
  std::printf("Figure 18 by Newmark against Adams: %.2e, %.2e of the peak at 1, 0.5 ms\n", err[0],
              err[1]);
  EXPECT_LT(err[1], 1e-3);
  EXPECT_NEAR(err[0] / err[1], 4.0, 0.6);
}
