// flexdyn inspect --verify through the program, on a database `flexdyn modes` wrote from two
// shipped decks (a free-free beam, mass-normalised, and a cantilever normalised at grid 41,
// component 2): every check passes on the good file; a flipped byte in the shapes and shapes
// that are not M-orthogonal each give a FAIL line naming the component and the dataset, and a
// non-zero exit. The expectations come from docs/schema.md "Validation".
#include "tests/synth/DatabaseSurgery.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace fs = std::filesystem;
using namespace flexdyn::test;

namespace {

/// The lines of `text` that contain every one of `words`.
std::vector<std::string> linesWith(const std::string& text, const std::vector<std::string>& words) {
  std::vector<std::string> found;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    bool all = true;
    for (const std::string& w : words) all = all && line.find(w) != std::string::npos;
    if (all) found.push_back(line);
  }
  return found;
}

class InspectVerify : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = emptyDirectory("flexdyn-inspect-verify", true);
    const std::string decks = std::string(FLEXDYN_SOURCE_DIR) + "/data/decks/";
    ASSERT_NO_FATAL_FAILURE(runFlexdynAll(
        {"modes " + decks + "fig14_free_beam.bdf --out db.h5 --component free --nmodes 8 -q",
         "modes " + decks +
             "table1_table3_cantilever.bdf --out db.h5 --component cantilever --nmodes 10 "
             "--interface 1 --normalize grid:41,2 -q"},
        dir_));
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(InspectVerify, EveryCheckPassesOnWhatModesWrote) {
  const RunResult r = runFlexdyn("inspect --verify db.h5", dir_);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_EQ(linesWith(r.out, {"FAIL"}), std::vector<std::string>{}) << r.out;
  for (const char* c : {"free", "cantilever"}) {
    EXPECT_EQ(linesWith(r.out, {"OK", c, "M-orthogonality", "1e-06"}).size(), 1u) << r.out;
    EXPECT_EQ(linesWith(r.out, {"OK", c, "mass symmetry", "1e-10"}).size(), 1u) << r.out;
    EXPECT_EQ(linesWith(r.out, {"OK", c, "checksums", "without a checksum"}).size(), 1u) << r.out;
    EXPECT_EQ(linesWith(r.out, {"OK", c, "generalized_mass", "1e-08"}).size(), 1u) << r.out;
    EXPECT_EQ(linesWith(r.out, {"OK", c, "rigid/", "1e-08"}).size(), 1u) << r.out;
  }
  EXPECT_EQ(linesWith(r.out, {"OK", "free", "normalization mass"}).size(), 1u) << r.out;
  EXPECT_EQ(linesWith(r.out, {"OK", "cantilever", "normalization grid:41,2"}).size(), 1u) << r.out;
  EXPECT_EQ(linesWith(r.out, {"0 of", "checks failed"}).size(), 1u) << r.out;

  const RunResult one = runFlexdyn("inspect --verify db.h5 --component free", dir_);
  EXPECT_EQ(one.status, 0) << one.err;
  EXPECT_TRUE(linesWith(one.out, {"cantilever"}).empty()) << one.out;
  EXPECT_NE(runFlexdyn("inspect --verify db.h5 --component boom", dir_).status, 0);
}

TEST_F(InspectVerify, FlippedByteInTheShapesFailsAndIsNamed) {
  ASSERT_NO_FATAL_FAILURE(flipRawByte(dir_ / "db.h5", "/components/free/modes/shapes", 200));
  const RunResult r = runFlexdyn("inspect --verify db.h5", dir_);
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_EQ(
      linesWith(r.out, {"FAIL", "free", "/components/free/modes/shapes: checksum mismatch"}).size(),
      1u)
      << r.out;
  EXPECT_TRUE(linesWith(r.out, {"FAIL", "cantilever"}).empty()) << r.out;
  // Without --verify the read fails the same way, as every command's would.
  const RunResult plain = runFlexdyn("inspect db.h5", dir_);
  EXPECT_EQ(plain.status, 1);
  EXPECT_NE(plain.err.find("modes/shapes: checksum mismatch: the file is corrupt"),
            std::string::npos)
      << plain.err;
}

TEST_F(InspectVerify, ShapesThatAreNotMOrthogonalFailOnlyVerify) {
  const fs::path db = dir_ / "db.h5";
  const std::string shapes = "/components/cantilever/modes/shapes";
  std::vector<double> v;
  std::vector<hsize_t> dims;
  ASSERT_NO_FATAL_FAILURE(readDataset(db, shapes, v, dims));
  for (hsize_t i = 0; i < dims[0]; ++i) v[i * dims[1] + 2] += 0.5 * v[i * dims[1] + 1];
  ASSERT_NO_FATAL_FAILURE(replaceDataset(db, shapes, dims, v));

  EXPECT_EQ(runFlexdyn("inspect db.h5", dir_).status, 0); // reads skip the product
  const RunResult r = runFlexdyn("inspect --verify db.h5", dir_);
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_EQ(linesWith(r.out, {"FAIL", "cantilever", "M-orthogonality", "(modes 1, 2)"}).size(), 1u)
      << r.out;
  EXPECT_TRUE(linesWith(r.out, {"FAIL", "free"}).empty()) << r.out;
}

TEST_F(InspectVerify, HelpDescribesVerify) {
  const RunResult r = runFlexdyn("inspect --help", dir_);
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--verify"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("M-orthogonality"), std::string::npos) << r.out;
}

} // namespace
