#include "solve/ComponentCache.hpp"

#include "solve/ContentHash.hpp"
#include "solve/OutputLock.hpp"

#include "fem/DeckError.hpp"
#include "fem/DeckReader.hpp"
#include "fem/StaticPrestress.hpp"
#include "synth/ComponentModeBuilder.hpp"
#include "synth/GeometricStiffnessInvariants.hpp"
#include "synth/ModalDatabase.hpp"
#include "synth/ModeSelection.hpp"
#include "synth/Participation.hpp"

#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <type_traits>

namespace flexdyn::solve {

namespace {

std::string exact(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

template <class T> std::string valueText(const std::optional<T>& v) {
  if (!v) return "-";
  if constexpr (std::is_floating_point_v<T>)
    return exact(*v);
  else
    return std::to_string(*v);
}

std::string deckKey(const ComponentRef& r) {
  return r.section + ".deck";
}

synth::ModeExtractionOptions extractionOptions(const ComponentRef& r) {
  const DeckSource& d = *r.deck;
  synth::ModeExtractionOptions o;
  o.component = r.component;
  o.nmodes = d.nmodes;
  o.fmax = d.fmax;
  o.band = d.band;
  o.spcSet = d.spc;
  o.mpcSet = d.mpc;
  o.interfaceGrid = d.interfaceGrid;
  o.normalization = d.normalize;
  o.damping = d.damping;
  return o;
}

/// `flexdyn select`'s participation and selection of a deck's select rule.
void select(synth::ComponentModes& c, const DeckSelection& rule, const ComponentRef& r) {
  const std::string key = r.section + ".select";
  std::int64_t grid = 0;
  if (rule.interfaceGrid)
    grid = *rule.interfaceGrid;
  else if (c.boundary == synth::Boundary::Cantilever && c.interfaceGrid)
    grid = *c.interfaceGrid;
  else
    throw ScenarioError(rule.at, key,
                        "component " + c.name + " is " + std::string(synth::toString(c.boundary)) +
                            ": give the participation's interface grid (interface = G)");
  try {
    const synth::InterfaceParticipation p = synth::interfaceParticipation(c, grid);
    const synth::Criterion k = rule.request.criterion;
    const bool byShare = k == synth::Criterion::Target || k == synth::Criterion::Threshold;
    c.selection = synth::selectModes(
        byShare ? synth::mpfRanking(p, rule.directions) : synth::frequencyRanking(p), rule.request);
    c.participation = p.toSchema();
  } catch (const synth::ParticipationError& e) {
    throw ScenarioError(rule.at, key, e.what());
  }
}

/// The modes of `flexdyn modes DECK --component NAME` with the entry's options (the deck's
/// PRESTAT, the geometric stiffness invariants of a cantilever), then the selection.
synth::ComponentModes build(const ComponentRef& r, const Scenario& s, const std::string& key) {
  const DeckSource& d = *r.deck;
  synth::ComponentModes c;
  try {
    const fem::Model model = fem::readDeck(d.deck.string());
    const synth::ModeExtractionOptions o = extractionOptions(r);
    fem::StructuralMatrices g = fem::assemble(model);
    fem::ConstrainedSystem a = synth::constrainForModes(model, g, o);
    fem::addStaticPrestress(model, std::nullopt, g, a);
    c = synth::extractComponentModes(model, g, a, o);
    if (c.boundary == synth::Boundary::Cantilever)
      c.geometricStiffness = synth::geometricStiffnessInvariants(model, g, a, c);
  } catch (const fem::DeckError& e) {
    throw ScenarioError(d.deckAt, deckKey(r), e.what());
  } catch (const synth::ModeExtractionError& e) {
    throw ScenarioError(d.deckAt, deckKey(r), d.deck.string() + ": " + e.what());
  }
  if (c.units != s.units)
    throw ScenarioError(d.deckAt, deckKey(r),
                        "units disagree: the deck " + d.deck.string() +
                            " is in length=" + c.units.length + " mass=" + c.units.mass +
                            " time=" + c.units.time + " force=" + c.units.force +
                            ", [units] (line " + std::to_string(s.unitsAt.line) +
                            ") says length=" + s.units.length + " mass=" + s.units.mass +
                            " time=" + s.units.time + " force=" + s.units.force);
  if (d.select) select(c, *d.select, r);
  c.provenance.creator = "flexdyn scenario cache (" + s.file.string() + ")";
  c.provenance.cacheKey = key;
  return c;
}

/// The stored key of a component; "" when it has none or cannot be read (then it is rebuilt).
std::string storedKey(const synth::ModalDatabase& db, const std::string& name) {
  try {
    return db.hasComponent(name) ? db.readComponent(name).provenance.cacheKey : "";
  } catch (const synth::DatabaseError&) {
    return "";
  }
}

/// The cache database, or none when it is missing, unreadable or in other units (then it is
/// made again).
std::optional<synth::ModalDatabase> openCache(const std::filesystem::path& file,
                                              const synth::Units& units) {
  if (!std::filesystem::exists(file)) return std::nullopt;
  try {
    synth::ModalDatabase db = synth::ModalDatabase::open(file);
    if (db.units() == units) return db;
  } catch (const synth::DatabaseError&) {
  }
  std::filesystem::remove(file);
  return std::nullopt;
}

} // namespace

std::string cacheKey(const ComponentRef& r, const Scenario& s) {
  const DeckSource& d = *r.deck;
  if (!std::filesystem::is_regular_file(d.deck))
    throw ScenarioError(d.deckAt, deckKey(r), "no such deck: " + d.deck.string());
  std::ostringstream k;
  k << "flexdyn component cache\nschema_version " << synth::ModalDatabase::kSchemaVersion
    << "\nunits " << s.units.length << ' ' << s.units.mass << ' ' << s.units.time << ' '
    << s.units.force << '\n';
  std::vector<std::string> files;
  try {
    files = fem::deckFiles(d.deck.string());
  } catch (const fem::DeckError& e) {
    throw ScenarioError(d.deckAt, deckKey(r), e.what());
  }
  for (const std::string& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    k << "file " << text.str().size() << '\n' << text.str() << '\n';
  }
  k << "nmodes " << valueText(d.nmodes) << "\nfmax " << valueText(d.fmax) << "\nband "
    << (d.band ? exact(d.band->first) + " " + exact(d.band->second) : "-") << "\nspc "
    << valueText(d.spc) << "\nmpc " << valueText(d.mpc) << "\ninterface "
    << valueText(d.interfaceGrid) << "\nnormalize " << d.normalize << "\ndamping "
    << exact(d.damping) << '\n';
  if (d.select) {
    const synth::SelectionRequest& q = d.select->request;
    k << "select " << static_cast<int>(q.criterion) << ' ' << exact(q.target) << ' ' << q.nmodes
      << " modes";
    for (std::int64_t m : q.modes) k << ' ' << m;
    k << " directions";
    for (synth::Direction dir : d.select->directions) k << ' ' << synth::toString(dir);
    k << " interface " << valueText(d.select->interfaceGrid) << '\n';
  }
  return fnv1a64(k.str());
}

std::vector<CacheEntry> updateComponentCache(const Scenario& s) {
  std::vector<const ComponentRef*> refs;
  if (s.station.flexible && s.station.flexible->deck) refs.push_back(&*s.station.flexible);
  for (const AppendageSpec& a : s.appendages)
    if (a.ref.deck) refs.push_back(&a.ref);
  std::vector<CacheEntry> out;
  for (const ComponentRef* r : refs)
    out.push_back({r->section, r->deck->deck, r->database, r->component, cacheKey(*r, s), false});
  if (refs.empty()) return out;

  const std::filesystem::path& file = refs.front()->database;
  const OutputLock lock(file); // the lock of `flexdyn modes --out`
  std::optional<synth::ModalDatabase> db = openCache(file, s.units);
  for (std::size_t i = 0; i < refs.size(); ++i) {
    CacheEntry& e = out[i];
    if (db && storedKey(*db, e.component) == e.key) continue;
    const synth::ComponentModes c = build(*refs[i], s, e.key);
    if (!db) db.emplace(synth::ModalDatabase::create(file, s.units));
    db->writeComponent(c);
    e.built = true;
  }
  return out;
}

std::vector<std::string> describeCache(const std::vector<CacheEntry>& entries,
                                       const std::string& command) {
  std::vector<std::string> lines;
  for (const CacheEntry& e : entries)
    lines.push_back("flexdyn " + command + ": cache: " + (e.built ? "built " : "reused ") +
                    e.section + " (component " + e.component + ", deck " + e.deck.string() +
                    ", key " + e.key + ") in " + e.cache.string());
  return lines;
}

} // namespace flexdyn::solve
