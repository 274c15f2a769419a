// The report's load studies with the rollup array (Figures 31, 34-35, 38-45) through the CLI, on
// the shipped files: data/scenarios/fig31_45_database.sh builds the database (the core and power
// boom, the rollup wing of flexdyn mesh rollup-array, a module); each scenario is run as its
// header says, the sweeps by flexdyn sweep (fig39_sweep.toml, fig41_sweep.toml). The report's
// trends, each against a closed form or an independent computation:
//   Figure 31: the residual (rigid) part of each wing follows the station's acceleration, so the
//     load's slope jumps at the pulse's corners by r / (M0 + 2 r) of the pulse's (the moment's
//     by s / (M0 + 2 r)), r and s the residual mass and first moment that the kept modes leave
//     out, from the participation table of `flexdyn select` and `flexdyn summary`; the jumps and
//     the moment's likeness to the pulse fall as modes are added;
//   Figures 34-35: the flexible core adds a coupled core-boom mode (at a system-modes frequency)
//     that the rigid core's load lacks, and smooths the pulse's corners;
//   Figure 38: the load is linear in the pulse's magnitude, to round-off (fixed Newmark steps);
//   Figure 39: the peak load against the pulse's duration has its maxima near the periods of the
//     modes that carry the load (the spectrum of the 1 s case, at system-modes frequencies);
//   Figures 40-41: the load falls as the station's mass rises, as 1 / (total mass) (the base
//     acceleration's closed form for a rigid station), and a rigid station of the core's mass
//     gives Figure 31's load exactly (translation sees only the mass);
//   Figures 42-43: in-plane and out-of-plane pulses load the wings in their own planes, each led
//     by its own coupled core-boom mode, both modulated by the wings' fundamentals;
//   Figures 44-45: modules lower the wing's load as the total mass rises; a module's load follows
//     the pulse, then rings at its coupled mode; twelve appendages run, mirrored pairs carry
//     mirrored loads, and the momentum after the pulse is its impulse.
#include "solve/ResultsReader.hpp"
#include "tests/tools/ResultsColumn.hpp"
#include "tests/tools/RunFlexdyn.hpp"
#include "tests/tools/SweepCsv.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using flexdyn::solve::ResultsReader;
using flexdyn::test::column;
using flexdyn::test::peak;
using flexdyn::test::runFlexdyn;
using flexdyn::test::slurp;

namespace {

constexpr double kPulse = 1000.0;                  // lbf, the shipped pulses' peak, over 1 s
constexpr std::size_t kApex = 50, kPulseEnd = 100; // output indices (0.01 s) of t = 0.5, 1 s
const char* const kInPlaneModes = "[3, 84, 43, 83]";

/// One load history: force or moment component `c` (0 1 2 = x y z, station axes) of
/// appendage `j`, by modal acceleration.
std::vector<double> load(const ResultsReader& r, const std::string& j, const std::string& what,
                         std::size_t c) {
  return column(r, "/loads/" + j + "/modal_acceleration/" + what, c);
}

/// The jump of dv/dt at sample k (output interval h): one-sided second-order slopes, right
/// minus left. Exact for a kink between two quadratics.
double slopeJump(const std::vector<double>& v, std::size_t k, double h) {
  const double left = (3 * v[k] - 4 * v[k - 1] + v[k - 2]) / (2 * h);
  const double right = (-3 * v[k] + 4 * v[k + 1] - v[k + 2]) / (2 * h);
  return right - left;
}

/// |correlation| of v with the triangular pulse over its duration (samples 0 .. kPulseEnd).
double pulseLikeness(const std::vector<double>& v) {
  const std::size_t n = kPulseEnd + 1;
  std::vector<double> p(n);
  for (std::size_t k = 0; k < n; ++k)
    p[k] = 1.0 - std::abs(2.0 * static_cast<double>(k) / kPulseEnd - 1.0);
  double mv = 0, mp = 0;
  for (std::size_t k = 0; k < n; ++k) mv += v[k] / n, mp += p[k] / n;
  double vp = 0, vv = 0, pp = 0;
  for (std::size_t k = 0; k < n; ++k) {
    vp += (v[k] - mv) * (p[k] - mp);
    vv += (v[k] - mv) * (v[k] - mv);
    pp += (p[k] - mp) * (p[k] - mp);
  }
  return std::abs(vp) / std::sqrt(vv * pp);
}

/// Amplitude spectrum of v(t) after the pulse (t >= 1 s, mean removed): 2 |sum v e^{-i w t}| / n
/// on a 0.02 Hz grid from 0.04 Hz to fmax.
struct Spectrum {
  std::vector<double> f, a;
  /// The largest local maximum in [lo, hi): its frequency and amplitude.
  std::pair<double, double> largest(double lo, double hi) const {
    std::pair<double, double> best{0, 0};
    for (std::size_t i = 1; i + 1 < f.size(); ++i)
      if (f[i] >= lo && f[i] < hi && a[i] > a[i - 1] && a[i] >= a[i + 1] && a[i] > best.second)
        best = {f[i], a[i]};
    return best;
  }
  /// Local maxima, largest first.
  std::vector<std::pair<double, double>> maxima() const {
    std::vector<std::pair<double, double>> m;
    for (std::size_t i = 1; i + 1 < f.size(); ++i)
      if (a[i] > a[i - 1] && a[i] >= a[i + 1]) m.push_back({f[i], a[i]});
    std::sort(m.begin(), m.end(), [](auto& x, auto& y) { return x.second > y.second; });
    return m;
  }
  double at(double freq) const {
    const auto i = static_cast<std::size_t>(std::lround((freq - f.front()) / 0.02));
    return a.at(i);
  }
};
Spectrum spectrum(const std::vector<double>& t, const std::vector<double>& v, double fmax) {
  std::size_t k0 = 0;
  while (t[k0] < 1.0 - 1e-9) ++k0;
  const std::size_t n = t.size() - k0;
  double mean = 0;
  for (std::size_t k = k0; k < t.size(); ++k) mean += v[k] / static_cast<double>(n);
  Spectrum s;
  for (double f = 0.04; f < fmax; f += 0.02) {
    std::complex<double> z = 0;
    for (std::size_t k = k0; k < t.size(); ++k)
      z += (v[k] - mean) * std::polar(1.0, -2 * std::numbers::pi * f * t[k]);
    s.f.push_back(f);
    s.a.push_back(2 * std::abs(z) / static_cast<double>(n));
  }
  return s;
}

/// The coupled elastic frequencies of a scenario (`flexdyn system-modes --out`), ascending.
std::vector<double> systemFrequencies(const std::string& scenario, const fs::path& dir) {
  const std::string csv = scenario + ".modes.csv";
  const flexdyn::test::RunResult r = runFlexdyn("system-modes " + scenario + " --out " + csv, dir);
  EXPECT_EQ(r.status, 0) << r.err;
  std::vector<double> f;
  std::ifstream in(dir / csv);
  for (std::string line; std::getline(in, line);)
    if (line.find(",elastic") != std::string::npos)
      f.push_back(std::stod(line.substr(line.find(',') + 1)));
  return f;
}

/// The distance from f to the nearest of `freqs`.
double nearest(const std::vector<double>& freqs, double f) {
  double d = 1e300;
  for (double g : freqs) d = std::min(d, std::abs(g - f));
  return d;
}

/// A number after `key` in a command's output (e.g. "total mass: "), the n-th such number.
double numberAfter(const std::string& text, const std::string& key, int n = 0) {
  std::size_t at = text.find(key);
  EXPECT_NE(at, std::string::npos) << key << "\n" << text;
  std::stringstream ss(text.substr(at + key.size()));
  double v = 0;
  for (int i = 0; i <= n; ++i) ss >> v;
  return v;
}

class ReportStudiesRollup : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = flexdyn::test::emptyDirectory("flexdyn-report-rollup");
    const fs::path src = fs::path(FLEXDYN_SOURCE_DIR) / "data/scenarios";
    const flexdyn::test::RunResult db =
        flexdyn::test::runCommand("FLEXDYN='" + std::string(FLEXDYN_BINARY) + "' '" +
                                      (src / "fig31_45_database.sh").string() + "' .",
                                  dir_);
    ASSERT_EQ(db.status, 0) << db.err;
    std::vector<std::string> commands;
    for (const char* s : {"fig31_array_modes", "fig34_flexible_core", "fig38_pulse_magnitude",
                          "fig40_zero_g_station", "fig42_in_plane", "fig43_out_of_plane",
                          "fig44_two_modules", "fig45_four_modules", "fig45_twelve_appendages"}) {
      fs::copy_file(src / (std::string(s) + ".toml"), dir_ / (std::string(s) + ".toml"));
      commands.push_back(std::string("simulate ") + s + ".toml --out " + s + ".h5r");
    }
    // Figure 31's 1- and 2-mode wings; Figure 38's other magnitudes.
    const std::string fig31 = slurp(dir_ / "fig31_array_modes.toml");
    for (const char* m : {"[3]", "[3, 84]"}) {
      const std::string name = std::string("fig31_") + (m[2] == ']' ? "one" : "two");
      std::ofstream(dir_ / (name + ".toml")) << std::regex_replace(
          fig31, std::regex("\nmodes = \\[3, 84, 43, 83\\]"), std::string("\nmodes = ") + m);
      commands.push_back("simulate " + name + ".toml --out " + name + ".h5r");
    }
    const std::string fig38 = slurp(dir_ / "fig38_pulse_magnitude.toml");
    for (const char* p : {"500.0", "2000.0"}) {
      const std::string name = std::string("fig38_") + p;
      std::ofstream(dir_ / (name + ".toml")) << std::regex_replace(
          fig38, std::regex("\nforce = \\[1000.0, "), std::string("\nforce = [") + p + ", ");
      commands.push_back("simulate " + name + ".toml --out " + name + ".h5r");
    }
    ASSERT_NO_FATAL_FAILURE(flexdyn::test::runFlexdynAll(commands, dir_));
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  /// The shipped sweep data/scenarios/NAME, its first list of values replaced by `values` (or
  /// the whole file by `values` when it holds a newline), run from the test's directory (its
  /// base scenario the copy there) into `out`.
  static void sweep(const std::string& name, const std::string& values, const std::string& out) {
    std::ofstream(dir_ / name) << (values.find('\n') == std::string::npos
                                       ? flexdyn::test::shippedSweep(name, values)
                                       : values);
    const flexdyn::test::RunResult r =
        flexdyn::test::runFlexdyn("sweep " + name + " --out " + out + " -q", dir_);
    ASSERT_EQ(r.status, 0) << r.err;
  }

  /// The named columns of a sweep table's ok rows, as numbers.
  static std::vector<std::vector<double>> sweepColumns(const fs::path& csv,
                                                       const std::vector<std::string>& names) {
    const flexdyn::test::SweepCsv t = flexdyn::test::SweepCsv::read(csv);
    std::vector<std::vector<double>> rows;
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      EXPECT_EQ(t.rows[i][1], "ok") << t.rows[i][2];
      std::vector<double> row;
      for (const std::string& n : names) row.push_back(t.number(i, n));
      rows.push_back(row);
    }
    return rows;
  }

  static inline fs::path dir_;
};

// ---- Figure 31 -----------------------------------------------------------------------------

TEST_F(ReportStudiesRollup, Fig31PulseShapeFadesAsArrayModesAreAdded) {
  // Closed form: pure translation along x (the pulse through the centre of mass, the wings
  // mirror images). With the kept modes' participations V (mass-normalised shapes, Table 2),
  // a wing's residual mass along its y (station x) is r = m - sum V_y^2, its residual first
  // moment s = S - sum V_y V_rz (S = m x_cg about the root), and the kink of the station's
  // acceleration is the pulse's over M0 + 2 r: the wing's load jumps by -r / (M0 + 2 r) and its
  // moment about station y (the wing's z) by -s / (M0 + 2 r) of the pulse's slope jump.
  const std::string core = runFlexdyn("summary decks/core.bdf", dir_).out;
  const std::string wing = runFlexdyn("summary decks/wing.bdf", dir_).out;
  const double m0 = numberAfter(core, "total mass:"), m = numberAfter(wing, "total mass:");
  const double bigS = m * numberAfter(wing, "CG (basic):");
  ASSERT_NEAR(m, 2930.0 / 386.0886, 1e-4); // the report's 2930 lbf wing
  const flexdyn::test::RunResult sel =
      runFlexdyn("select rollup.h5 --component array --nmodes 100", dir_);
  ASSERT_EQ(sel.status, 0) << sel.err;
  std::map<int, std::pair<double, double>> v;   // mode -> (V_y, M_rz)
  std::vector<std::pair<double, int>> byY, byZ; // (m_eff, mode) along the wing's y and z
  std::stringstream lines(sel.out);
  for (std::string line; std::getline(lines, line);) {
    std::stringstream ss(line);
    std::vector<std::string> f;
    for (std::string w; ss >> w;) f.push_back(w);
    if (f.size() != 27 || f[0].back() != '*') continue;
    const int mode = std::stoi(f[0]);
    v[mode] = {std::stod(f[7]), std::stod(f[23])};
    byY.push_back({std::stod(f[8]), mode});
    byZ.push_back({std::stod(f[12]), mode});
  }
  ASSERT_EQ(v.size(), 100u) << sel.out;
  // Table 6's criterion, the scenarios' choice: the in-plane modes are the 4 largest shear
  // participations along the wing's y (m_eff,y), in that order; the out-of-plane 2, 42, 82 are
  // among the 4 largest along z (the fourth, 95, is half of a degenerate pair; docs in
  // fig31_45_database.sh).
  std::sort(byY.rbegin(), byY.rend());
  std::sort(byZ.rbegin(), byZ.rend());
  EXPECT_EQ(std::vector<int>({byY[0].second, byY[1].second, byY[2].second, byY[3].second}),
            std::vector<int>({3, 84, 43, 83}));
  std::vector<int> topZ{byZ[0].second, byZ[1].second, byZ[2].second, byZ[3].second};
  for (int k : {2, 42, 82}) EXPECT_NE(std::find(topZ.begin(), topZ.end(), k), topZ.end()) << k;

  const double dF = -4 * kPulse; // the pulse's slope jump at its apex, lbf/s
  std::vector<double> forceJump, momentJump, likeness;
  const std::vector<std::pair<const char*, std::vector<int>>> cases{
      {"fig31_one.h5r", {3}},
      {"fig31_two.h5r", {3, 84}},
      {"fig31_array_modes.h5r", {3, 84, 43, 83}}};
  for (const auto& [file, modes] : cases) {
    SCOPED_TRACE(file);
    double r = m, s = bigS;
    for (int k : modes) r -= v[k].first * v[k].first, s -= v[k].first * v[k].second;
    const ResultsReader res(dir_ / file);
    const double h = res.time()[1] - res.time()[0];
    ASSERT_NEAR(res.time()[kApex], 0.5, 1e-12);
    const std::vector<double> fx = load(res, "array_1", "force", 0),
                              my = load(res, "array_1", "moment", 1);
    forceJump.push_back(slopeJump(fx, kApex, h) / dF);
    momentJump.push_back(slopeJump(my, kApex, h) / dF);
    likeness.push_back(pulseLikeness(my));
    EXPECT_NEAR(forceJump.back(), -r / (m0 + 2 * r), 1e-3 * r / (m0 + 2 * r));
    EXPECT_NEAR(momentJump.back(), -s / (m0 + 2 * r), 0.03 * bigS / (m0 + 2 * m));
    // The same jump, half the slope change, at the pulse's end.
    EXPECT_NEAR(slopeJump(fx, kPulseEnd, h) / (-dF / 2), forceJump.back(),
                1e-3 * std::abs(forceJump.back()));
  }
  // Measured: force 0.0202, 0.0180, 0.0163; moment 2.59, 1.83, 0.128 in; likeness of the
  // moment to the pulse 0.98, 0.70, 0.08.
  EXPECT_LT(std::abs(forceJump[1]), std::abs(forceJump[0]));
  EXPECT_LT(std::abs(forceJump[2]), std::abs(forceJump[1]));
  EXPECT_LT(std::abs(momentJump[1]), 0.8 * std::abs(momentJump[0]));
  EXPECT_LT(std::abs(momentJump[2]), 0.1 * std::abs(momentJump[0]));
  EXPECT_GT(likeness[0], 0.95);
  EXPECT_LT(likeness[1], likeness[0]);
  EXPECT_LT(likeness[2], 0.3);
  std::printf("Figure 31: slope jump / pulse's, force %.4f %.4f %.4f, moment %.3f %.3f %.3f in; "
              "moment likeness %.3f %.3f %.3f\n",
              -forceJump[0], -forceJump[1], -forceJump[2], -momentJump[0], -momentJump[1],
              -momentJump[2], likeness[0], likeness[1], likeness[2]);
}

TEST_F(ReportStudiesRollup, Fig31Plot) {
  const flexdyn::test::RunResult r = runFlexdyn(
      "plot fig31_one.h5r --datasets /loads/array_1/modal_acceleration/moment --format png "
      "--out plots31",
      dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  bool png = false;
  for (const auto& e : fs::directory_iterator(dir_ / "plots31"))
    png = png || slurp(e.path()).substr(0, 4) == "\x89PNG";
  EXPECT_TRUE(png);
}

// ---- Figures 34-35 ---------------------------------------------------------------------------

TEST_F(ReportStudiesRollup, Fig34FlexibleCoreAddsTheCoreBoomMode) {
  const ResultsReader flex(dir_ / "fig34_flexible_core.h5r"), rigid(dir_ / "fig31_array_modes.h5r");
  const std::vector<double> ff = load(flex, "array_1", "force", 0),
                            fr = load(rigid, "array_1", "force", 0);
  const Spectrum sf = spectrum(flex.time(), ff, 6.0), sr = spectrum(rigid.time(), fr, 6.0);
  // The flexible core's load: its largest component above 1 Hz is a coupled mode of the
  // system (system-modes) and as large as the wings' (measured 2.48 Hz, 3.46 lbf, against
  // 4.19 at 0.80 Hz and 4.03 at 0.10 Hz).
  const auto [fc, ac] = sf.largest(1.0, 6.0);
  const auto [fa, aa] = sf.largest(0.04, 1.0);
  EXPECT_LT(nearest(systemFrequencies("fig34_flexible_core.toml", dir_), fc), 0.04) << fc;
  EXPECT_GT(ac, 0.5 * aa);
  // The rigid core's has none of it (measured 0.02 of it), and the same array content at the
  // wings' fundamental (measured 4.03 and 4.04 lbf).
  EXPECT_LT(sr.at(fc), 0.05 * ac);
  EXPECT_NEAR(sr.at(0.1), sf.at(0.1), 0.05 * sf.at(0.1));
  // At the pulse's apex the flexible core filters the corner that the rigid core passes
  // (Figure 31's residual mass): measured 0.0009 against 0.0163 of the pulse's slope jump.
  const double h = 0.01;
  EXPECT_LT(std::abs(slopeJump(ff, kApex, h)), 0.1 * std::abs(slopeJump(fr, kApex, h)));
  std::printf("Figures 34-35: flexible core's mode %.2f Hz, %.2f lbf (rigid %.3f); array %.2f Hz "
              "%.2f lbf; corner jumps %.4f, %.4f\n",
              fc, ac, sr.at(fc), fa, aa, slopeJump(ff, kApex, h) / (4 * kPulse),
              slopeJump(fr, kApex, h) / (4 * kPulse));
}

// ---- Figures 38-39 ---------------------------------------------------------------------------

TEST_F(ReportStudiesRollup, Fig38LoadIsLinearInThePulseMagnitude) {
  // Nothing turns (the pulse acts through the centre of mass), and the loads the pulse drives,
  // the force along x and the moment about y, are P times one history, to round-off (fixed
  // steps). The force along the wing's boom (z) is second order in P, a product of first-order
  // motions (round-off with a rigid core; presumably the core's modal slope at the attachment
  // turning the wing's frame): measured 0.0048 lbf at 1000 lbf, 4 times that at 2000.
  const ResultsReader one(dir_ / "fig38_pulse_magnitude.h5r");
  const std::vector<double> fx = load(one, "array_1", "force", 0),
                            my = load(one, "array_1", "moment", 1);
  const std::vector<double> fz = load(one, "array_1", "force", 2);
  for (const auto& [file, p] :
       {std::pair{"fig38_500.0.h5r", 500.0}, std::pair{"fig38_2000.0.h5r", 2000.0}}) {
    SCOPED_TRACE(file);
    const ResultsReader other(dir_ / file);
    const double q = kPulse / p;
    double dF = 0, dM = 0, dZ = 0;
    const std::vector<double> ofx = load(other, "array_1", "force", 0),
                              omy = load(other, "array_1", "moment", 1),
                              ofz = load(other, "array_1", "force", 2);
    for (std::size_t k = 0; k < fx.size(); ++k) {
      dF = std::max(dF, std::abs(ofx[k] * q - fx[k]));
      dM = std::max(dM, std::abs(omy[k] * q - my[k]));
      dZ = std::max(dZ, std::abs(ofz[k] * q * q - fz[k]));
    }
    EXPECT_LT(dF, 1e-10 * peak(fx));
    EXPECT_LT(dM, 1e-10 * peak(my));
    EXPECT_LT(dZ, 1e-3 * peak(fz));
    // The other components are round-off.
    EXPECT_LT(peak(load(other, "array_1", "force", 1)), 1e-9 * peak(ofx));
    EXPECT_LT(peak(load(other, "array_1", "moment", 0)), 1e-9 * peak(omy));
    EXPECT_LT(peak(load(other, "array_1", "moment", 2)), 1e-9 * peak(omy));
  }
  EXPECT_GT(peak(fz), 1e-5 * peak(fx));
  EXPECT_LT(peak(fz), 1e-3 * peak(fx));
  // Newmark's fixed steps against Adams on the same case (fig34_flexible_core.toml): an
  // independent integration. Newmark's phase lag, (h w)^2 / 12 a period, is 1.3e-4 of a period
  // for the 2.49 Hz mode (3.5 lbf of the load): after 25 periods (10 s) 0.02 rad, 0.07 lbf, 0.35 %
  // of the peak (measured 0.37 %; 0.057 % over the first 2 s).
  const ResultsReader adams(dir_ / "fig34_flexible_core.h5r");
  const std::vector<double> b = load(adams, "array_1", "force", 0);
  const double early = flexdyn::test::maxDifference(fx, b, 201) / peak(b),
               later = flexdyn::test::maxDifference(fx, b, 1001) / peak(b);
  EXPECT_LT(early, 1.5e-3);
  EXPECT_LT(later, 6e-3);
  std::printf("Figure 38: z force %.2e of x; Newmark against Adams, max difference / peak %.2e "
              "(2 s), %.2e (10 s)\n",
              peak(fz) / peak(fx), early, later);
}

TEST_F(ReportStudiesRollup, Fig39PeakLoadRisesAsThePulseNearsAModalPeriod) {
  // The modes that carry the load: the largest components of the 1 s pulse's load spectrum,
  // each a coupled system mode (measured 0.80, 0.10 and 2.48 Hz).
  const ResultsReader base(dir_ / "fig38_pulse_magnitude.h5r");
  const std::vector<double> f = systemFrequencies("fig38_pulse_magnitude.toml", dir_);
  const auto maxima = spectrum(base.time(), load(base, "array_1", "force", 0), 6.0).maxima();
  ASSERT_GE(maxima.size(), 3u);
  std::vector<double> periods;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LT(nearest(f, maxima[i].first), 0.04) << maxima[i].first;
    periods.push_back(1.0 / maxima[i].first);
  }
  ASSERT_NO_FATAL_FAILURE(
      sweep("fig39_sweep.toml", "[0.1, 0.2, 0.3, 0.5, 0.8, 1.2, 1.6, 4, 8, 14, 28]", "sweep39"));
  const std::vector<std::vector<double>> rows =
      sweepColumns(dir_ / "sweep39/sweep.csv",
                   {"pulse_duration", "loads.array_1.modal_acceleration.force.x.peak"});
  ASSERT_EQ(rows.size(), 11u);
  // Each interior maximum of the peak load against the duration lies within a factor 2 of one
  // of those modes' periods (measured: 0.3 s for 0.40 s, 1.2 s for 1.25 s, 14 s for 10.0 s), and
  // there is one for each; the largest is the wings' fundamental's.
  std::vector<double> at;
  for (std::size_t i = 1; i + 1 < rows.size(); ++i)
    if (rows[i][1] > rows[i - 1][1] && rows[i][1] > rows[i + 1][1]) at.push_back(rows[i][0]);
  ASSERT_EQ(at.size(), 3u);
  for (double tMax : at) {
    double ratio = 1e300;
    for (double tn : periods)
      if (std::abs(std::log(tMax / tn)) < std::abs(std::log(ratio))) ratio = tMax / tn;
    EXPECT_GT(ratio, 0.5) << tMax;
    EXPECT_LT(ratio, 2.0) << tMax;
  }
  const auto top =
      std::max_element(rows.begin(), rows.end(), [](auto& x, auto& y) { return x[1] < y[1]; });
  const double fundamental = *std::max_element(periods.begin(), periods.end());
  EXPECT_GT((*top)[0], 0.5 * fundamental);
  EXPECT_LT((*top)[0], 2.0 * fundamental);
  EXPECT_EQ(slurp(dir_ / "sweep39/plots/loads_array_1__pulse_duration.png").substr(0, 4),
            "\x89PNG");
  std::printf("Figure 39: maxima at T = %.2g, %.2g, %.2g s; periods %.3g %.3g %.3g s\n", at[0],
              at[1], at[2], periods[0], periods[1], periods[2]);
}

// ---- Figures 40-41 ---------------------------------------------------------------------------

TEST_F(ReportStudiesRollup, Fig40And41LoadFallsAsTheStationMassRises) {
  const double wings = 2 * 2930.0 / 386.0886;
  const double core =
      peak(load(ResultsReader(dir_ / "fig31_array_modes.h5r"), "array_1", "force", 0));
  const double zeroG =
      peak(load(ResultsReader(dir_ / "fig40_zero_g_station.h5r"), "array_1", "force", 0));
  // Measured 18.53 and 6.64 lbf: the ratio of the total masses, 630.5 / 230.5, within 3 %.
  EXPECT_LT(zeroG, 0.5 * core);
  EXPECT_NEAR(core * (215.36 + wings) / (zeroG * (615.36 + wings)), 1.0, 0.03);
  // The shipped masses cut to four, the pulse peaks to two.
  const std::string fig41 = std::regex_replace(
      flexdyn::test::shippedSweep("fig41_sweep.toml", "[215.36, 615.36, 2000, 4000]"),
      std::regex("values = \\[500, 1000, 2000\\]"), "values = [500, 1000]");
  ASSERT_NO_FATAL_FAILURE(sweep("fig41_sweep.toml", fig41, "sweep41"));
  const std::vector<std::vector<double>> rows =
      sweepColumns(dir_ / "sweep41/sweep.csv",
                   {"station_mass", "pulse_peak", "loads.array_1.modal_acceleration.force.x.peak"});
  ASSERT_EQ(rows.size(), 8u);
  std::vector<double> perKilo; // peak per 1000 lbf of pulse, by mass
  for (std::size_t i = 0; i < rows.size(); i += 2) {
    SCOPED_TRACE(rows[i][0]);
    ASSERT_EQ(rows[i][1], 500.0);
    ASSERT_EQ(rows[i + 1][1], 1000.0);
    EXPECT_NEAR(rows[i + 1][2], 2 * rows[i][2], 5e-8 * rows[i + 1][2]); // linear (9 digits)
    perKilo.push_back(rows[i + 1][2]);
  }
  // The core's mass on a rigid station of the zero-G station's shape: Figure 31's load (only the
  // mass enters a translation), to the table's 9 digits.
  EXPECT_NEAR(perKilo[0], core, 5e-8 * core);
  EXPECT_NEAR(perKilo[1], zeroG, 5e-8 * zeroG);
  // Falling, and as 1 / (total mass): peak * (M + wings) within 3 % over the sweep, within
  // 0.5 % between the two heaviest (measured 4272, 4189, 4157, 4150 lbf * lb-s^2/in).
  const double masses[] = {215.36, 615.36, 2000, 4000};
  for (std::size_t i = 1; i < perKilo.size(); ++i) EXPECT_LT(perKilo[i], perKilo[i - 1]);
  const double last = perKilo[3] * (masses[3] + wings);
  for (std::size_t i = 0; i < perKilo.size(); ++i)
    EXPECT_NEAR(perKilo[i] * (masses[i] + wings) / last, 1.0, i < 2 ? 0.03 : 0.005) << masses[i];
  EXPECT_EQ(slurp(dir_ / "sweep41/plots/loads_array_1__station_mass.png").substr(0, 4), "\x89PNG");
}

// ---- Figures 42-43 ---------------------------------------------------------------------------

TEST_F(ReportStudiesRollup, Fig42And43InPlaneAgainstOutOfPlane) {
  const ResultsReader in(dir_ / "fig42_in_plane.h5r"), out(dir_ / "fig43_out_of_plane.h5r");
  const std::vector<double> f = systemFrequencies("fig42_in_plane.toml", dir_);
  // The in-plane pulse loads the wings in their plane only (x; y is the wings' normal): by
  // symmetry, to round-off (measured 1.5e-7). The out-of-plane pulse also turns the station
  // about z (it acts 556 in ahead of the centre of mass); the in-plane load is then that turn's
  // centrifugal part (measured 2 %).
  const std::vector<double> inX = load(in, "array_1", "force", 0),
                            outY = load(out, "array_1", "force", 1);
  EXPECT_LT(peak(load(in, "array_1", "force", 1)), 1e-6 * peak(inX));
  EXPECT_LT(peak(load(out, "array_1", "force", 0)), 0.05 * peak(outY));
  // Each is led above 1 Hz by a coupled core-boom mode, not the same one (measured 2.48 and
  // 2.64 Hz), and modulated by the wings' fundamentals near 0.1 Hz.
  const Spectrum sIn = spectrum(in.time(), inX, 6.0), sOut = spectrum(out.time(), outY, 6.0);
  const auto [fIn, aIn] = sIn.largest(1.0, 6.0);
  const auto [fOut, aOut] = sOut.largest(1.0, 6.0);
  EXPECT_LT(nearest(f, fIn), 0.04) << fIn;
  EXPECT_LT(nearest(f, fOut), 0.04) << fOut;
  EXPECT_GT(std::abs(fOut - fIn), 0.1);
  // Out of plane the core-boom mode is the largest component of all (measured 11.4 lbf against
  // 6.0 at 0.10 Hz); in plane it is as large as the wings' (3.5 against 4.2).
  EXPECT_GT(aOut, sOut.largest(0.04, 1.0).second);
  EXPECT_GT(aIn, 0.5 * sIn.largest(0.04, 1.0).second);
  const auto lowIn = sIn.largest(0.04, 0.2), lowOut = sOut.largest(0.04, 0.2);
  EXPECT_GT(lowIn.second, 0.25 * aIn);
  EXPECT_GT(lowOut.second, 0.25 * aOut);
  EXPECT_LT(nearest(f, lowIn.first), 0.03);
  EXPECT_LT(nearest(f, lowOut.first), 0.03);
  std::printf("Figures 42-43: in-plane %.2f Hz %.2f lbf, low %.2f Hz %.2f; out-of-plane %.2f Hz "
              "%.2f lbf, low %.2f Hz %.2f\n",
              fIn, aIn, lowIn.first, lowIn.second, fOut, aOut, lowOut.first, lowOut.second);
}

// ---- Figures 44-45 ---------------------------------------------------------------------------

/// The loads of A and B are mirror images in the plane normal to axis `a` (1 = y, 2 = z):
/// F_B = R F_A, M_B = -R M_A (a pseudo-vector), R the reflection. Returns the largest
/// departure over the peak of A's force, and of its moment.
std::pair<double, double> mirrorDeparture(const ResultsReader& r, const std::string& a,
                                          const std::string& b, std::size_t axis) {
  double fPeak = 0, mPeak = 0, fd = 0, md = 0;
  for (std::size_t c = 0; c < 3; ++c) {
    const double sf = c == axis ? -1 : 1;
    const auto fa = load(r, a, "force", c), fb = load(r, b, "force", c);
    const auto ma = load(r, a, "moment", c), mb = load(r, b, "moment", c);
    fPeak = std::max(fPeak, peak(fa));
    mPeak = std::max(mPeak, peak(ma));
    for (std::size_t k = 0; k < fa.size(); ++k) {
      fd = std::max(fd, std::abs(fb[k] - sf * fa[k]));
      md = std::max(md, std::abs(mb[k] + sf * ma[k]));
    }
  }
  return {fd / fPeak, md / mPeak};
}

TEST_F(ReportStudiesRollup, Fig44And45ModulesLowerTheWingLoad) {
  const double wings = 2 * 2930.0 / 386.0886;
  const ResultsReader none(dir_ / "fig31_array_modes.h5r"), two(dir_ / "fig44_two_modules.h5r"),
      four(dir_ / "fig45_four_modules.h5r");
  // The wing's peak against the total mass (measured 18.53, 9.87, 6.56 lbf; times the total
  // mass 4271, 4249, 4138).
  const double p0 = peak(load(none, "array_1", "force", 0)),
               p2 = peak(load(two, "array_1", "force", 0)),
               p4 = peak(load(four, "array_1", "force", 0));
  EXPECT_LT(p2, 0.6 * p0);
  EXPECT_LT(p4, 0.75 * p2);
  EXPECT_NEAR(p2 * (415.36 + wings) / (p0 * (215.36 + wings)), 1.0, 0.05);
  EXPECT_NEAR(p4 * (615.36 + wings) / (p0 * (215.36 + wings)), 1.0, 0.05);
  // A module's load: the pulse's shape at the start (its bending pair carries part of its mass;
  // the peak at the apex), then ringing at its coupled mode (system-modes, measured 10.26 Hz),
  // with little low-frequency content (measured 1.06 lbf at 0.10 Hz against a 233 lbf peak).
  const std::vector<double> mod = load(two, "module_1", "force", 0);
  EXPECT_GT(pulseLikeness(mod), 0.95);
  const auto at = std::max_element(mod.begin(), mod.end(),
                                   [](double x, double y) { return std::abs(x) < std::abs(y); });
  EXPECT_EQ(static_cast<std::size_t>(at - mod.begin()), kApex);
  const Spectrum s = spectrum(two.time(), mod, 15.0);
  const auto [fm, am] = s.maxima().front();
  EXPECT_GT(fm, 8.48);
  EXPECT_LT(nearest(systemFrequencies("fig44_two_modules.toml", dir_), fm), 0.04) << fm;
  EXPECT_LT(s.largest(0.04, 1.0).second, 0.01 * peak(mod));
  // The modules and the wings are mirror images (z -> -z), and so are their loads: to 1e-5 of
  // the peaks (measured 4e-6 for the wings, 1e-6 for the modules). The modules' bending pair is
  // degenerate to round-off and its split is the eigensolver's: it lets a part in 1e6 of the x
  // pulse into y, where the mirror images differ.
  for (const auto& [r, pairs] :
       {std::pair{&two, std::vector<std::pair<std::string, std::string>>{{"module_1", "module_2"},
                                                                         {"array_1", "array_2"}}},
        std::pair{&four, std::vector<std::pair<std::string, std::string>>{{"module_1", "module_2"},
                                                                          {"module_3", "module_4"},
                                                                          {"array_1", "array_2"}}}})
    for (const auto& [a, b] : pairs) {
      const auto [fd, md] = mirrorDeparture(*r, a, b, 2);
      EXPECT_LT(fd, 1e-5) << a << " " << b;
      EXPECT_LT(md, 1e-5) << a << " " << b;
    }
  std::printf("Figures 44-45: wing peaks %.2f %.2f %.2f lbf; module mode %.2f Hz %.2f lbf, "
              "likeness %.3f\n",
              p0, p2, p4, fm, am, pulseLikeness(mod));
}

TEST_F(ReportStudiesRollup, Fig45TwelveAppendagesMirroredPairsCarryMirroredLoads) {
  const ResultsReader r(dir_ / "fig45_twelve_appendages.h5r");
  ASSERT_EQ(r.groups("/loads").size(), 12u);
  // Momentum after the pulse: its impulse (closed form), along x.
  for (std::size_t c = 0; c < 3; ++c) {
    const std::vector<double> p = column(r, "/invariants/linear_momentum", c);
    for (std::size_t k = kPulseEnd; k < p.size(); k += 500)
      EXPECT_NEAR(p[k], c == 0 ? kPulse / 2 : 0.0, 1e-6 * kPulse / 2) << c;
  }
  // Mirror pairs: z -> -z (the wings, the stub modules), y -> -y (the core's modules).
  const std::vector<std::tuple<const char*, const char*, std::size_t>> pairs{
      {"array_1", "array_2", 2},   {"module_1", "module_2", 2}, {"module_3", "module_4", 2},
      {"module_5", "module_6", 1}, {"module_7", "module_8", 1}, {"module_9", "module_10", 1}};
  double worst = 0;
  for (const auto& [a, b, axis] : pairs) {
    const auto [fd, md] = mirrorDeparture(r, a, b, axis);
    EXPECT_LT(fd, 1e-5) << a << " " << b; // measured 8e-7 at worst
    EXPECT_LT(md, 1e-5) << a << " " << b;
    worst = std::max({worst, fd, md});
  }
  std::printf("Figure 45, 12 appendages: worst mirror departure %.1e\n", worst);
}

} // namespace
