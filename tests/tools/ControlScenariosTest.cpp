// The report's control-system figures end to end through the CLI, on the shipped files
// (docs/validation.md, "Figure 46" .. "Figure 49"):
//   fig46_reaction_jets.toml: the first switch-off, each coast and firing against the rigid
//     closed forms, the attitude inside the deadband's cycle;
//   fig47_nonlinear_drive.toml with the 17-mode wing and with `modes = []` (rigid wing): both
//     stick, final angles from the closed form and the energy left, motor work, the hinge-axis
//     peak at K_F, the stuck hinge's holding torque, energy = motor + friction work;
//   fig48_cmg.toml (and its rigid wing): the CMG torque within its limit, the attitude error
//     oscillating at the coupled wing's frequency after the stick;
//   fig49_sweep.toml (flexdyn sweep): the table's shape and trends.
// The wing's database is made as the scenarios' headers say (mesh station, modes array).
#include "solve/ResultsReader.hpp"
#include "tests/tools/ResultsColumn.hpp"
#include "tests/tools/RunFlexdyn.hpp"
#include "tests/tools/SweepCsv.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <numbers>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using flexdyn::solve::ResultsReader;
using flexdyn::test::column;
using flexdyn::test::peak;
using flexdyn::test::slurp;

namespace {

constexpr double kDeg = std::numbers::pi / 180;

// fig46_reaction_jets.toml: I_z, a jet's 200 lbf at 360 in from the centre of mass, eq. 27's
// constants, the deadband, the hysteresis and the 1 deg initial error.
constexpr double kIz = 3.3455665e7, kJetTorque = 200.0 * 360.0, kK1 = 2.0, kK2 = 0.5;
constexpr double kDeadband = 0.5 * kDeg, kHysteresis = 0.1 * kDeg, kTheta0 = 1.0 * kDeg;
// fig47_nonlinear_drive.toml and fig48_cmg.toml: the drive's K_M, K_F, the 12 deg error; the
// CMG's torque limit.
constexpr double kKM = 12000.0, kKF = 10800.0, kError0 = 12.0 * kDeg, kCmgLimit = 12000.0;

/// A shipped scenario with its wing made rigid (`modes = []`).
std::string rigidWing(const std::string& text) {
  const std::regex all("\nmodes = \"all\"");
  EXPECT_TRUE(std::regex_search(text, all));
  return std::regex_replace(text, all, "\nmodes = []");
}

/// Fig. 47's structure alone, the wing fixed (no hinge, no control): for `system-modes`.
std::string fixedWingStructure(const std::string& text) {
  std::string s = text.substr(0, text.find("[[control."));
  s = std::regex_replace(s, std::regex("hinge_axes = [^\n]*\n"), "");
  return std::regex_replace(s, std::regex("\\[initial.array_1\\]\nhinge_angles_deg = [^\n]*\n"),
                            "");
}

/// Index of the first output after the hinge's last stick (locked 0 -> 1).
std::size_t afterLastStick(const std::vector<double>& locked) {
  std::size_t k = 0;
  for (std::size_t i = 1; i < locked.size(); ++i)
    if (locked[i] > 0.5 && locked[i - 1] < 0.5) k = i;
  return k;
}

/// Local extrema of v at samples from `from` on.
int extrema(const std::vector<double>& v, std::size_t from) {
  int n = 0;
  for (std::size_t i = std::max<std::size_t>(from, 1); i + 1 < v.size(); ++i)
    if ((v[i] - v[i - 1]) * (v[i + 1] - v[i]) < 0) ++n;
  return n;
}

/// The largest peak |v| among the listed one-column datasets.
double peakOf(const ResultsReader& r, const std::vector<std::string>& paths) {
  double p = 0;
  for (const std::string& path : paths) p = std::max(p, peak(column(r, path, 0)));
  return p;
}

/// The runs a test needs, each made once per process (ctest runs every test on its own).
class ControlScenarios : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = flexdyn::test::emptyDirectory("flexdyn-control-scenarios");
    const fs::path src = fs::path(FLEXDYN_SOURCE_DIR) / "data/scenarios";
    for (const char* f :
         {"fig46_reaction_jets.toml", "fig47_nonlinear_drive.toml", "fig48_cmg.toml"})
      fs::copy_file(src / f, dir_ / f);
    const std::string fig47 = slurp(src / "fig47_nonlinear_drive.toml");
    std::ofstream(dir_ / "fig47_rigid.toml") << rigidWing(fig47);
    std::ofstream(dir_ / "fig48_rigid.toml") << rigidWing(slurp(src / "fig48_cmg.toml"));
    std::ofstream(dir_ / "fixed_wing.toml") << fixedWingStructure(fig47);
    made_.clear();
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  /// "fig46"; "wing" (the database); "fig47", "fig48": flexible and rigid wing (fig48 also the
  /// fixed-wing system modes). Call inside ASSERT_NO_FATAL_FAILURE.
  static void make(const std::string& what) {
    if (made_.count(what)) return;
    if (what != "fig46" && what != "wing") {
      ASSERT_NO_FATAL_FAILURE(make("wing"));
    }
    const std::map<std::string, std::vector<std::string>> commands{
        {"fig46", {"simulate fig46_reaction_jets.toml --out fig46.h5 -q"}},
        {"wing",
         {"mesh station --out decks",
          "modes decks/array.bdf --out station.h5 --component array --nmodes 17 --interface "
          "1000 -q"}},
        {"fig47",
         {"simulate fig47_nonlinear_drive.toml --out fig47.h5 -q",
          "simulate fig47_rigid.toml --out fig47_rigid.h5 -q"}},
        {"fig48",
         {"simulate fig48_cmg.toml --out fig48.h5 -q",
          "simulate fig48_rigid.toml --out fig48_rigid.h5 -q",
          "system-modes fixed_wing.toml --out fixed_wing_modes.csv"}}};
    ASSERT_NO_FATAL_FAILURE(flexdyn::test::runFlexdynAll(commands.at(what), dir_));
    made_.insert(what);
  }

  static inline fs::path dir_;
  static inline std::set<std::string> made_;
};

// ---- Figure 46 ---------------------------------------------------------------------------

TEST_F(ControlScenarios, Fig46FirstSwitchOffIsTheRigidClosedForm) {
  ASSERT_NO_FATAL_FAILURE(make("fig46"));
  const ResultsReader r(dir_ / "fig46.h5");
  const auto ev = r.read("/control/events"); // [ne, 3]: time, function, direction
  ASSERT_GE(ev.dims[0], 1u);
  // Fired -1 from t = 0 (e(0) = -K1 K2 theta0 = -1 deg); the attitude theta0 - a t^2/2 makes
  // e = K1 (K2 (a t^2/2 - theta0) + a t) rise through the off line -(theta_DB - h) at the root
  // of (K2 a/2) t^2 + a t + (theta_DB - h)/K1 - K2 theta0 = 0: g_low (function 1) rising.
  const double a = kJetTorque / kIz, A = 0.5 * kK2 * a,
               C = (kDeadband - kHysteresis) / kK1 - kK2 * kTheta0;
  const double tOff = (-a + std::sqrt(a * a - 4 * A * C)) / (2 * A);
  EXPECT_EQ(ev.values[1], 1.0);
  EXPECT_EQ(ev.values[2], 1.0);
  // e is good to about rtol (1e-10) x its scale (1e-2 rad) and crosses the line at
  // K1 a (K2 t + 1) = 8e-3 rad/s: ~1e-10 s; 1e-8 t_off = 1.7e-8 s keeps a margin of 40 over the
  // measured 4.2e-10 s (t_off = 1.7057 s).
  EXPECT_NEAR(ev.values[0], tOff, 1e-8 * tOff);
  RecordProperty("fig46_first_switch_off_s", std::to_string(ev.values[0]));
}

TEST_F(ControlScenarios, Fig46CoastsAndFiringsMatchTheRigidClosedForms) {
  ASSERT_NO_FATAL_FAILURE(make("fig46"));
  // The rigid limit cycle is neutral (each firing maps the coasting rate omega to about
  // 2 omega_c - omega), so it is checked firing by firing from the rate read inside each coast:
  //  - a coast lasts |de| / (K1 K2 |omega|), de from the off line +-(theta_DB - h) just left to
  //    the next firing's on line +-theta_DB (e' = -K1 K2 omega);
  //  - a firing of sign s from rate omega lasts the root tau of
  //    K2 a tau^2/2 + (K2 s omega + a) tau - h/K1 = 0 (e falls back by h).
  const ResultsReader r(dir_ / "fig46.h5");
  const auto ev = r.read("/control/events");
  const std::vector<double>& t = r.time();
  const std::vector<double> wz = column(r, "/states/rate", 2);
  const double a = kJetTorque / kIz;
  const auto at = [&](std::size_t i, int c) { return ev.values[3 * i + c]; };
  int firings = 0;
  for (std::size_t i = 1; i + 1 < ev.dims[0]; i += 2) {
    const double off = at(i - 1, 0), on = at(i, 0), end = at(i + 1, 0);
    ASSERT_EQ(at(i + 1, 1), at(i, 1));     // a firing ends on its own side's off line
    const int s = at(i, 1) == 0 ? +1 : -1; // g_up rising fires +1, g_low falling -1
    double w = std::nan("");
    for (std::size_t k = 0; k < t.size() && std::isnan(w); ++k)
      if (t[k] > off && t[k] < on) w = wz[k];
    if (std::isnan(w)) continue; // no output inside this coast
    const double eOff = (at(i - 1, 1) == 0 ? 1 : -1) * (kDeadband - kHysteresis);
    // Tolerances: 1e-9 relative and 1e-8 s, from the integration's 1e-10 (measured 2e-12
    // relative and 7.3e-10 s at most).
    EXPECT_NEAR(on - off, std::abs(s * kDeadband - eOff) / (kK1 * kK2 * std::abs(w)),
                1e-9 * (on - off))
        << "coast before t = " << on;
    const double b = kK2 * s * w + a;
    const double tau = (-b + std::sqrt(b * b + 2 * kK2 * a * kHysteresis / kK1)) / (kK2 * a);
    EXPECT_NEAR(end - on, tau, 1e-8) << "firing at t = " << on;
    ++firings;
  }
  EXPECT_GE(firings, 10); // measured: 13 in 400 s, each with an output inside its coast
  RecordProperty("fig46_checked_firings", firings);
}

TEST_F(ControlScenarios, Fig46AttitudeStaysInTheDeadbandCycle) {
  ASSERT_NO_FATAL_FAILURE(make("fig46"));
  // After the first switch-off |e| <= theta_DB (a firing turns e back at once, |K2 omega| < a),
  // so |phi| <= theta_DB / (K1 K2) + |omega| / K2.
  const ResultsReader r(dir_ / "fig46.h5");
  const auto ev = r.read("/control/events");
  const std::vector<double> qw = column(r, "/states/attitude", 0),
                            qz = column(r, "/states/attitude", 3),
                            wz = column(r, "/states/rate", 2);
  int checked = 0;
  for (std::size_t k = 0; k < r.time().size(); ++k)
    if (r.time()[k] > ev.values[0]) {
      const double phi = 2 * std::atan2(qz[k], qw[k]);
      EXPECT_LE(std::abs(phi), kDeadband / (kK1 * kK2) + std::abs(wz[k]) / kK2 + 1e-9)
          << "t = " << r.time()[k];
      ++checked;
    }
  EXPECT_GT(checked, 700);
}

// ---- Figure 47 ---------------------------------------------------------------------------

struct DriveRun {
  std::vector<double> t, angle, rate, locked, holding, motorWork, frictionWork, energy, mx, my, mz;
  explicit DriveRun(const fs::path& file) {
    const ResultsReader r(file);
    t = r.time();
    angle = column(r, "/control/drive/angle", 0);
    rate = column(r, "/control/drive/rate", 0);
    locked = column(r, "/control/drive/locked", 0);
    holding = column(r, "/control/drive/holding_torque", 0);
    motorWork = column(r, "/control/drive/motor_work", 0);
    frictionWork = column(r, "/control/drive/friction_work", 0);
    energy = column(r, "/invariants/energy", 0);
    mx = column(r, "/loads/array_1/modal_acceleration/moment", 0);
    my = column(r, "/loads/array_1/modal_acceleration/moment", 1);
    mz = column(r, "/loads/array_1/modal_acceleration/moment", 2);
  }
};

// The rigid wing's stop: the motor (K_M - K_F net) accelerates it over the 12 deg and friction
// (K_F) stops it, the same effective inertia both ways: (K_M - K_F)/K_F x 12 deg past the null.
const double kRigidStop = -(kKM - kKF) / kKF * kError0;

TEST_F(ControlScenarios, Fig47BothWingsReachTheNullAndStick) {
  ASSERT_NO_FATAL_FAILURE(make("fig47"));
  for (const char* f : {"fig47.h5", "fig47_rigid.h5"}) {
    SCOPED_TRACE(f);
    const DriveRun d(dir_ / f);
    EXPECT_EQ(d.locked.back(), 1.0);
    EXPECT_LT(std::abs(d.rate.back()), 1e-12); // held (measured 2e-16 rad/s)
    // The motor works over the 12 deg only (off at the null): K_M x 12 deg (2513.27 in lbf).
    EXPECT_NEAR(d.motorWork.back(), kKM * kError0, 1e-9 * kKM * kError0);
    // Energy: the drive's work states are all that enters (measured within 2.6e-6 in lbf).
    for (std::size_t k = 0; k < d.t.size(); ++k)
      ASSERT_NEAR(d.energy[k] - d.energy[0], d.motorWork[k] + d.frictionWork[k],
                  1e-7 * kKM * kError0)
          << "t = " << d.t[k];
  }
}

TEST_F(ControlScenarios, Fig47FinalAnglesAreTheClosedFormLessTheVibrationLeft) {
  ASSERT_NO_FATAL_FAILURE(make("fig47"));
  const DriveRun rigid(dir_ / "fig47_rigid.h5"), flex(dir_ / "fig47.h5");
  EXPECT_NEAR(rigid.angle.back(), kRigidStop, 1e-9); // measured 3e-13 rad apart (-1.3333 deg)
  // The flexible wing never slips backwards, so friction_work = -K_F x (theta0 - theta_end) and
  // by the energy balance theta_end = the rigid stop + E_vib / K_F, E_vib the vibration energy
  // the stuck wing keeps (measured 21.3 in lbf: -1.2204 deg).
  for (double w : flex.rate) ASSERT_LE(w, 1e-12);
  const double vibration = flex.energy.back() - flex.energy[0];
  EXPECT_GT(vibration, 1.0);
  EXPECT_NEAR(flex.angle.back(), kRigidStop + vibration / kKF, 1e-7 * kError0);
  RecordProperty("fig47_final_angle_deg", std::to_string(flex.angle.back() / kDeg));
  RecordProperty("fig47_rigid_final_angle_deg", std::to_string(rigid.angle.back() / kDeg));
}

TEST_F(ControlScenarios, Fig47HingeAxisTorqueIsCappedByFrictionFlexibilityLoadsTheStuckHinge) {
  ASSERT_NO_FATAL_FAILURE(make("fig47"));
  const DriveRun rigid(dir_ / "fig47_rigid.h5"), flex(dir_ / "fig47.h5");
  // A torque-source drive with Coulomb friction: the hinge transmits the drive's torque, K_F
  // at most (a stuck hinge slips beyond it), with or without the wing's flexibility.
  EXPECT_NEAR(peak(flex.mx), kKF, 1e-9 * kKF);
  EXPECT_NEAR(peak(rigid.mx), kKF, 1e-9 * kKF);
  // While stuck the flexible wing's vibration loads the hinge (measured up to 9168 in lbf,
  // 0.85 K_F); the rigid wing's hinge holds nothing (measured 6e-19).
  const auto stuckPeak = [](const DriveRun& d) {
    double p = 0;
    for (std::size_t k = afterLastStick(d.locked); k < d.t.size(); ++k)
      p = std::max(p, std::abs(d.holding[k]));
    return p;
  };
  EXPECT_GT(stuckPeak(flex), 0.5 * kKF);
  EXPECT_LT(stuckPeak(rigid), 1e-9 * kKF);
  // The transverse interaction moments: measured 65.9 against 40.8 in lbf (+61 %), small
  // beside the hinge-axis torque.
  const double flexT = std::max(peak(flex.my), peak(flex.mz)),
               rigidT = std::max(peak(rigid.my), peak(rigid.mz));
  EXPECT_GT(flexT, 1.3 * rigidT);
  EXPECT_LT(flexT, 0.01 * kKF);
  RecordProperty("fig47_stuck_holding_torque", std::to_string(stuckPeak(flex)));
  RecordProperty("fig47_transverse_flexible_rigid",
                 std::to_string(flexT) + " " + std::to_string(rigidT));
}

// ---- Figure 48 ---------------------------------------------------------------------------

TEST_F(ControlScenarios, Fig48CmgTorqueStaysWithinItsLimit) {
  ASSERT_NO_FATAL_FAILURE(make("fig48"));
  for (const char* f : {"fig48.h5", "fig48_rigid.h5"}) {
    SCOPED_TRACE(f);
    const ResultsReader r(dir_ / f);
    const double p =
        peakOf(r, {"/control/cmg/torque_x", "/control/cmg/torque_y", "/control/cmg/torque_z"});
    EXPECT_LE(p, kCmgLimit * (1 + 1e-12)); // measured 9221 (flexible), 7073 (rigid) in lbf
    EXPECT_GT(p, 0.1 * kCmgLimit);
    EXPECT_EQ(column(r, "/control/drive/locked", 0).back(), 1.0);
    EXPECT_NEAR(peak(column(r, "/loads/array_1/modal_acceleration/moment", 0)), kKF, 1e-9 * kKF);
  }
}

TEST_F(ControlScenarios, Fig48AttitudeErrorOscillatesAtTheWingsFrequencyAfterTheStick) {
  ASSERT_NO_FATAL_FAILURE(make("fig48"));
  const ResultsReader flex(dir_ / "fig48.h5"), rigid(dir_ / "fig48_rigid.h5");
  const std::vector<double>& t = flex.time();
  ASSERT_EQ(t.size(), rigid.time().size());
  const std::size_t from = std::max(afterLastStick(column(flex, "/control/drive/locked", 0)),
                                    afterLastStick(column(rigid, "/control/drive/locked", 0)));
  const std::vector<double> ef = column(flex, "/control/cmg/attitude_error_x", 0),
                            er = column(rigid, "/control/cmg/attitude_error_x", 0);
  // After the stick (39 s) the rigid wing's station settles under the CMG's slow loop (measured
  // 2 extrema to 100 s); the flexible wing's rings (12).
  EXPECT_LE(extrema(er, from), 3);
  EXPECT_GE(extrema(ef, from), 8);
  // The difference oscillates at the coupled system's wing modes: its zero crossings (measured
  // 12 from 46.4 to 98.7 s: 0.105 Hz) against `system-modes` of the structure with the wing fixed
  // (0.1019 and 0.1031 Hz; the nearest others 0.064 and 0.19 Hz).
  std::vector<double> crossings;
  for (std::size_t k = from + 1; k < t.size(); ++k) {
    const double d0 = ef[k - 1] - er[k - 1], d1 = ef[k] - er[k];
    if (d0 * d1 < 0) crossings.push_back(t[k - 1] - d0 * (t[k] - t[k - 1]) / (d1 - d0));
  }
  ASSERT_GE(crossings.size(), 8u);
  const double f = (crossings.size() - 1) / (2 * (crossings.back() - crossings.front()));
  std::ifstream modes(dir_ / "fixed_wing_modes.csv");
  double nearest = 0;
  for (std::string line; std::getline(modes, line);) {
    std::smatch m;
    if (std::regex_match(line, m, std::regex("[0-9]+,([0-9.eE+-]+),elastic")) &&
        std::abs(std::stod(m[1]) - f) < std::abs(nearest - f))
      nearest = std::stod(m[1]);
  }
  EXPECT_NEAR(f, nearest, 0.1 * nearest);
  EXPECT_GT(nearest, 0.08);
  EXPECT_LT(nearest, 0.15);
  RecordProperty("fig48_oscillation_hz", std::to_string(f));
}

// ---- Figure 49 ---------------------------------------------------------------------------

TEST_F(ControlScenarios, Fig49SweepTabulatesFallingErrorAndRisingCmgTorque) {
  ASSERT_NO_FATAL_FAILURE(make("fig48"));
  std::ofstream(dir_ / "fig49_sweep.toml")
      << flexdyn::test::shippedSweep("fig49_sweep.toml", "[0.001, 0.01, 0.1]");
  const flexdyn::test::RunResult run =
      flexdyn::test::runFlexdyn("sweep fig49_sweep.toml --out sweep -q", dir_);
  ASSERT_EQ(run.status, 0) << run.err;
  const flexdyn::test::SweepCsv t = flexdyn::test::SweepCsv::read(dir_ / "sweep/sweep.csv");
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.header[3], "K [1/s^2]");
  EXPECT_EQ(t.header[t.column("attitude_error.peak")], "attitude_error.peak [rad]");
  // Per K the report's maxima: the attitude error, the hinge-axis torque, the larger transverse
  // moment and the largest CMG torque.
  std::vector<std::vector<double>> rows;
  const std::string moment = "loads.array_1.modal_acceleration.moment.";
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    ASSERT_EQ(t.rows[i][1], "ok") << t.rows[i][2];
    double cmg = 0;
    for (const char* a : {"x", "y", "z"})
      cmg = std::max(cmg, t.number(i, std::string("control.cmg.torque_") + a + ".peak"));
    rows.push_back({t.number(i, "K"), t.number(i, "attitude_error.peak"),
                    t.number(i, moment + "x.peak"),
                    std::max(t.number(i, moment + "y.peak"), t.number(i, moment + "z.peak")), cmg});
  }
  EXPECT_EQ(rows[0][0], 0.001);
  EXPECT_EQ(rows[1][0], 0.01);
  EXPECT_EQ(rows[2][0], 0.1);
  // K = 0.01 is the shipped fig48_cmg.toml: the same maxima, exactly (flexdyn peaks' numbers).
  const ResultsReader fig48(dir_ / "fig48.h5");
  EXPECT_EQ(rows[1][1],
            peakOf(fig48, {"/control/cmg/attitude_error_x", "/control/cmg/attitude_error_y",
                           "/control/cmg/attitude_error_z"}));
  // Measured (full sweep, docs/validation.md): error 0.0152, 0.0049, 0.0026 rad; CMG torque
  // 1774, 9221, 12000 (the limit from K = 0.02 on); transverse moment 50.8, 37.4, 22.1 in lbf;
  // the hinge-axis torque K_F throughout.
  for (std::size_t i = 0; i < rows.size(); ++i) {
    SCOPED_TRACE("K = " + std::to_string(rows[i][0]));
    EXPECT_NEAR(rows[i][2], kKF, 1e-6 * kKF);
    EXPECT_LE(rows[i][4], kCmgLimit * (1 + 1e-8));
    if (i == 0) continue;
    EXPECT_LT(rows[i][1], 0.8 * rows[i - 1][1]);
    EXPECT_GT(rows[i][4], rows[i - 1][4]);
    EXPECT_LT(rows[i][3], rows[i - 1][3]);
  }
  EXPECT_NEAR(rows[2][4], kCmgLimit, 1e-8 * kCmgLimit);
  EXPECT_EQ(slurp(dir_ / "sweep/plots/attitude_and_other_peaks__K.png").substr(0, 4), "\x89PNG");
}

} // namespace
