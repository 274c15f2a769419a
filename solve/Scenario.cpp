#include "solve/Scenario.hpp"

#include "solve/ComponentCache.hpp"
#include "solve/detail/ControlSections.hpp"
#include "solve/detail/SolverSections.hpp"
#include "solve/detail/TomlTable.hpp"
#include "synth/ModalDatabase.hpp"
#include "synth/ModalInvariants.hpp"
#include "synth/Participation.hpp"
#include "synth/StationBoundary.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>

namespace flexdyn::solve {

using detail::TableReader;

namespace {

std::string describe(const SourcePosition& p, const std::string& key, const std::string& m) {
  std::string s = p.file;
  if (p.line > 0) s += ":" + std::to_string(p.line) + ":" + std::to_string(p.column);
  s += ": ";
  if (!key.empty()) s += key + ": ";
  return s + m;
}

std::string unitsText(const synth::Units& u) {
  return "length=" + u.length + " mass=" + u.mass + " time=" + u.time + " force=" + u.force;
}

// ---------------------------------------------------------------------------------------------
// Reading (syntax, types, values)

synth::Units readUnits(TableReader& t) {
  synth::Units u;
  u.length = t.string("length");
  u.mass = t.string("mass");
  u.time = t.string("time");
  u.force = t.string("force");
  t.finish();
  return u;
}

/// modes = "selected" | "all" | [1-based mode numbers].
ModeChoice readModes(TableReader& t) {
  const toml::node* n = t.find("modes");
  if (!n) t.fail("modes", "missing: \"selected\", \"all\" or a list of mode numbers");
  ModeChoice m;
  m.at = t.at("modes");
  if (const auto* s = n->as_string()) {
    if (s->get() == "selected")
      m.kind = ModeChoice::Kind::Selected;
    else if (s->get() == "all")
      m.kind = ModeChoice::Kind::All;
    else
      t.fail("modes", "'" + s->get() + "': expected \"selected\", \"all\" or a list of numbers");
    return m;
  }
  const auto* a = n->as_array();
  if (!a) t.fail("modes", "expected \"selected\", \"all\" or a list of mode numbers");
  m.kind = ModeChoice::Kind::List;
  std::set<std::int64_t> seen;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const std::string key = t.key("modes") + "[" + std::to_string(i + 1) + "]";
    const std::int64_t k = detail::asInteger(*a->get(i), key, t.file());
    if (k < 1)
      throw ScenarioError(detail::positionOf(a->get(i)->source(), t.file()), key,
                          "mode numbers start at 1");
    if (!seen.insert(k).second)
      throw ScenarioError(detail::positionOf(a->get(i)->source(), t.file()), key,
                          "mode " + std::to_string(k) + " is listed twice");
    m.numbers.push_back(k);
  }
  return m;
}

std::filesystem::path resolved(TableReader& t, std::string_view key,
                               const std::filesystem::path& scenarioFile) {
  const std::string text = t.string(key);
  if (text.empty()) t.fail(key, "empty path");
  const std::filesystem::path p(text);
  return p.is_absolute() ? p : scenarioFile.parent_path() / p;
}

std::optional<int> optionalInt(TableReader& t, std::string_view key) {
  const auto v = t.optionalInteger(key);
  if (v && (*v < 1 || *v > std::numeric_limits<int>::max())) t.fail(key, "must be >= 1");
  return v ? std::optional<int>(static_cast<int>(*v)) : std::nullopt;
}

/// select = { target = 0.9, directions = ["y"] }, or one of threshold, fmax, modes, nmodes,
/// each with an optional interface grid.
DeckSelection readSelection(TableReader& t) {
  DeckSelection d;
  d.at = t.at();
  const char* given = nullptr;
  for (const char* k : {"target", "threshold", "fmax", "modes", "nmodes"})
    if (t.has(k)) {
      if (given)
        t.fail(k, std::string("give one of target, threshold, fmax, modes, nmodes (") + given +
                      " is given)");
      given = k;
    }
  if (!given)
    throw ScenarioError(d.at, t.path(), "give one of target, threshold, fmax, modes, nmodes");
  const std::string k = given;
  synth::SelectionRequest& r = d.request;
  r.criterion = *synth::criterionFromString(k == "target" ? "mpf" : k == "modes" ? "list" : k);
  if (k == "modes") {
    const ModeChoice m = readModes(t);
    if (m.kind != ModeChoice::Kind::List) t.fail("modes", "expected a list of mode numbers");
    for (std::int64_t n : m.numbers) r.modes.push_back(n - 1);
  } else if (k == "nmodes") {
    r.nmodes = *optionalInt(t, "nmodes");
  } else {
    r.target = t.number(k);
    if (!(r.target > 0) || (k != "fmax" && r.target > 1))
      t.fail(k, k == "fmax" ? "must be a frequency > 0 [Hz]" : "must be in (0, 1]");
  }
  if (const toml::node* n = t.find("directions")) {
    if (k != "target" && k != "threshold")
      t.fail("directions", "directions go with target or threshold");
    const auto* a = n->as_array();
    if (!a) t.fail("directions", "expected a list such as [\"y\", \"rz\"]");
    std::string list;
    for (std::size_t i = 0; i < a->size(); ++i)
      list += (i ? "," : "") +
              detail::asString(*a->get(i), t.key("directions") + "[" + std::to_string(i + 1) + "]",
                               t.file());
    try {
      d.directions = synth::parseDirections(list);
    } catch (const std::exception& e) {
      t.fail("directions", e.what());
    }
  }
  d.interfaceGrid = t.optionalInteger("interface");
  t.finish();
  return d;
}

/// deck = "..." with `flexdyn modes`' options and a selection rule: the component is built into
/// the scenario's cache database, "<scenario stem>.cache.h5" beside it, named after `name`.
ComponentRef readDeckRef(TableReader& t, const std::filesystem::path& scenarioFile,
                         const std::string& name) {
  for (const char* k : {"database", "component"})
    if (t.has(k)) t.fail(k, "give deck, or database and component, not both");
  ComponentRef r;
  r.section = t.path();
  DeckSource d;
  d.deck = resolved(t, "deck", scenarioFile);
  d.deckAt = t.at("deck");
  int requests = 0;
  for (const char* k : {"nmodes", "fmax", "band"}) requests += t.has(k);
  if (requests > 1)
    t.fail(t.has("band") ? "band" : "fmax", "give at most one of nmodes, fmax, band");
  d.nmodes = optionalInt(t, "nmodes");
  d.fmax = t.optionalNumber("fmax");
  if (d.fmax && !(*d.fmax > 0 && std::isfinite(*d.fmax)))
    t.fail("fmax", "must be a frequency > 0 [Hz]");
  if (t.has("band")) {
    const std::vector<double> b = detail::numbers(t, "band");
    if (b.size() != 2 || !(b[0] >= 0) || !(b[1] > b[0]) || !std::isfinite(b[1]))
      t.fail("band", "expected [f1, f2] with 0 <= f1 < f2 [Hz]");
    d.band = std::pair{b[0], b[1]};
  }
  d.spc = optionalInt(t, "spc");
  d.mpc = optionalInt(t, "mpc");
  d.interfaceGrid = optionalInt(t, "interface");
  if (auto n = t.optionalString("normalize")) {
    int grid = 0, comp = 0;
    char tail = 0;
    if (*n != "mass" && *n != "max" &&
        !(std::sscanf(n->c_str(), "grid:%d,%d%c", &grid, &comp, &tail) == 2 && comp >= 1 &&
          comp <= 6))
      t.fail("normalize", "'" + *n + "': expected \"mass\", \"max\" or \"grid:G,C\" (C = 1..6)");
    d.normalize = *n;
  }
  if (const toml::node* n = t.find("damping"); n && n->is_number())
    d.damping = detail::asNumber(*n, t.key("damping"), t.file()); // checked with the solver keys
  if (auto sel = t.optionalTable("select")) d.select = readSelection(*sel);
  const bool valid =
      !name.empty() && name[0] != '.' && std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ||
               c == '+';
      });
  if (!valid)
    t.fail("name", "'" + name + "' names the cache component: letters, digits, _ - . + only");
  r.database = scenarioFile.parent_path() / (scenarioFile.stem().string() + ".cache.h5");
  r.component = name;
  r.databaseAt = r.componentAt = d.deckAt;
  if (t.has("modes")) {
    r.modes = readModes(t);
  } else {
    r.modes.kind = d.select ? ModeChoice::Kind::Selected : ModeChoice::Kind::All;
    r.modes.at = d.deckAt;
  }
  r.deck = std::move(d);
  return r;
}

ComponentRef readComponentRef(TableReader& t, const std::filesystem::path& scenarioFile,
                              const std::string& name) {
  if (t.has("deck")) return readDeckRef(t, scenarioFile, name);
  for (const char* k : {"nmodes", "fmax", "band", "spc", "mpc", "interface", "normalize", "select"})
    if (t.has(k)) t.fail(k, "goes with deck (a component built from a deck), not database");
  ComponentRef r;
  r.section = t.path();
  r.database = resolved(t, "database", scenarioFile);
  r.databaseAt = t.at("database");
  r.component = t.string("component");
  r.componentAt = t.at("component");
  r.modes = readModes(t);
  return r;
}

void checkInertia(TableReader& t, const Eigen::Matrix3d& I) {
  const double scale = 1.0 + I.norm();
  if ((I - I.transpose()).norm() > 1e-9 * scale)
    t.fail("inertia", "the inertia tensor must be symmetric");
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
  if (es.eigenvalues().minCoeff() < -1e-12 * scale)
    t.fail("inertia", "the inertia tensor must be positive semi-definite (principal moments " +
                          std::to_string(es.eigenvalues()[0]) + ", " +
                          std::to_string(es.eigenvalues()[1]) + ", " +
                          std::to_string(es.eigenvalues()[2]) + ")");
  const Eigen::Vector3d p = es.eigenvalues();
  if (p[0] + p[1] < p[2] - 1e-9 * scale)
    t.fail("inertia", "the principal moments break the triangle inequality (I1 + I2 >= I3)");
}

StationSpec readStation(TableReader& t, const std::filesystem::path& file) {
  StationSpec s;
  s.at = t.at();
  if (auto name = t.optionalString("name")) {
    if (name->empty()) t.fail("name", "empty name");
    s.name = *name;
  }
  const bool flexible = t.has("database") || t.has("component") || t.has("deck");
  const bool rigid = t.has("mass") || t.has("cg") || t.has("inertia");
  if (flexible && rigid)
    t.fail(t.has("mass") ? "mass" : (t.has("cg") ? "cg" : "inertia"),
           "a station is either flexible (database, component, modes) or rigid (mass, cg, "
           "inertia), not both");
  if (flexible) {
    s.flexible = readComponentRef(t, file, s.name);
  } else {
    if (!t.has("mass"))
      throw ScenarioError(
          s.at, t.path(),
          "give database, component and modes, or deck (flexible station), or mass, cg "
          "and inertia (rigid station; mass = 0 for a massless one)");
    if (t.has("modes")) t.fail("modes", "a rigid station has no modes");
    synth::RigidProperties p;
    p.mass = t.number("mass");
    if (p.mass < 0) t.fail("mass", "must be >= 0");
    p.cg = t.optionalVector3("cg").value_or(Eigen::Vector3d::Zero());
    p.inertia = t.optionalMatrix3("inertia").value_or(Eigen::Matrix3d::Zero());
    checkInertia(t, p.inertia);
    s.rigid = p;
  }

  static const std::map<std::string, synth::RigidDofMask> planes{
      {"xy", {true, true, false, false, false, true}},
      {"yz", {false, true, true, true, false, false}},
      {"zx", {true, false, true, false, true, false}}};
  if (auto planar = t.optionalString("planar")) {
    const auto it = planes.find(*planar);
    if (it == planes.end())
      t.fail("planar", "'" + *planar + "': expected \"xy\", \"yz\" or \"zx\"");
    s.planar = *planar;
    s.rigidDofs = it->second;
  }
  if (const toml::node* n = t.find("rigid_dofs")) {
    if (!s.planar.empty()) t.fail("rigid_dofs", "give planar or rigid_dofs, not both");
    const auto* a = n->as_array();
    if (!a)
      t.fail("rigid_dofs", "expected a list of \"tx\", \"ty\", \"tz\", \"rx\", \"ry\", \"rz\"");
    s.rigidDofs = {false, false, false, false, false, false};
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string key = t.key("rigid_dofs") + "[" + std::to_string(i + 1) + "]";
      const std::string name = detail::asString(*a->get(i), key, t.file());
      int axis = -1;
      for (int k = 0; k < 6; ++k)
        if (name == synth::rigidDofName(k)) axis = k;
      const SourcePosition at = detail::positionOf(a->get(i)->source(), t.file());
      if (axis < 0)
        throw ScenarioError(at, key, "'" + name + "': expected tx, ty, tz, rx, ry or rz");
      if (s.rigidDofs[static_cast<std::size_t>(axis)])
        throw ScenarioError(at, key, "'" + name + "' is listed twice");
      s.rigidDofs[static_cast<std::size_t>(axis)] = true;
    }
  }
  detail::readStationSolverKeys(t, s);
  t.finish();
  return s;
}

/// orientation = { axis = [x, y, z], angle_deg = a } | { matrix = [[...], [...], [...]] }.
Eigen::Matrix3d readOrientation(TableReader& o) {
  const bool axisAngle = o.has("axis") || o.has("angle_deg");
  if (axisAngle && o.has("matrix"))
    o.fail("matrix", "give axis and angle_deg, or matrix, not both");
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();
  if (axisAngle) {
    const auto axis = o.optionalVector3("axis");
    if (!axis) o.fail("axis", "missing (angle_deg needs an axis)");
    if (!(axis->norm() > 1e-12)) o.fail("axis", "zero-length axis");
    const double deg = o.number("angle_deg");
    C = Eigen::AngleAxisd(deg * 3.14159265358979323846 / 180.0, axis->normalized())
            .toRotationMatrix();
  } else if (auto m = o.optionalMatrix3("matrix")) {
    const double orth = (m->transpose() * *m - Eigen::Matrix3d::Identity()).norm();
    if (orth > 1e-6)
      o.fail("matrix", "not orthonormal (|C^T C - I| = " + std::to_string(orth) + ")");
    if (m->determinant() < 0) o.fail("matrix", "a reflection (det = -1), not a rotation");
    C = *m;
  } else {
    o.fail("axis", "missing: give axis and angle_deg, or matrix");
  }
  o.finish();
  return C;
}

AppendageSpec readAppendage(TableReader& t, const std::filesystem::path& file) {
  AppendageSpec a;
  a.at = t.at();
  a.name = t.string("name");
  if (a.name.empty()) t.fail("name", "empty name");
  a.ref = readComponentRef(t, file, a.name);
  const bool grid = t.has("attach_grid"), point = t.has("attach_point");
  if (grid && point) t.fail("attach_point", "give attach_grid or attach_point, not both");
  if (!grid && !point)
    throw ScenarioError(a.at, t.path(),
                        "attach_grid (a station grid) or attach_point (station axes) is required");
  a.attachAt = t.at(grid ? "attach_grid" : "attach_point");
  a.attachGrid = t.optionalInteger("attach_grid");
  if (point) a.attachPoint = *t.optionalVector3("attach_point");
  if (auto o = t.optionalTable("orientation")) a.orientation = readOrientation(*o);
  a.hingeAxesAt = t.at("hinge_axes");
  if (const toml::node* n = t.find("hinge_axes")) {
    const auto* arr = n->as_array();
    if (!arr) t.fail("hinge_axes", "expected a list of up to 3 axes ([[x, y, z], ...])");
    if (arr->size() > 3) t.fail("hinge_axes", "at most 3 hinge axes");
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const std::string key = t.key("hinge_axes") + "[" + std::to_string(i + 1) + "]";
      const Eigen::Vector3d v = detail::asVector3(*arr->get(i), key, t.file());
      const SourcePosition at = detail::positionOf(arr->get(i)->source(), t.file());
      if (!(v.norm() > 1e-12)) throw ScenarioError(at, key, "zero-length hinge axis");
      const Eigen::Vector3d u = v.normalized();
      for (std::size_t k = 0; k < a.hingeAxes.size(); ++k)
        if (u.cross(a.hingeAxes[k]).norm() < 1e-9)
          throw ScenarioError(at, key,
                              "parallel to hinge axis " + std::to_string(k + 1) + " (no new axis)");
      a.hingeAxes.push_back(u);
    }
  }
  detail::readAppendageSolverKeys(t, a);
  t.finish();
  return a;
}

LoadSpec readLoad(TableReader& t, const std::vector<AppendageSpec>& appendages) {
  LoadSpec l;
  l.at = t.at();
  const bool grid = t.has("grid"), point = t.has("point");
  if (grid && point) t.fail("point", "give grid or point, not both");
  if (!grid && !point)
    throw ScenarioError(l.at, t.path(), "grid (station or appendage grid) or point is required");
  l.gridAt = t.at(grid ? "grid" : "point");
  l.grid = t.optionalInteger("grid");
  l.point = t.optionalVector3("point");
  if (auto name = t.optionalString("appendage")) {
    bool found = false;
    for (const AppendageSpec& a : appendages) found = found || a.name == *name;
    if (!found) t.fail("appendage", "no appendage named '" + *name + "'");
    if (!grid) t.fail("appendage", "a load on an appendage needs one of its grids (grid = ...)");
    l.appendage = *name;
  }
  const auto dir = t.optionalVector3("direction");
  if (!dir) t.fail("direction", "missing (a vector [x, y, z] in station axes)");
  if (!(dir->norm() > 1e-12)) t.fail("direction", "zero-length direction");
  l.direction = dir->normalized();
  l.magnitude = t.number("magnitude");
  t.finish();
  return l;
}

// ---------------------------------------------------------------------------------------------
// Building (databases, components, grids, modes)

struct Databases {
  std::map<std::string, std::unique_ptr<synth::ModalDatabase>> open;

  const synth::ModalDatabase& get(const ComponentRef& r, const Scenario& s) {
    const std::string key = r.database.lexically_normal().string();
    auto it = open.find(key);
    if (it == open.end()) {
      if (!std::filesystem::exists(r.database))
        throw ScenarioError(r.databaseAt, r.section + ".database",
                            "no such database: " + r.database.string());
      try {
        it = open.emplace(key, std::make_unique<synth::ModalDatabase>(
                                   synth::ModalDatabase::open(r.database)))
                 .first;
      } catch (const std::exception& e) {
        throw ScenarioError(r.databaseAt, r.section + ".database",
                            "cannot open database: " + std::string(e.what()));
      }
    }
    const synth::ModalDatabase& db = *it->second;
    if (db.units() != s.units)
      throw ScenarioError(r.databaseAt, r.section + ".database",
                          "units disagree: the database " + r.database.string() + " is in " +
                              unitsText(db.units()) + ", [units] (line " +
                              std::to_string(s.unitsAt.line) + ") says " + unitsText(s.units));
    return db;
  }
};

std::shared_ptr<const synth::ComponentModes> readComponent(Databases& dbs, const ComponentRef& r,
                                                           const Scenario& s) {
  const synth::ModalDatabase& db = dbs.get(r, s);
  if (!db.hasComponent(r.component)) {
    std::string names;
    for (const std::string& n : db.listComponents()) names += (names.empty() ? "" : ", ") + n;
    throw ScenarioError(r.componentAt, r.section + ".component",
                        "no component '" + r.component + "' in " + r.database.string() +
                            " (it has: " + (names.empty() ? "none" : names) + ")");
  }
  try {
    return std::make_shared<const synth::ComponentModes>(db.readComponent(r.component));
  } catch (const std::exception& e) {
    throw ScenarioError(r.componentAt, r.section + ".component", e.what());
  }
}

/// 0-based modes of a component for a mode choice; rigid-body modes are never elastic
/// coordinates (a free-free station's "all" and "selected" leave them out).
std::vector<std::int64_t> resolveModes(const ComponentRef& r, const synth::ComponentModes& c) {
  const auto n = static_cast<std::int64_t>(c.shapes.cols());
  auto isRigid = [&](std::int64_t m) { return !synth::isElasticMode(c, m); };
  const std::string key = r.section + ".modes";
  std::vector<std::int64_t> out;
  switch (r.modes.kind) {
  case ModeChoice::Kind::All:
    out = synth::elasticModes(c);
    break;
  case ModeChoice::Kind::Selected:
    if (!c.selection)
      throw ScenarioError(r.modes.at, key,
                          "component " + r.component +
                              " has no stored selection (run flexdyn select, or give \"all\" or "
                              "a list)");
    for (std::int64_t m : c.selection->modes)
      if (m >= 0 && m < n && !isRigid(m)) out.push_back(m);
    break;
  case ModeChoice::Kind::List:
    for (std::int64_t k : r.modes.numbers) {
      if (k > n)
        throw ScenarioError(r.modes.at, key,
                            "mode " + std::to_string(k) + " is not among the " + std::to_string(n) +
                                " modes of component " + r.component);
      if (isRigid(k - 1))
        throw ScenarioError(r.modes.at, key,
                            "mode " + std::to_string(k) + " of component " + r.component +
                                " is a rigid-body mode (the rigid coordinates carry it)");
      out.push_back(k - 1);
    }
    break;
  }
  return out;
}

bool hasGrid(const synth::ComponentModes& c, std::int64_t grid) {
  for (std::int64_t id : c.nodes.id)
    if (id == grid) return true;
  return false;
}

} // namespace

ScenarioError::ScenarioError(const SourcePosition& where, std::string key, std::string message)
    : std::runtime_error(describe(where, key, message)), where_(where), key_(std::move(key)),
      message_(std::move(message)) {}

Scenario parseScenario(std::string_view text, const std::filesystem::path& file) {
  const std::string name = file.string();
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(detail::positionOf(e.source(), name), "", std::string(e.description()));
  }
  Scenario s;
  s.file = file;
  s.text = std::string(text);
  TableReader top(root, "", name);

  auto units = top.optionalTable("units");
  if (!units)
    throw ScenarioError({name, 1, 1}, "units",
                        "missing: a [units] table with length, mass, time and force");
  s.unitsAt = units->at();
  s.units = readUnits(*units);

  auto station = top.optionalTable("station");
  if (!station) throw ScenarioError({name, 1, 1}, "station", "missing: a [station] table");
  s.station = readStation(*station, file);

  if (const toml::node* n = top.find("appendage")) {
    const auto* arr = n->as_array();
    if (!arr || !arr->is_array_of_tables())
      throw ScenarioError(detail::positionOf(n->source(), name), "appendage",
                          "expected [[appendage]] tables");
    std::map<std::string, int> lines;
    for (std::size_t i = 0; i < arr->size(); ++i) {
      TableReader t(*arr->get(i)->as_table(), "appendage[" + std::to_string(i + 1) + "]", name);
      AppendageSpec a = readAppendage(t, file);
      const auto [it, fresh] = lines.emplace(a.name, t.at("name").line);
      if (!fresh)
        t.fail("name", "duplicate appendage name '" + a.name + "' (first at line " +
                           std::to_string(it->second) + ")");
      if (a.ref.deck && s.station.flexible && s.station.flexible->deck && a.name == s.station.name)
        t.fail("name", "'" + a.name + "' is the station's name: both name a cache component");
      s.appendages.push_back(std::move(a));
    }
  }

  if (auto load = top.optionalTable("load")) s.load = readLoad(*load, s.appendages);
  detail::readSolverSections(top, s);
  detail::readControlSections(top, s);
  top.finish();
  return s;
}

Scenario readScenario(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError({file.string(), 0, 0}, "", "cannot read the scenario file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseScenario(ss.str(), file);
}

std::vector<std::shared_ptr<const synth::ComponentModes>>
readAppendageComponents(const Scenario& s, std::vector<CacheEntry>* cache) {
  std::vector<CacheEntry> entries = updateComponentCache(s);
  if (cache) *cache = std::move(entries);
  Databases dbs;
  std::vector<std::shared_ptr<const synth::ComponentModes>> out;
  for (const AppendageSpec& a : s.appendages) out.push_back(readComponent(dbs, a.ref, s));
  return out;
}

Structure buildStructure(const Scenario& s) {
  std::vector<CacheEntry> cache = updateComponentCache(s);
  Databases dbs;
  synth::StationModel station;
  station.name = s.station.name;
  station.rigidDofs = s.station.rigidDofs;
  if (s.station.flexible) {
    const ComponentRef& r = *s.station.flexible;
    station.component = readComponent(dbs, r, s);
    if (const auto problem = synth::stationBoundaryProblem(*station.component, station.rigidDofs))
      throw ScenarioError(r.componentAt, r.section + ".component", *problem);
    station.modes = resolveModes(r, *station.component);
  } else {
    station.rigid = *s.station.rigid;
  }
  const bool flexibleStation = static_cast<bool>(station.component);

  std::vector<synth::AppendageModel> appendages;
  for (std::size_t j = 0; j < s.appendages.size(); ++j) {
    const AppendageSpec& a = s.appendages[j];
    synth::AppendageModel m;
    m.name = a.name;
    m.component = readComponent(dbs, a.ref, s);
    if (m.component->boundary != synth::Boundary::Cantilever || !m.component->interfaceGrid)
      throw ScenarioError(a.ref.componentAt, a.ref.section + ".component",
                          "component " + a.ref.component + " has " +
                              std::string(synth::toString(m.component->boundary)) +
                              " modes; an appendage needs cantilever modes with an interface grid");
    m.modes = resolveModes(a.ref, *m.component);
    const std::string attachKey = a.ref.section + (a.attachGrid ? ".attach_grid" : ".attach_point");
    if (a.attachGrid) {
      if (!flexibleStation)
        throw ScenarioError(a.attachAt, attachKey,
                            "the station is rigid and has no grids: give attach_point");
      if (!hasGrid(*station.component, *a.attachGrid))
        throw ScenarioError(a.attachAt, attachKey,
                            "grid " + std::to_string(*a.attachGrid) +
                                " is not in station component " + station.component->name);
    } else if (flexibleStation && !station.modes.empty()) {
      throw ScenarioError(a.attachAt, attachKey,
                          "a flexible station's appendage must be attached at a grid "
                          "(attach_grid)");
    }
    m.attachGrid = a.attachGrid;
    m.attachPoint = a.attachPoint;
    m.orientation = a.orientation;
    appendages.push_back(std::move(m));
  }

  std::optional<synth::LinearAssembly> assembly;
  try {
    assembly.emplace(std::move(station), std::move(appendages));
    assembly->checkMass();
  } catch (const synth::AssemblyError& e) {
    throw ScenarioError(s.station.at, "station", e.what());
  }

  std::optional<Eigen::VectorXd> load;
  if (s.load) {
    const LoadSpec& l = *s.load;
    const std::string key = l.grid ? "load.grid" : "load.point";
    if (!l.appendage.empty()) {
      std::size_t j = 0;
      while (s.appendages[j].name != l.appendage) ++j;
      if (!hasGrid(*assembly->appendage(j).component, *l.grid))
        throw ScenarioError(l.gridAt, key,
                            "grid " + std::to_string(*l.grid) + " is not in appendage " +
                                l.appendage + " (component " + s.appendages[j].ref.component + ")");
      load = assembly->appendageLoad(j, *l.grid, l.force());
    } else {
      if (l.grid && !flexibleStation)
        throw ScenarioError(l.gridAt, key,
                            "the station is rigid and has no grids: give point (or appendage)");
      if (l.grid && !hasGrid(*assembly->station().component, *l.grid))
        throw ScenarioError(l.gridAt, key,
                            "grid " + std::to_string(*l.grid) + " is not in station component " +
                                assembly->station().component->name);
      if (!l.grid && assembly->stationModeCount() > 0)
        throw ScenarioError(l.gridAt, key, "a load on a flexible station must be at a grid");
      load = assembly->stationLoad(l.grid, l.point.value_or(Eigen::Vector3d::Zero()), l.force());
    }
  }
  return Structure{std::move(*assembly), std::move(load), std::move(cache)};
}

} // namespace flexdyn::solve
