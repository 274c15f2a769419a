// A valid modal database broken in many ways, as files get broken: a flipped byte in the raw
// data, truncation, hand edits with the HDF5 API (what h5py does), a foreign or non-HDF5 file.
// Each must be refused with a typed exception that names the file, the dataset (full HDF5 path)
// and the problem; the costly checks (M-orthogonality) must fail in verifyDatabase while a
// plain read passes. The reference of every expectation is docs/schema.md's layout and rules.
#include "DatabaseSurgery.hpp"
#include "synth/DatabaseVerifier.hpp"
#include "synth/ModalDatabase.hpp"
#include "tests/tools/RunFlexdyn.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

namespace fs = std::filesystem;
using namespace flexdyn::synth;
using namespace flexdyn::test;

namespace {

const std::string kArm = "/components/arm";

/// Four grids (10..40, six DOFs each) and scalar point 99; a symmetric mass matrix with
/// couplings; six shapes made M-orthonormal by construction (Phi = L^-T Q, M = L L^T, Q with
/// orthonormal columns, so Phi^T M Phi = I to round-off).
ComponentModes makeArm() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  ComponentModes c;
  c.name = "arm";
  c.boundary = Boundary::Cantilever;
  c.interfaceGrid = 10;
  c.units = {"m", "kg", "s", "N"};
  c.nodes.xyz.resize(4, 3);
  for (int i = 0; i < 4; ++i) {
    c.nodes.id.push_back(10 * (i + 1));
    c.nodes.xyz.row(i) << 0.5 * i, 0.1 * u(rng), 0;
    for (int k = 1; k <= 6; ++k) c.dofs.push_back({10 * (i + 1), k});
  }
  c.dofs.push_back({99, 0});
  const int n = 25;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 3; ++k) m(6 * i + k, 6 * i + k) = 3 + u(rng);
    for (int k = 3; k < 6; ++k) m(6 * i + k, 6 * i + k) = 0.4 + 0.1 * u(rng);
    m(6 * i + 1, 6 * i + 5) = m(6 * i + 5, 6 * i + 1) = 0.05;
  }
  m(24, 24) = 0.7;
  c.mass = m.sparseView();
  const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(
                                Eigen::MatrixXd::NullaryExpr(n, 6, [&] { return u(rng); }))
                                .householderQ() *
                            Eigen::MatrixXd::Identity(n, 6);
  c.shapes = Eigen::LLT<Eigen::MatrixXd>(m).matrixU().solve(q);
  c.frequencyHz = Eigen::VectorXd::LinSpaced(6, 1.5, 9.0);
  c.generalizedMass = (c.shapes.transpose() * (c.mass * c.shapes)).diagonal();
  c.damping = Eigen::VectorXd::Constant(6, 0.01);
  c.rigid = rigidBodyProperties(c.mass, c.dofs, c.nodes);
  c.normalization = "mass";
  c.provenance.creator = "DatabaseCorruptionTest";
  return c;
}

class DatabaseCorruption : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = flexdyn::test::emptyDirectory("flexdyn-corrupt", true);
    good_ = dir_ / "good.h5";
    ModalDatabase::create(good_, {"m", "kg", "s", "N"}).writeComponent(makeArm());
    broken_ = dir_ / "broken.h5";
    fs::copy_file(good_, broken_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  ComponentModes read() const { return ModalDatabase::open(broken_).readComponent("arm"); }

  /// Reading the broken file throws E naming the file, `object` and a message containing
  /// `text`, and HDF5 printed nothing.
  template <class E = FormatError>
  void expectRefused(const std::string& object, const std::string& text) const {
    testing::internal::CaptureStderr();
    try {
      read();
      testing::internal::GetCapturedStderr();
      FAIL() << "the broken file was read";
    } catch (const E& e) {
      EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
      EXPECT_EQ(e.file(), broken_.string()) << e.what();
      EXPECT_EQ(e.object(), object) << e.what();
      EXPECT_NE(e.message().find(text), std::string::npos) << e.what();
    }
  }

  /// The failed checks of verifyDatabase on the broken file.
  std::vector<VerifyCheck> failedChecks() const {
    std::vector<VerifyCheck> failed;
    for (const VerifyCheck& c : verifyDatabase(broken_))
      if (!c.ok) failed.push_back(c);
    return failed;
  }

  fs::path dir_, good_, broken_;
};

TEST_F(DatabaseCorruption, TheGoodFileReadsAndPassesEveryCheck) {
  const ComponentModes c = ModalDatabase::open(good_).readComponent("arm");
  EXPECT_EQ(c.shapes, makeArm().shapes);
  const std::vector<VerifyCheck> checks = verifyDatabase(good_);
  ASSERT_GE(checks.size(), 8u);
  for (const VerifyCheck& k : checks) EXPECT_TRUE(k.ok) << k.check << ": " << k.measured;
}

TEST_F(DatabaseCorruption, FlippedByteInTheShapesIsAChecksumMismatch) {
  ASSERT_NO_FATAL_FAILURE(flipRawByte(broken_, kArm + "/modes/shapes", 100));
  expectRefused(kArm + "/modes/shapes", "checksum mismatch: the file is corrupt");
}

TEST_F(DatabaseCorruption, FlippedByteInTheMassMatrixIsAChecksumMismatch) {
  ASSERT_NO_FATAL_FAILURE(flipRawByte(broken_, kArm + "/mass/data", 3));
  expectRefused(kArm + "/mass/data", "checksum mismatch: the file is corrupt");
  const std::vector<VerifyCheck> failed = failedChecks();
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_NE(failed[0].measured.find("mass/data: checksum mismatch"), std::string::npos);
}

TEST_F(DatabaseCorruption, TruncatedFileIsNamedTruncated) {
  fs::resize_file(broken_, fs::file_size(broken_) * 2 / 3);
  expectRefused("/", "the file is truncated");
}

TEST_F(DatabaseCorruption, EmptyFileIsNamedEmpty) {
  fs::resize_file(broken_, 0);
  expectRefused("", "the file is empty");
}

TEST_F(DatabaseCorruption, MissingDatasetIsNamed) {
  ASSERT_NO_FATAL_FAILURE(deleteLink(broken_, kArm + "/modes/damping"));
  expectRefused(kArm + "/modes/damping", "is missing");
}

TEST_F(DatabaseCorruption, TransposedShapesAreAWrongShape) {
  const Eigen::MatrixXd phi = makeArm().shapes; // column-major: its memory is Phi^T row-major
  ASSERT_NO_FATAL_FAILURE(replaceDataset(broken_, kArm + "/modes/shapes", {6, 25},
                                         std::vector<double>(phi.data(), phi.data() + 150)));
  expectRefused(kArm + "/modes/shapes", "has shape [6, 25], expected [25, 6] [n_dof, n_modes]");
}

TEST_F(DatabaseCorruption, ShortGeneralizedMassIsAWrongShape) {
  ASSERT_NO_FATAL_FAILURE(
      replaceDataset(broken_, kArm + "/modes/generalized_mass", {5}, std::vector<double>(5, 1.0)));
  expectRefused(kArm + "/modes/generalized_mass", "has shape [5], expected [6] [n_modes]");
}

TEST_F(DatabaseCorruption, FloatDofsAreAWrongDtype) {
  std::vector<double> dofs;
  for (const Dof& d : makeArm().dofs)
    dofs.insert(dofs.end(), {double(d.grid), double(d.component)});
  ASSERT_NO_FATAL_FAILURE(replaceDataset(broken_, kArm + "/dofs", {25, 2}, dofs));
  expectRefused(kArm + "/dofs", "has dtype float64, expected int64");
}

TEST_F(DatabaseCorruption, StringShapesAreAWrongDtype) {
  const H5Id type{H5Tcopy(H5T_C_S1), H5Tclose};
  ASSERT_GE(H5Tset_size(type, 8), 0);
  const std::vector<char> text(150 * 8, 'x');
  ASSERT_NO_FATAL_FAILURE(
      replaceDataset(broken_, kArm + "/modes/shapes", type, {25, 6}, type, text.data()));
  expectRefused(kArm + "/modes/shapes", "has dtype string, expected float64");
}

TEST_F(DatabaseCorruption, Uint64DofsAreRefusedAsLossy) {
  std::vector<std::uint64_t> dofs;
  for (const Dof& d : makeArm().dofs)
    dofs.insert(dofs.end(), {std::uint64_t(d.grid), std::uint64_t(d.component)});
  ASSERT_NO_FATAL_FAILURE(replaceDataset(broken_, kArm + "/dofs", H5T_STD_U64LE, {25, 2},
                                         H5T_NATIVE_UINT64, dofs.data()));
  expectRefused(kArm + "/dofs", "has dtype uint64, expected int64 (unsigned 64-bit values");
}

TEST_F(DatabaseCorruption, Float32FrequenciesAreReadWithoutLoss) {
  // Documented choice: a narrower float converts to float64 exactly, so it is read.
  const std::vector<float> f{1.5f, 3.0f, 4.5f, 6.0f, 7.5f, 9.0f};
  ASSERT_NO_FATAL_FAILURE(replaceDataset(broken_, kArm + "/modes/frequency_hz", H5T_IEEE_F32BE, {6},
                                         H5T_NATIVE_FLOAT, f.data()));
  const ComponentModes c = read();
  for (int i = 0; i < 6; ++i) EXPECT_EQ(c.frequencyHz[i], double(f[static_cast<size_t>(i)]));
}

TEST_F(DatabaseCorruption, NanInTheFrequenciesNamesTheEntry) {
  const Eigen::VectorXd good = makeArm().frequencyHz;
  std::vector<double> f(good.data(), good.data() + 6);
  f[3] = std::nan("");
  ASSERT_NO_FATAL_FAILURE(replaceDataset(broken_, kArm + "/modes/frequency_hz", {6}, f));
  expectRefused(kArm + "/modes/frequency_hz", "entry [3] is nan; values must be finite");
}

TEST_F(DatabaseCorruption, InfinityInTheShapesNamesTheEntry) {
  Eigen::MatrixXd phi = makeArm().shapes;
  phi(7, 2) = -INFINITY;
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rm = phi;
  ASSERT_NO_FATAL_FAILURE(replaceDataset(broken_, kArm + "/modes/shapes", {25, 6},
                                         std::vector<double>(rm.data(), rm.data() + 150)));
  expectRefused(kArm + "/modes/shapes", "entry [7, 2] is -inf");
}

TEST_F(DatabaseCorruption, AsymmetricMassMatrixIsRefused) {
  // The writer stores CSC column by column, ascending rows: M(1, 5) is the value of column 5
  // whose row index is 1. Raise it so M(1, 5) != M(5, 1).
  std::vector<double> data;
  std::vector<std::int64_t> indices, indptr;
  std::vector<hsize_t> dims, idims, pdims;
  ASSERT_NO_FATAL_FAILURE(readDataset(broken_, kArm + "/mass/data", data, dims));
  ASSERT_NO_FATAL_FAILURE(readDataset(broken_, kArm + "/mass/indices", indices, idims));
  ASSERT_NO_FATAL_FAILURE(readDataset(broken_, kArm + "/mass/indptr", indptr, pdims));
  bool changed = false;
  for (auto k = indptr[5]; k < indptr[6]; ++k)
    if (indices[static_cast<size_t>(k)] == 1) {
      data[static_cast<size_t>(k)] *= 1.01;
      changed = true;
    }
  ASSERT_TRUE(changed);
  ASSERT_NO_FATAL_FAILURE(replaceDataset(broken_, kArm + "/mass/data", dims, data));
  expectRefused(kArm + "/mass/data", "the mass matrix is not symmetric: M[");
}

TEST_F(DatabaseCorruption, RowIndexOutsideTheMassMatrixIsNamed) {
  std::vector<std::int64_t> indices;
  std::vector<hsize_t> dims;
  ASSERT_NO_FATAL_FAILURE(readDataset(broken_, kArm + "/mass/indices", indices, dims));
  indices[4] = 25;
  ASSERT_NO_FATAL_FAILURE(replaceDataset(broken_, kArm + "/mass/indices", dims, indices));
  expectRefused(kArm + "/mass/indices", "entry [4] (column 3) has row index 25 outside 0..24");
}

TEST_F(DatabaseCorruption, NonOrthogonalShapesFailVerifyButNotARead) {
  // Mode 1 gets 0.2 of mode 0 (generalized masses recomputed, so only orthogonality breaks).
  ComponentModes c = makeArm();
  c.shapes.col(1) += 0.2 * c.shapes.col(0);
  c.shapes.col(1) /= std::sqrt(c.shapes.col(1).dot(c.mass * c.shapes.col(1)));
  c.generalizedMass = (c.shapes.transpose() * (c.mass * c.shapes)).diagonal();
  fs::remove(broken_);
  ModalDatabase::create(broken_, c.units).writeComponent(c);
  EXPECT_NO_THROW(read()); // a product per read is too costly: verify-only
  const std::vector<VerifyCheck> failed = failedChecks();
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_EQ(failed[0].component, "arm");
  EXPECT_NE(failed[0].check.find("M-orthogonality"), std::string::npos) << failed[0].check;
  // |phi_0^T M phi_1| / sqrt(g_0 g_1) = 0.2 / sqrt(1.04) for an M-orthonormal pair.
  EXPECT_NE(failed[0].measured.find("0.196 (modes 0, 1)"), std::string::npos) << failed[0].measured;
}

TEST_F(DatabaseCorruption, WrongGeneralizedMassesFailVerify) {
  std::vector<double> gm(6, 1.0);
  gm[4] = 1.5;
  ASSERT_NO_FATAL_FAILURE(replaceDataset(broken_, kArm + "/modes/generalized_mass", {6}, gm));
  EXPECT_NO_THROW(read());
  const std::vector<VerifyCheck> failed = failedChecks();
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_NE(failed[0].check.find("generalized_mass"), std::string::npos);
  EXPECT_NE(failed[0].measured.find("(mode 4)"), std::string::npos) << failed[0].measured;
}

TEST_F(DatabaseCorruption, DofOfAMissingNodeIsNamed) {
  std::vector<std::int64_t> dofs;
  for (const Dof& d : makeArm().dofs) dofs.insert(dofs.end(), {d.grid, d.component});
  dofs[2 * 7] = 25; // row 7 was (20, 2)
  ASSERT_NO_FATAL_FAILURE(replaceDataset(broken_, kArm + "/dofs", {25, 2}, dofs));
  expectRefused(kArm + "/dofs", "row 7: dof (25, 2): grid is not among the nodes");
}

TEST_F(DatabaseCorruption, DuplicateDofIsNamed) {
  std::vector<std::int64_t> dofs;
  for (const Dof& d : makeArm().dofs) dofs.insert(dofs.end(), {d.grid, d.component});
  dofs[2 * 8 + 1] = 2; // row 8 was (20, 3): now a second (20, 2)
  ASSERT_NO_FATAL_FAILURE(replaceDataset(broken_, kArm + "/dofs", {25, 2}, dofs));
  expectRefused(kArm + "/dofs", "row 8: dof (20, 2) is listed twice");
}

TEST_F(DatabaseCorruption, ComponentOutOfRangeIsNamed) {
  std::vector<std::int64_t> dofs;
  for (const Dof& d : makeArm().dofs) dofs.insert(dofs.end(), {d.grid, d.component});
  dofs[2 * 3 + 1] = (std::int64_t{1} << 32) + 4; // would pass as 4 if narrowed to int
  ASSERT_NO_FATAL_FAILURE(replaceDataset(broken_, kArm + "/dofs", {25, 2}, dofs));
  expectRefused(kArm + "/dofs", "row 3: component 4294967300 is not 0..6");
}

TEST_F(DatabaseCorruption, ScalarPointThatIsAGridIsNamed) {
  std::vector<std::int64_t> dofs;
  for (const Dof& d : makeArm().dofs) dofs.insert(dofs.end(), {d.grid, d.component});
  dofs[2 * 24] = 40; // the scalar point (99, 0) becomes (40, 0)
  ASSERT_NO_FATAL_FAILURE(replaceDataset(broken_, kArm + "/dofs", {25, 2}, dofs));
  expectRefused(kArm + "/dofs", "row 24: dof (40, 0): scalar point id is also a node");
}

TEST_F(DatabaseCorruption, DatasetWithoutStoredDataIsNamed) {
  // What h5py's create_dataset(shape=...) without data leaves: a shape and no bytes.
  ASSERT_NO_FATAL_FAILURE(replaceDataset(broken_, kArm + "/modes/shapes", H5T_IEEE_F64LE, {25, 6},
                                         H5T_NATIVE_DOUBLE, nullptr));
  expectRefused(kArm + "/modes/shapes", "has 150 elements but no stored data");
}

TEST_F(DatabaseCorruption, WrongFormatIsNotADatabase) {
  ASSERT_NO_FATAL_FAILURE(setRootAttribute(broken_, "format", std::string("flexdyn-results")));
  expectRefused("/", "format is 'flexdyn-results', expected 'flexdyn-modal-db'");
}

TEST_F(DatabaseCorruption, NewerSchemaVersionIsRefused) {
  ASSERT_NO_FATAL_FAILURE(setRootAttribute(broken_, "schema_version", std::int64_t{2}));
  expectRefused("/", "schema_version 2 is newer than this flexdyn reads (1)");
}

TEST_F(DatabaseCorruption, SchemaVersionZeroIsRefused) {
  ASSERT_NO_FATAL_FAILURE(setRootAttribute(broken_, "schema_version", std::int64_t{0}));
  expectRefused("/", "invalid schema_version 0");
}

TEST_F(DatabaseCorruption, SchemaVersionAsTextIsRefused) {
  ASSERT_NO_FATAL_FAILURE(setRootAttribute(broken_, "schema_version", std::string("1")));
  expectRefused("/ @schema_version", "attribute is not an integer");
}

TEST_F(DatabaseCorruption, ForeignHdf5FileIsNotADatabase) {
  fs::remove(broken_);
  {
    const H5Id f{H5Fcreate(broken_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose};
    ASSERT_GE(f.id, 0);
    const H5Id g{H5Gcreate2(f, "data", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose};
    ASSERT_GE(g.id, 0);
  }
  expectRefused("/", "not a flexdyn modal database (no root attribute 'format')");
}

TEST_F(DatabaseCorruption, NonHdf5FileIsNotAnHdf5File) {
  std::ofstream(broken_, std::ios::trunc) << "GRID,1,,0.,0.,0.\n";
  expectRefused("", "not an HDF5 file");
}

TEST_F(DatabaseCorruption, FilesWithoutChecksumsStillRead) {
  // Files written before Fletcher32 hold contiguous datasets: rewrite the big ones so.
  for (const std::string ds : {"/modes/shapes", "/mass/data", "/modes/frequency_hz"}) {
    std::vector<double> v;
    std::vector<hsize_t> dims;
    ASSERT_NO_FATAL_FAILURE(readDataset(broken_, kArm + ds, v, dims));
    ASSERT_NO_FATAL_FAILURE(replaceDataset(broken_, kArm + ds, dims, v));
  }
  EXPECT_EQ(read().shapes, makeArm().shapes);
  for (const VerifyCheck& k : verifyDatabase(broken_)) {
    EXPECT_TRUE(k.ok) << k.check << ": " << k.measured;
    if (k.check.starts_with("checksums")) {
      // the three rewritten and the scalar rigid/mass (never chunked)
      EXPECT_NE(k.measured.find(", 4 without"), std::string::npos) << k.measured;
    }
  }
}

} // namespace
