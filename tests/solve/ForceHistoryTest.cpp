// Force histories: closed-form values of each shape, the spec grammar, sums, CSV tables and
// their errors (file:line), and evaluation without allocation.
#include "solve/ForceHistory.hpp"
#include "tests/solve/AllocationCounter.hpp" // evaluation must not allocate

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <numbers>
#include <unistd.h>

namespace fs = std::filesystem;
using flexdyn::solve::ForceHistory;
using flexdyn::solve::ForceHistoryError;

namespace {

fs::path writeFile(const std::string& name, const std::string& text) {
  const fs::path p =
      fs::temp_directory_path() / ("flexdyn-fh-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(p) << text;
  return p;
}

std::string errorOf(const std::string& spec, const fs::path& base = {}) {
  try {
    ForceHistory::parse(spec, base);
  } catch (const ForceHistoryError& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(ForceHistory, StepWithAndWithoutStartTime) {
  const ForceHistory f = ForceHistory::parse("step:10");
  EXPECT_EQ(f(-1e-9), 0.0);
  EXPECT_EQ(f(0.0), 10.0);
  EXPECT_EQ(f(123.0), 10.0);
  const ForceHistory g = ForceHistory::parse("step:1@0.2");
  EXPECT_EQ(g(0.1999), 0.0);
  EXPECT_EQ(g(0.2), 1.0);
  EXPECT_EQ(ForceHistory::parse("step:-2.5e+1")(1.0), -25.0);
}

TEST(ForceHistory, TrianglePulseIsSymmetricWithPeakAtMidDuration) {
  const ForceHistory f = ForceHistory::parse("triangle:10:1.0");
  EXPECT_EQ(f(-0.1), 0.0);
  EXPECT_EQ(f(0.0), 0.0);
  EXPECT_NEAR(f(0.25), 5.0, 1e-14);
  EXPECT_NEAR(f(0.5), 10.0, 1e-14);
  EXPECT_NEAR(f(0.75), 5.0, 1e-14);
  EXPECT_NEAR(f(1.0), 0.0, 1e-14);
  EXPECT_EQ(f(1.5), 0.0);
  // Impulse = peak * duration / 2, by the trapezoid rule (exact for piecewise linear).
  double impulse = 0;
  const int n = 1000;
  for (int i = 0; i < n; ++i) impulse += 0.5 * (f(i * 2.0 / n) + f((i + 1) * 2.0 / n)) * 2.0 / n;
  EXPECT_NEAR(impulse, 5.0, 1e-12);
}

TEST(ForceHistory, HalfSine) {
  const ForceHistory f = ForceHistory::parse("half-sine:5:0.5@1");
  EXPECT_EQ(f(0.99), 0.0);
  EXPECT_NEAR(f(1.25), 5.0, 1e-14);
  EXPECT_NEAR(f(1.1), 5.0 * std::sin(std::numbers::pi * 0.1 / 0.5), 1e-14);
  EXPECT_EQ(f(1.6), 0.0);
}

TEST(ForceHistory, SumsAndDescription) {
  const ForceHistory f = ForceHistory::parse(" step:10 + triangle:-5:0.2@1 +half-sine:1:2 ");
  ASSERT_EQ(f.terms().size(), 3u);
  EXPECT_NEAR(f(1.1), 10.0 - 5.0 + std::sin(std::numbers::pi * 1.1 / 2.0), 1e-13);
  EXPECT_EQ(f.describe(), "step:10 + triangle:-5:0.2@1 + half-sine:1:2");
  // Round trip through the description, and operator+.
  const ForceHistory g = ForceHistory::parse(f.describe());
  const ForceHistory h = ForceHistory::parse("step:10") + ForceHistory::parse("triangle:-5:0.2@1") +
                         ForceHistory::parse("half-sine:1:2");
  for (double t : {-1.0, 0.0, 0.3, 1.05, 1.1, 1.2, 1.9, 5.0}) {
    EXPECT_EQ(f(t), g(t)) << t;
    EXPECT_EQ(f(t), h(t)) << t;
  }
  EXPECT_EQ(ForceHistory()(1.0), 0.0);
}

TEST(ForceHistory, CsvTableInterpolatesAndHoldsEnds) {
  const fs::path p = writeFile("ok.csv", "# thrust\ntime,force\n0,0\n1, 10\n3,-10\n\n");
  const ForceHistory f = ForceHistory::parse("csv:" + p.string());
  EXPECT_EQ(f(-1.0), 0.0);
  EXPECT_NEAR(f(0.5), 5.0, 1e-14);
  EXPECT_NEAR(f(2.0), 0.0, 1e-14);
  EXPECT_NEAR(f(2.5), -5.0, 1e-14);
  EXPECT_EQ(f(10.0), -10.0);
  // Start offset and relative path against the base directory.
  const ForceHistory g =
      ForceHistory::parse("csv:" + p.filename().string() + "@2", p.parent_path());
  EXPECT_NEAR(g(2.5), 5.0, 1e-14);
  EXPECT_EQ(g(1.0), 0.0);
  fs::remove(p);
}

TEST(ForceHistory, CsvErrorsNameFileAndLine) {
  const fs::path bad = writeFile("bad.csv", "t,f\n0,0\n0.5,abc\n");
  EXPECT_NE(errorOf("csv:" + bad.string()).find(bad.string() + ":3:"), std::string::npos)
      << errorOf("csv:" + bad.string());
  const fs::path back = writeFile("back.csv", "0,0\n1,1\n1,2\n");
  const std::string e = errorOf("csv:" + back.string());
  EXPECT_NE(e.find(back.string() + ":3:"), std::string::npos) << e;
  EXPECT_NE(e.find("does not increase"), std::string::npos) << e;
  const fs::path three = writeFile("three.csv", "0,0,1\n");
  EXPECT_NE(errorOf("csv:" + three.string()).find(":1:"), std::string::npos);
  const fs::path empty = writeFile("empty.csv", "# nothing\n");
  EXPECT_NE(errorOf("csv:" + empty.string()).find("no data rows"), std::string::npos);
  EXPECT_NE(errorOf("csv:/nonexistent/x.csv").find("cannot open"), std::string::npos);
  for (const fs::path& p : {bad, back, three, empty}) fs::remove(p);
}

TEST(ForceHistory, BadSpecsAreTypedErrors) {
  EXPECT_NE(errorOf(""), "");
  EXPECT_NE(errorOf("step").find("expected KIND:ARGS"), std::string::npos);
  EXPECT_NE(errorOf("ramp:1").find("unknown kind 'ramp'"), std::string::npos);
  EXPECT_NE(errorOf("step:abc").find("'abc' is not a finite number"), std::string::npos);
  EXPECT_NE(errorOf("step:1:2").find("step:F"), std::string::npos);
  EXPECT_NE(errorOf("triangle:1").find("triangle:PEAK:DURATION"), std::string::npos);
  EXPECT_NE(errorOf("triangle:1:0").find("duration must be positive"), std::string::npos);
  EXPECT_NE(errorOf("half-sine:1:-1").find("duration must be positive"), std::string::npos);
  EXPECT_NE(errorOf("step:1@x").find("start time"), std::string::npos);
  EXPECT_NE(errorOf("step:nan").find("not a finite number"), std::string::npos);
  EXPECT_NE(errorOf("step:1 + oops").find("not a finite number"), std::string::npos); // no term
}

TEST(ForceHistory, EvaluationDoesNotAllocate) {
  const fs::path p = writeFile("alloc.csv", "0,0\n1,1\n2,0\n");
  const ForceHistory f =
      ForceHistory::parse("step:1 + triangle:2:1 + half-sine:3:1 + csv:" + p.string());
  const long before = flexdyn::test::allocationCount();
  double sum = 0;
  for (int i = 0; i < 10000; ++i) sum += f(i * 1e-3);
  EXPECT_EQ(flexdyn::test::allocationCount(), before);
  EXPECT_TRUE(std::isfinite(sum));
  fs::remove(p);
}

TEST(ForceHistory, JumpsAreTheStartsOfTheSteps) {
  // The times an integrator must take as step ends (solve/NewmarkIntegrator.hpp): every step's
  // start, once, sorted; pulses, tables and zero steps are continuous.
  const auto h = flexdyn::solve::ForceHistory::parse(
      "step:1@2 + triangle:3:1 + step:0@5 + half-sine:1:1@4 + step:-2@0.5 + step:4@2");
  EXPECT_EQ(h.jumps(), (std::vector<double>{0.5, 2.0}));
  EXPECT_TRUE(flexdyn::solve::ForceHistory().jumps().empty());
}
