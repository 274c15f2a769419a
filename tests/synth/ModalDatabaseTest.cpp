// Modal database: round trips, add/replace, atomic failure, typed errors, h5py interoperability,
// and the rigid-body properties of a mass matrix against closed forms.
#include "synth/ModalDatabase.hpp"
#include "fem/CrossProductMatrix.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <sys/resource.h>
#include <sys/wait.h>

namespace fs = std::filesystem;
using namespace flexdyn::synth;

namespace {

const Units kUnits{"ft", "slug", "s", "lbf"};

using flexdyn::fem::skew;

/// A consistent component: 6 DOFs per grid, a symmetric mass matrix with off-diagonal terms,
/// random shapes, and generalized masses and rigid properties computed from them.
ComponentModes makeComponent(const std::string& name, int nNodes, int nModes, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  ComponentModes c;
  c.name = name;
  c.boundary = Boundary::Cantilever;
  c.interfaceGrid = 100;
  c.spinRate = 0.25;
  c.units = kUnits;
  c.nodes.xyz.resize(nNodes, 3);
  for (int i = 0; i < nNodes; ++i) {
    c.nodes.id.push_back(100 + 10 * i);
    c.nodes.xyz.row(i) << 1.5 * i, 0.1 * i + u(rng), -0.2 * i;
    for (int k = 1; k <= 6; ++k) c.dofs.push_back({100 + 10 * i, k});
  }
  const int n = 6 * nNodes;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < nNodes; ++i) {
    const double m = 2 + u(rng), j = 0.5 + 0.1 * u(rng), cpl = 0.05 * u(rng);
    for (int k = 0; k < 3; ++k) t.emplace_back(6 * i + k, 6 * i + k, m);
    for (int k = 3; k < 6; ++k) t.emplace_back(6 * i + k, 6 * i + k, j);
    t.emplace_back(6 * i, 6 * i + 4, cpl); // T1-R2 coupling, symmetric
    t.emplace_back(6 * i + 4, 6 * i, cpl);
    if (i + 1 < nNodes) { // consistent-mass style coupling of neighbouring T2
      t.emplace_back(6 * i + 1, 6 * (i + 1) + 1, 0.1);
      t.emplace_back(6 * (i + 1) + 1, 6 * i + 1, 0.1);
    }
  }
  c.mass.resize(n, n);
  c.mass.setFromTriplets(t.begin(), t.end());
  c.shapes = Eigen::MatrixXd::NullaryExpr(n, nModes, [&] { return u(rng); });
  c.frequencyHz.resize(nModes);
  for (int k = 0; k < nModes; ++k) c.frequencyHz[k] = 0.5 * (k + 1) + 0.1 * u(rng);
  c.generalizedMass = (c.shapes.transpose() * (c.mass * c.shapes)).diagonal();
  c.damping = Eigen::VectorXd::Constant(nModes, 0.02);
  c.rigid = rigidBodyProperties(c.mass, c.dofs, c.nodes);
  c.sourceDeck = "data/decks/beam.bdf";
  c.normalization = "grid:100,3";
  c.rigidBodyModes = 0;
  c.sturmCount = nModes;
  Participation p;
  p.modalForce = Eigen::MatrixX3d::NullaryExpr(nModes, 3, [&] { return u(rng); });
  p.modalMoment = Eigen::MatrixX3d::NullaryExpr(nModes, 3, [&] { return u(rng); });
  p.effectiveMass = Eigen::Matrix<double, Eigen::Dynamic, 6>::NullaryExpr(
      nModes, 6, [&] { return std::abs(u(rng)); });
  p.mpf = p.effectiveMass / c.rigid.mass;
  c.participation = p;
  c.selection = Selection{{0, nModes - 1}, "mpf", 0.9, 0.93};
  ComplexModes x;
  x.spinRate = 0.25;
  x.spinAxis = Eigen::Vector3d(1, 2, 2) / 3;
  x.spinPoint << 0.5, -1, 2;
  x.stiffening = false;
  x.frequencyHz.resize(nModes);
  for (int k = 0; k < nModes; ++k) x.frequencyHz[k] = 0.4 * (k + 1) + 0.1 * u(rng);
  x.eigenvalues.resize(nModes, 2);
  x.eigenvalues.col(0) = Eigen::VectorXd::NullaryExpr(nModes, [&] { return 1e-12 * u(rng); });
  x.eigenvalues.col(1) = 2 * M_PI * x.frequencyHz;
  x.shapes = Eigen::MatrixXcd::NullaryExpr(n, nModes, [&] { return std::complex(u(rng), u(rng)); });
  x.leftShapes = x.shapes.conjugate();
  x.damping = Eigen::VectorXd::Constant(nModes, 0.01);
  x.signature.assign(static_cast<std::size_t>(nModes), 1);
  x.signature.back() = -1;
  x.sturmCount = nModes;
  x.sturmFrequencyHz = x.frequencyHz[nModes - 1] * 1.000001;
  c.complexModes = x;
  CampbellTable table;
  table.spinRates = Eigen::Vector3d(0, 0.1, 0.25);
  table.frequencyHz = Eigen::MatrixXd::NullaryExpr(3, nModes, [&] { return 1 + u(rng); });
  table.frequencyHz(2, nModes - 1) = std::nan(""); // a pair not computed at that rate
  c.campbell = table;
  c.provenance.creator = "flexdyn test";
  return c;
}

void expectSame(const ComponentModes& a, const ComponentModes& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.boundary, b.boundary);
  EXPECT_EQ(a.interfaceGrid, b.interfaceGrid);
  EXPECT_EQ(a.spinRate, b.spinRate);
  EXPECT_EQ(a.units, b.units);
  EXPECT_EQ(a.nodes.id, b.nodes.id);
  EXPECT_EQ(a.nodes.xyz, b.nodes.xyz);
  EXPECT_EQ(a.dofs, b.dofs);
  EXPECT_EQ(a.frequencyHz, b.frequencyHz);
  EXPECT_EQ(a.generalizedMass, b.generalizedMass);
  EXPECT_EQ(a.damping, b.damping);
  EXPECT_EQ(a.shapes, b.shapes);
  EXPECT_EQ(a.mass.rows(), b.mass.rows());
  EXPECT_EQ(a.mass.nonZeros(), b.mass.nonZeros());
  EXPECT_EQ(Eigen::MatrixXd(a.mass), Eigen::MatrixXd(b.mass));
  EXPECT_EQ(a.rigid.mass, b.rigid.mass);
  EXPECT_EQ(a.rigid.cg, b.rigid.cg);
  EXPECT_EQ(a.rigid.inertia, b.rigid.inertia);
  EXPECT_EQ(a.sourceDeck, b.sourceDeck);
  EXPECT_EQ(a.normalization, b.normalization);
  EXPECT_EQ(a.rigidBodyModes, b.rigidBodyModes);
  EXPECT_EQ(a.sturmCount, b.sturmCount);
  ASSERT_EQ(a.participation.has_value(), b.participation.has_value());
  if (a.participation) {
    EXPECT_EQ(a.participation->modalForce, b.participation->modalForce);
    EXPECT_EQ(a.participation->modalMoment, b.participation->modalMoment);
    EXPECT_EQ(a.participation->effectiveMass, b.participation->effectiveMass);
    EXPECT_EQ(a.participation->mpf, b.participation->mpf);
  }
  ASSERT_EQ(a.selection.has_value(), b.selection.has_value());
  if (a.selection) {
    EXPECT_EQ(a.selection->modes, b.selection->modes);
    EXPECT_EQ(a.selection->criterion, b.selection->criterion);
    EXPECT_EQ(a.selection->target, b.selection->target);
    EXPECT_EQ(a.selection->achieved, b.selection->achieved);
  }
  ASSERT_EQ(a.complexModes.has_value(), b.complexModes.has_value());
  if (a.complexModes) {
    const ComplexModes &x = *a.complexModes, &y = *b.complexModes;
    EXPECT_EQ(x.spinRate, y.spinRate);
    EXPECT_EQ(x.spinAxis, y.spinAxis);
    EXPECT_EQ(x.spinPoint, y.spinPoint);
    EXPECT_EQ(x.coriolis, y.coriolis);
    EXPECT_EQ(x.softening, y.softening);
    EXPECT_EQ(x.stiffening, y.stiffening);
    EXPECT_EQ(x.frequencyHz, y.frequencyHz);
    EXPECT_EQ(x.eigenvalues, y.eigenvalues);
    EXPECT_EQ(x.shapes, y.shapes);
    EXPECT_EQ(x.leftShapes, y.leftShapes);
    EXPECT_EQ(x.damping, y.damping);
    EXPECT_EQ(x.signature, y.signature);
    EXPECT_EQ(x.sturmCount, y.sturmCount);
    EXPECT_EQ(x.sturmFrequencyHz, y.sturmFrequencyHz);
  }
  ASSERT_EQ(a.campbell.has_value(), b.campbell.has_value());
  if (a.campbell) {
    EXPECT_EQ(a.campbell->spinRates, b.campbell->spinRates);
    ASSERT_EQ(a.campbell->frequencyHz.rows(), b.campbell->frequencyHz.rows());
    ASSERT_EQ(a.campbell->frequencyHz.cols(), b.campbell->frequencyHz.cols());
    for (Eigen::Index i = 0; i < a.campbell->frequencyHz.size(); ++i) // NaN == NaN here
      EXPECT_TRUE(
          a.campbell->frequencyHz(i) == b.campbell->frequencyHz(i) ||
          (std::isnan(a.campbell->frequencyHz(i)) && std::isnan(b.campbell->frequencyHz(i))));
  }
  EXPECT_EQ(a.provenance.creator, b.provenance.creator);
}

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

/// Raw HDF5 edit used to fake foreign or future files.
void setRootIntAttribute(const fs::path& file, const char* name, std::int64_t value) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t a = H5Aopen(f, name, H5P_DEFAULT);
  ASSERT_GE(a, 0);
  EXPECT_GE(H5Awrite(a, H5T_NATIVE_INT64, &value), 0);
  H5Aclose(a);
  H5Fclose(f);
}

class ModalDatabaseTest : public ::testing::Test {
protected:
  void SetUp() override {
    std::random_device rd;
    dir_ = fs::temp_directory_path() / ("flexdyn-db-test-" + std::to_string(rd()));
    fs::create_directories(dir_);
    file_ = dir_ / "modes.h5";
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_, file_;
};

TEST_F(ModalDatabaseTest, CreateWritesRootAttributesAndNoComponents) {
  ModalDatabase::create(file_, kUnits);
  const ModalDatabase db = ModalDatabase::open(file_);
  EXPECT_EQ(db.units(), kUnits);
  EXPECT_TRUE(db.listComponents().empty());
  EXPECT_THROW(ModalDatabase::create(file_, kUnits), DatabaseError); // no clobbering
  EXPECT_EQ(listing(dir_), std::set<std::string>{"modes.h5"});
}

TEST_F(ModalDatabaseTest, RoundTripKeepsEveryField) {
  ModalDatabase db = ModalDatabase::create(file_, kUnits);
  const ComponentModes c = makeComponent("array", 4, 5, 1);
  db.writeComponent(c);
  const ComponentModes back = ModalDatabase::open(file_).readComponent("array");
  expectSame(c, back);
  EXPECT_FALSE(back.provenance.createdUtc.empty());
  EXPECT_FALSE(back.provenance.hdf5Version.empty());
}

TEST_F(ModalDatabaseTest, RoundTripWithoutOptionalGroups) {
  ModalDatabase db = ModalDatabase::create(file_, kUnits);
  ComponentModes c = makeComponent("station", 3, 4, 2);
  c.boundary = Boundary::FreeFree;
  c.interfaceGrid.reset();
  c.participation.reset();
  c.selection.reset();
  c.sturmCount.reset();
  c.complexModes.reset();
  c.campbell.reset();
  c.rigidBodyModes = 2;
  c.frequencyHz.head(2).setZero();
  db.writeComponent(c);
  expectSame(c, db.readComponent("station"));
}

TEST_F(ModalDatabaseTest, AddingASecondComponentKeepsTheFirst) {
  ModalDatabase db = ModalDatabase::create(file_, kUnits);
  const ComponentModes a = makeComponent("array", 3, 4, 3);
  const ComponentModes b = makeComponent("boom", 5, 6, 4);
  db.writeComponent(a);
  db.writeComponent(b);
  EXPECT_EQ(db.listComponents(), (std::vector<std::string>{"array", "boom"}));
  expectSame(a, db.readComponent("array"));
  expectSame(b, db.readComponent("boom"));
  EXPECT_EQ(listing(dir_), std::set<std::string>{"modes.h5"});
}

TEST_F(ModalDatabaseTest, ReplacingAComponentKeepsOthersAndDoesNotGrowTheFile) {
  ModalDatabase db = ModalDatabase::create(file_, kUnits);
  const ComponentModes a = makeComponent("array", 3, 4, 5);
  const ComponentModes b = makeComponent("boom", 4, 4, 6);
  db.writeComponent(a);
  db.writeComponent(b);
  const auto size = fs::file_size(file_);
  const std::string createdA = db.readComponent("array").provenance.createdUtc;
  for (unsigned k = 0; k < 5; ++k) db.writeComponent(makeComponent("boom", 4, 4, 7 + k));
  const ComponentModes replaced = makeComponent("boom", 6, 3, 20);
  db.writeComponent(replaced);
  expectSame(replaced, db.readComponent("boom"));
  const ComponentModes keptA = db.readComponent("array");
  expectSame(a, keptA);
  EXPECT_EQ(keptA.provenance.createdUtc, createdA); // copied, not rewritten
  EXPECT_LT(fs::file_size(file_), size + size / 2);
}

TEST_F(ModalDatabaseTest, RewriteKeepsForeignRootObjectsAndAttributes) {
  ModalDatabase db = ModalDatabase::create(file_, kUnits);
  { // another tool adds a variable-length string attribute and a group of its own
    const hid_t f = H5Fopen(file_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    const hid_t s = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(f, "note", t, s, H5P_DEFAULT, H5P_DEFAULT);
    const char* note = "reviewed by loads team";
    ASSERT_GE(H5Awrite(a, t, &note), 0);
    const hid_t g = H5Gcreate2(f, "user", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(g, 0);
    H5Gclose(g);
    H5Aclose(a);
    H5Sclose(s);
    H5Tclose(t);
    H5Fclose(f);
  }
  db.writeComponent(makeComponent("array", 2, 2, 8));
  const hid_t f = H5Fopen(file_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_GT(H5Lexists(f, "user", H5P_DEFAULT), 0);
  const hid_t a = H5Aopen(f, "note", H5P_DEFAULT);
  ASSERT_GE(a, 0);
  const hid_t t = H5Aget_type(a);
  char* note = nullptr;
  ASSERT_GE(H5Aread(a, t, &note), 0);
  EXPECT_STREQ(note, "reviewed by loads team");
  H5free_memory(note);
  H5Tclose(t);
  H5Aclose(a);
  H5Fclose(f);
}

TEST_F(ModalDatabaseTest, InvalidComponentLeavesTheFileByteIdentical) {
  ModalDatabase db = ModalDatabase::create(file_, kUnits);
  db.writeComponent(makeComponent("array", 3, 4, 9));
  const std::string before = readBytes(file_);
  const auto names = listing(dir_);

  ComponentModes wrongRows = makeComponent("array", 3, 4, 10);
  wrongRows.shapes.conservativeResize(wrongRows.shapes.rows() - 1, Eigen::NoChange);
  EXPECT_THROW(db.writeComponent(wrongRows), ComponentError);
  ComponentModes nan = makeComponent("boom", 3, 4, 11);
  nan.shapes(2, 1) = std::nan("");
  EXPECT_THROW(db.writeComponent(nan), ComponentError);
  ComponentModes unsorted = makeComponent("boom", 3, 4, 12);
  std::swap(unsorted.frequencyHz[0], unsorted.frequencyHz[3]);
  EXPECT_THROW(db.writeComponent(unsorted), ComponentError);
  ComponentModes badSelection = makeComponent("boom", 3, 4, 13);
  badSelection.selection->modes = {1, 4};
  EXPECT_THROW(db.writeComponent(badSelection), ComponentError);
  ComponentModes badName = makeComponent("../boom", 3, 4, 14);
  EXPECT_THROW(db.writeComponent(badName), ComponentError);
  ComponentModes complexNan = makeComponent("boom", 3, 4, 15);
  complexNan.complexModes->shapes(1, 2).imag(std::nan(""));
  EXPECT_THROW(db.writeComponent(complexNan), ComponentError);
  ComponentModes badAxis = makeComponent("boom", 3, 4, 16);
  badAxis.complexModes->spinAxis *= 2;
  EXPECT_THROW(db.writeComponent(badAxis), ComponentError);
  ComponentModes badSignature = makeComponent("boom", 3, 4, 17);
  badSignature.complexModes->signature[0] = 0;
  EXPECT_THROW(db.writeComponent(badSignature), ComponentError);

  EXPECT_EQ(readBytes(file_), before);
  EXPECT_EQ(listing(dir_), names);
}

TEST_F(ModalDatabaseTest, IoFailureMidWriteLeavesTheFileByteIdenticalAndNoTemporary) {
  ModalDatabase db = ModalDatabase::create(file_, kUnits);
  db.writeComponent(makeComponent("array", 3, 4, 15));
  const std::string before = readBytes(file_);
  const auto names = listing(dir_);
  const ComponentModes big = makeComponent("boom", 200, 60, 16); // ~0.6 MB of shapes

  // A file-size limit makes write() fail with EFBIG once the temporary passes it: a disk full.
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  rlimit limit = old;
  limit.rlim_cur = static_cast<rlim_t>(before.size() + 64 * 1024);
  const auto previous = std::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &limit), 0);
  std::string what;
  try {
    db.writeComponent(big);
  } catch (const DatabaseError& e) {
    what = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, previous);

  EXPECT_FALSE(what.empty()) << "the write should have failed";
  EXPECT_NE(what.find(std::strerror(EFBIG)), std::string::npos) << what;
  EXPECT_EQ(readBytes(file_), before);
  EXPECT_EQ(listing(dir_), names);
  EXPECT_EQ(db.listComponents(), std::vector<std::string>{"array"});
}

TEST_F(ModalDatabaseTest, UnitsMustMatchTheFile) {
  ModalDatabase db = ModalDatabase::create(file_, kUnits);
  ComponentModes c = makeComponent("array", 2, 2, 17);
  c.units.length = "in";
  EXPECT_THROW(db.writeComponent(c), UnitsMismatchError);
  EXPECT_THROW(ModalDatabase::openOrCreate(file_, {"m", "kg", "s", "N"}), UnitsMismatchError);
  EXPECT_NO_THROW(ModalDatabase::openOrCreate(file_, kUnits));
  EXPECT_THROW(ModalDatabase::create(dir_ / "other.h5", {"m", "", "s", "N"}), UnitsMismatchError);
  EXPECT_TRUE(db.listComponents().empty());
}

TEST_F(ModalDatabaseTest, NonDatabaseFilesAreRejectedWithClearMessages) {
  const fs::path text = dir_ / "notes.txt";
  std::ofstream(text) << "not hdf5\n";
  try {
    ModalDatabase::open(text);
    FAIL() << "opened a text file";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("not an HDF5 file"), std::string::npos) << e.what();
  }

  const fs::path plain = dir_ / "plain.h5";
  H5Fclose(H5Fcreate(plain.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  try {
    ModalDatabase::open(plain);
    FAIL() << "opened an HDF5 file without the format attribute";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("not a flexdyn modal database"), std::string::npos);
  }

  ModalDatabase::create(file_, kUnits);
  setRootIntAttribute(file_, "schema_version", 2);
  try {
    ModalDatabase::open(file_);
    FAIL() << "opened a newer schema";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("schema_version 2 is newer"), std::string::npos);
  }
  EXPECT_THROW(ModalDatabase::open(dir_ / "missing.h5"), DatabaseError);
}

TEST_F(ModalDatabaseTest, Hdf5ErrorsCarryTheStackAndPrintNothing) {
  ModalDatabase::create(file_, kUnits).writeComponent(makeComponent("array", 3, 3, 18));
  fs::resize_file(file_, fs::file_size(file_) / 2); // truncated: the signature is still there
  testing::internal::CaptureStderr();
  try {
    ModalDatabase::open(file_).readComponent("array");
    FAIL() << "read a truncated file";
  } catch (const DatabaseError& e) {
    EXPECT_EQ(e.file(), file_.string());
    EXPECT_FALSE(e.hdf5Stack().empty()) << e.what();
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST_F(ModalDatabaseTest, MissingComponentIsAComponentError) {
  ModalDatabase db = ModalDatabase::create(file_, kUnits);
  db.writeComponent(makeComponent("array", 2, 2, 19));
  try {
    db.readComponent("boom");
    FAIL();
  } catch (const ComponentError& e) {
    EXPECT_EQ(e.object(), "/components/boom");
    EXPECT_NE(std::string(e.what()).find("has: array"), std::string::npos) << e.what();
  }
  EXPECT_THROW(db.readComponent("a/b"), ComponentError);
}

/// Runs tests/synth/h5py_reader.py with the first python3 that has h5py; "" if none has.
std::string findPythonWithH5py() {
  for (const char* py : {"python3", "/usr/bin/python3"}) {
    const std::string probe = std::string(py) + " -c 'import h5py, numpy' >/dev/null 2>&1";
    const int rc = std::system(probe.c_str());
    if (rc != -1 && WIFEXITED(rc) && WEXITSTATUS(rc) == 0) return py;
  }
  return "";
}

std::map<std::string, std::vector<std::string>> runReader(const std::string& py,
                                                          const fs::path& file, int& status) {
  const std::string cmd =
      py + " '" FLEXDYN_SOURCE_DIR "/tests/synth/h5py_reader.py' '" + file.string() + "' 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string outText;
  char buf[4096];
  while (pipe && fgets(buf, sizeof buf, pipe)) outText += buf;
  status = pipe ? pclose(pipe) : -1;
  std::map<std::string, std::vector<std::string>> lines;
  std::istringstream in(outText);
  for (std::string line; std::getline(in, line);) {
    const auto colon = line.find(": ");
    if (colon == std::string::npos) {
      lines["_unparsed"].push_back(line);
      continue;
    }
    std::istringstream words(line.substr(colon + 2));
    auto& v = lines[line.substr(0, colon)];
    for (std::string w; words >> w;) v.push_back(w);
  }
  return lines;
}

template <class Derived> std::vector<double> rowMajor(const Eigen::DenseBase<Derived>& m) {
  std::vector<double> v;
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) v.push_back(m(i, j));
  return v;
}

std::vector<double> toDoubles(const std::vector<std::string>& words) {
  std::vector<double> v;
  for (const std::string& w : words) v.push_back(std::stod(w));
  return v;
}

TEST_F(ModalDatabaseTest, H5pyReadsTheFileFromTheSchemaAlone) {
  const std::string py = findPythonWithH5py();
  if (py.empty()) GTEST_SKIP() << "no python3 with h5py and numpy";
  ModalDatabase db = ModalDatabase::create(file_, kUnits);
  const ComponentModes a = makeComponent("array", 3, 4, 21);
  db.writeComponent(a);
  db.writeComponent(makeComponent("boom", 2, 3, 22));

  int status = 0;
  auto out = runReader(py, file_, status);
  ASSERT_EQ(status, 0) << testing::PrintToString(out["_unparsed"]);
  using S = std::vector<std::string>;
  EXPECT_EQ(out["format"], S{"flexdyn-modal-db"});
  EXPECT_EQ(out["schema_version"], S{"1"});
  EXPECT_EQ(out["units"], (S{"ft", "slug", "s", "lbf"}));
  EXPECT_EQ(out["components"], (S{"array", "boom"}));
  EXPECT_EQ(out["array.boundary"], S{"cantilever"});
  EXPECT_EQ(out["array.interface_grid"], S{"100"});
  EXPECT_EQ(out["array.normalization"], S{"grid:100,3"});
  EXPECT_EQ(out["array.source_deck"], S{a.sourceDeck});
  EXPECT_EQ(toDoubles(out["array.spin_rate"]), std::vector<double>{a.spinRate});
  EXPECT_EQ(out["array.shapes_dims"], (S{"18", "4"}));
  EXPECT_EQ(toDoubles(out["array.shapes"]), rowMajor(a.shapes));
  EXPECT_EQ(toDoubles(out["array.nodes_xyz"]), rowMajor(a.nodes.xyz));
  EXPECT_EQ(out["array.nodes_id"], (S{"100", "110", "120"}));
  ASSERT_EQ(out["array.dofs"].size(), 36u);
  EXPECT_EQ(out["array.dofs"][0], "100");
  EXPECT_EQ(out["array.dofs"][1], "1");
  EXPECT_EQ(out["array.dofs"][35], "6");
  EXPECT_EQ(toDoubles(out["array.frequency_hz"]), rowMajor(a.frequencyHz));
  EXPECT_EQ(toDoubles(out["array.damping"]), rowMajor(a.damping));
  EXPECT_EQ(toDoubles(out["array.mass_dense"]), rowMajor(Eigen::MatrixXd(a.mass)));
  EXPECT_NE(out["array.scipy_csc"], S{"different"});
  const auto gm = toDoubles(out["array.generalized_mass_recomputed"]);
  ASSERT_EQ(gm.size(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(gm[k], a.generalizedMass[k], 1e-12 * gm[k]);
  EXPECT_EQ(toDoubles(out["array.rigid_mass"]), std::vector<double>{a.rigid.mass});
  EXPECT_EQ(toDoubles(out["array.rigid_cg"]), rowMajor(a.rigid.cg));
  EXPECT_EQ(toDoubles(out["array.rigid_inertia"]), rowMajor(a.rigid.inertia));
  EXPECT_EQ(toDoubles(out["array.modal_force"]), rowMajor(a.participation->modalForce));
  EXPECT_EQ(toDoubles(out["array.mpf"]), rowMajor(a.participation->mpf));
  EXPECT_EQ(out["array.selection"], (S{"0", "3"}));
  EXPECT_EQ(out["array.criterion"], S{"mpf"});
  EXPECT_EQ(toDoubles(out["array.achieved"]), std::vector<double>{0.93});
  EXPECT_EQ(out["array.units.nodes/xyz"], S{"ft"});
  EXPECT_EQ(out["array.units.modes/frequency_hz"], S{"Hz"});
  EXPECT_EQ(out["array.units.modes/generalized_mass"], S{"slug*shape^2"});
  EXPECT_EQ(out["array.units.rigid/inertia"], S{"slug*ft^2"});
  const ComplexModes& x = *a.complexModes;
  EXPECT_EQ(toDoubles(out["array.complex_spin"]),
            (std::vector<double>{x.spinRate, x.spinAxis.x(), x.spinAxis.y(), x.spinAxis.z()}));
  EXPECT_EQ(out["array.complex_effects"], (S{"1", "1", "0"}));
  EXPECT_EQ(toDoubles(out["array.complex_frequency_hz"]), rowMajor(x.frequencyHz));
  EXPECT_EQ(toDoubles(out["array.complex_shapes_imag"]), rowMajor(x.shapes.imag()));
  EXPECT_EQ(out["array.complex_signature"], (S{"1", "1", "1", "-1"}));
  EXPECT_EQ(out["array.campbell_dims"], (S{"3", "4"}));
}

// --- rigid-body properties -------------------------------------------------------------

Eigen::SparseMatrix<double> sparse(const Eigen::MatrixXd& m) {
  return m.sparseView();
}

TEST(RigidBodyProperties, TwoPointMassesGiveTheReducedMassInertia) {
  // m1 at the origin, m2 at (L, h, 0): CG on the segment, I about the CG from the reduced mass
  // mu = m1 m2 / (m1 + m2): Ixx = mu h^2, Iyy = mu L^2, Izz = mu (L^2 + h^2), Ixy = -mu L h.
  const double m1 = 3, m2 = 5, L = 2, h = 0.5, mu = m1 * m2 / (m1 + m2);
  Nodes nodes;
  nodes.id = {1, 2};
  nodes.xyz.resize(2, 3);
  nodes.xyz << 0, 0, 0, L, h, 0;
  std::vector<Dof> dofs;
  for (int g : {1, 2})
    for (int k = 1; k <= 3; ++k) dofs.push_back({g, k});
  Eigen::VectorXd d(6);
  d << m1, m1, m1, m2, m2, m2;
  const RigidProperties p = rigidBodyProperties(sparse(d.asDiagonal()), dofs, nodes);
  EXPECT_DOUBLE_EQ(p.mass, m1 + m2);
  EXPECT_TRUE(p.cg.isApprox(Eigen::Vector3d(L, h, 0) * m2 / (m1 + m2), 1e-14));
  Eigen::Matrix3d I;
  I << mu * h * h, -mu * L * h, 0, -mu * L * h, mu * L * L, 0, 0, 0, mu * (L * L + h * h);
  EXPECT_LT((p.inertia - I).norm(), 1e-13);
}

TEST(RigidBodyProperties, Conm2BlockWithOffsetRecoversItsProperties) {
  // A CONM2 at grid p with offset X: u_cg = u_g + theta x X = u_g - S(X) theta, so the grid's
  // 6x6 mass is T^T diag(m I, I_c) T with T = [I, -S(X); 0, I].
  const double m = 7;
  const Eigen::Vector3d p(2, -1, 0.5), X(0.3, 0.4, -0.2);
  Eigen::Matrix3d Ic;
  Ic << 2, -0.1, 0.05, -0.1, 3, 0.2, 0.05, 0.2, 4;
  Eigen::Matrix<double, 6, 6> T = Eigen::Matrix<double, 6, 6>::Identity();
  T.block<3, 3>(0, 3) = -skew(X);
  Eigen::Matrix<double, 6, 6> Mc = Eigen::Matrix<double, 6, 6>::Zero();
  Mc.topLeftCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  Mc.bottomRightCorner<3, 3>() = Ic;
  const Eigen::MatrixXd Mg = T.transpose() * Mc * T;

  Nodes nodes;
  nodes.id = {42};
  nodes.xyz = p.transpose();
  std::vector<Dof> dofs;
  for (int k = 1; k <= 6; ++k) dofs.push_back({42, k});
  const RigidProperties r = rigidBodyProperties(sparse(Mg), dofs, nodes);
  EXPECT_DOUBLE_EQ(r.mass, m);
  EXPECT_LT((r.cg - (p + X)).norm(), 1e-14);
  EXPECT_LT((r.inertia - Ic).norm(), 1e-13);
}

TEST(RigidBodyProperties, RejectsUnknownGridsAndSizeMismatch) {
  Nodes nodes;
  nodes.id = {1};
  nodes.xyz = Eigen::RowVector3d(0, 0, 0);
  const Eigen::SparseMatrix<double> M = sparse(Eigen::MatrixXd::Identity(3, 3));
  EXPECT_THROW(rigidBodyProperties(M, {{1, 1}, {1, 2}, {2, 3}}, nodes), std::invalid_argument);
  EXPECT_THROW(rigidBodyProperties(M, {{1, 1}, {1, 2}}, nodes), std::invalid_argument);
}

} // namespace
