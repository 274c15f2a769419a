// Inputs the fuzz targets of tools/fuzz found (tools/fuzz/README.md "Figures"): each refused
// with a typed error that names what is wrong, or evaluated to its finite value.
#include "solve/ForceHistory.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <numbers>
#include <unistd.h>

namespace fs = std::filesystem;
using flexdyn::solve::ForceHistory;
using flexdyn::solve::ForceHistoryError;

// force_history: finite, increasing times whose span overflows made the interpolation weight
// inf/inf, a NaN force just below 1e308.
TEST(FuzzRegression, ForceTableWhoseTimeSpanOverflowsIsRefused) {
  const fs::path csv =
      fs::temp_directory_path() / ("flexdyn-fuzz-span-" + std::to_string(::getpid()) + ".csv");
  std::ofstream(csv) << "-1e308,0\n1e308,1\n1.5e308,0\n";
  try {
    ForceHistory::parse("csv:" + csv.string());
    ADD_FAILURE() << "no error";
  } catch (const ForceHistoryError& e) {
    EXPECT_NE(std::string(e.what()).find(csv.string() + ": table times -1e+308 to 1.5e+308 span "
                                                        "more than the largest number"),
              std::string::npos)
        << e.what();
  }
  fs::remove(csv);
}

// force_history: "csv:table.csv\0@3@0" read table.csv (the open stops at the NUL) under the name
// "table.csv\0@3", whose describe() read back with a start time of 3: a path with a NUL is refused.
TEST(FuzzRegression, CsvPathWithANulCharacterIsRefused) {
  const fs::path csv =
      fs::temp_directory_path() / ("flexdyn-fuzz-nul-" + std::to_string(::getpid()) + ".csv");
  std::ofstream(csv) << "1,1\n9,3\n";
  try {
    ForceHistory::parse("csv:" + csv.string() + std::string(1, '\0') + "@3@0");
    ADD_FAILURE() << "no error";
  } catch (const ForceHistoryError& e) {
    EXPECT_NE(std::string(e.what()).find("the path holds a NUL character"), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(ForceHistory::parse("csv:" + csv.string() + "@3"));
  fs::remove(csv);
}

// force_history: a pulse longer than half the largest number (triangle:-5:1e308) overflowed in
// 2 s / D near its end (2 s = inf, a force of +inf), a half-sine's pi s / D likewise (sin(inf),
// a NaN). Reference values: the closed forms P (1 - |2 s/D - 1|) and F sin(pi s/D).
TEST(FuzzRegression, PulseLongerThanHalfTheLargestNumberStaysFinite) {
  const ForceHistory triangle = ForceHistory::parse("triangle:-5:1e308");
  EXPECT_NEAR(triangle(0.99e308), -5.0 * 0.02, 1e-12);
  EXPECT_EQ(triangle(1e308), 0.0);
  EXPECT_NEAR(triangle(0.5e308), -5.0, 1e-12);
  const ForceHistory sine = ForceHistory::parse("half-sine:2:1.6e308");
  EXPECT_NEAR(sine(1.2e308), 2.0 * std::sin(0.75 * std::numbers::pi), 1e-12);
  EXPECT_NEAR(sine(1.6e308), 0.0, 1e-12);
  // The fuzz input itself (seeds/force_history/long_triangle): every term finite.
  const ForceHistory found = ForceHistory::parse("step:1e+3 + triangle:-5:1e308 + half-sine:2:.5");
  for (double t : {0.0, 0.25, 1e300, 0.5e308, 0.99e308, 1e308})
    EXPECT_TRUE(std::isfinite(found(t))) << t;
}
