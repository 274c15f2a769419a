// flexdyn select DB.h5 --component NAME --interface GRID [criterion]: interface participation
// (report Table 2) and mode selection (Table 6), written to the component's participation/ and
// selection/ groups (docs/schema.md) by an atomic database write.
#include "Options.hpp"
#include "OutputLock.hpp"
#include "ParticipationTable.hpp"

#include "synth/ModalDatabase.hpp"
#include "synth/ModalGain.hpp"
#include "synth/ModeSelection.hpp"
#include "synth/Participation.hpp"

#include <iostream>
#include <sstream>
#include <stdexcept>

namespace flexdyn::cli {

namespace {

/// "1,2,5" (1-based mode numbers) to 0-based columns.
std::vector<std::int64_t> parseModeList(const std::string& text) {
  std::vector<std::int64_t> modes;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    size_t used = 0;
    long long v = 0;
    try {
      v = std::stoll(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || item.find_first_not_of(" \t", used) != std::string::npos || v < 1)
      throw UsageError{"--modes: '" + item + "' is not a mode number (1, 2, ...)"};
    modes.push_back(v - 1);
  }
  if (modes.empty()) throw UsageError{"--modes: empty list"};
  return modes;
}

std::string componentList(const synth::ModalDatabase& db) {
  std::string s;
  for (const std::string& n : db.listComponents()) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}

} // namespace

int runSelect(const std::vector<std::string>& args) {
  po::options_description desc("options");
  desc.add_options()("db", po::value<std::string>()->required(), "modal database (HDF5)")(
      "component", po::value<std::string>()->required(), "component name")(
      "interface", po::value<std::int64_t>(),
      "interface grid r of the participation (a cantilever: its clamped grid, the default; "
      "free-free or constrained: default --attach)")(
      "criterion", po::value<std::string>(),
      "mpf | gain | threshold | fmax | list | nmodes (default: from the option given)")(
      "target", po::value<double>(), "mpf/gain: cumulative share to reach in every direction")(
      "threshold", po::value<double>(), "keep every mode with MPF (or gain share) >= this")(
      "fmax", po::value<double>(), "keep every mode up to this frequency [Hz]")(
      "modes", po::value<std::string>(), "keep these modes, e.g. 1,2,5 (1-based)")(
      "nmodes", po::value<int>(), "keep the lowest N modes")(
      "directions", po::value<std::string>(),
      "MPF directions, e.g. y,rz (x y z rx ry rz, all; default: every participating one)")(
      "forcing", po::value<std::int64_t>(),
      "station (free-free, or constrained with rigid-body modes): grid where the load is applied")(
      "attach", po::value<std::int64_t>(), "station: grid where the appendage is attached")(
      "forcing-directions", po::value<std::string>()->default_value("x,y,z"),
      "station: load directions at --forcing")(
      "attach-directions", po::value<std::string>()->default_value("all"),
      "station: deflection and slope directions at --attach");
  po::positional_options_description pos;
  pos.add("db", 1);
  po::variables_map vm;
  if (!parseOptions("flexdyn select DB.h5 --component NAME [--interface GRID] "
                    "[--target 0.9 [--directions y,rz] | --threshold 0.01 | --fmax HZ | "
                    "--modes 1,2,5 | --nmodes N] [--forcing GRID --attach GRID]",
                    desc, pos, args, vm))
    return 0;

  // The criterion: named, or implied by the one criterion option given.
  synth::SelectionRequest request;
  std::string criterion;
  int given = 0;
  for (const char* o : {"target", "threshold", "fmax", "modes", "nmodes"})
    given += static_cast<int>(vm.count(o));
  if (vm.count("criterion")) {
    criterion = vm["criterion"].as<std::string>();
  } else if (given > 1) {
    throw UsageError{"give one of --target, --threshold, --fmax, --modes, --nmodes (or "
                     "--criterion)"};
  } else if (vm.count("threshold")) {
    criterion = "threshold";
  } else if (vm.count("fmax")) {
    criterion = "fmax";
  } else if (vm.count("modes")) {
    criterion = "list";
  } else if (vm.count("nmodes")) {
    criterion = "nmodes";
  } else {
    criterion = vm.count("forcing") || vm.count("attach") ? "gain" : "mpf";
  }
  const std::optional<synth::Criterion> kind = synth::criterionFromString(criterion);
  if (!kind) throw UsageError{"unknown --criterion '" + criterion + "'"};
  request.criterion = *kind;
  auto need = [&](const char* option) {
    if (!vm.count(option))
      throw UsageError{"--criterion " + criterion + " needs --" + std::string(option)};
  };
  switch (*kind) {
  case synth::Criterion::Target:
    request.target = vm.count("target") ? vm["target"].as<double>() : 0.9;
    break;
  case synth::Criterion::Threshold:
    need("threshold");
    request.target = vm["threshold"].as<double>();
    break;
  case synth::Criterion::Fmax:
    need("fmax");
    request.target = vm["fmax"].as<double>();
    break;
  case synth::Criterion::List:
    need("modes");
    request.modes = parseModeList(vm["modes"].as<std::string>());
    break;
  case synth::Criterion::NModes:
    need("nmodes");
    request.nmodes = vm["nmodes"].as<int>();
    break;
  }

  const std::string dbPath = vm["db"].as<std::string>();
  const OutputLock lock(dbPath); // the component is read and written back under it
  synth::ModalDatabase db = synth::ModalDatabase::open(dbPath);
  const std::string name = vm["component"].as<std::string>();
  if (!db.hasComponent(name))
    throw std::runtime_error(dbPath + ": no component '" + name +
                             "' (components: " + componentList(db) + ")");
  synth::ComponentModes c = db.readComponent(name);
  if (c.interrupted())
    std::cerr << "flexdyn select: warning: component '" << name
              << "' is from an interrupted extraction (" << c.statusMessage
              << "): the ranking covers the modes it holds\n";

  try {
    const bool gain = vm.count("forcing") || vm.count("attach") || criterion == "gain";
    if (gain && !(vm.count("forcing") && vm.count("attach")))
      throw UsageError{"the modal-gain ranking needs both --forcing GRID and --attach GRID"};
    std::int64_t grid = 0;
    if (vm.count("interface")) {
      grid = vm["interface"].as<std::int64_t>();
    } else if (c.boundary == synth::Boundary::Cantilever && c.interfaceGrid) {
      grid = *c.interfaceGrid;
    } else if (vm.count("attach")) {
      grid = vm["attach"].as<std::int64_t>();
    } else {
      throw synth::ParticipationError("component '" + name + "' is " +
                                      std::string(synth::toString(c.boundary)) +
                                      ": give --interface GRID");
    }

    const synth::InterfaceParticipation p = synth::interfaceParticipation(c, grid);
    std::vector<synth::Direction> dirs;
    if (vm.count("directions")) dirs = synth::parseDirections(vm["directions"].as<std::string>());
    std::vector<synth::Direction> shown = dirs.empty() ? synth::participatingDirections(p) : dirs;
    if (shown.empty()) shown = synth::parseDirections("all");

    synth::Selection sel;
    if (gain) {
      synth::ModalGainRequest g;
      g.forcingGrid = vm["forcing"].as<std::int64_t>();
      g.attachGrid = vm["attach"].as<std::int64_t>();
      g.forcing = synth::parseDirections(vm["forcing-directions"].as<std::string>());
      g.attach = synth::parseDirections(vm["attach-directions"].as<std::string>());
      const synth::ModalGain mg = synth::modalGain(c, g);
      sel = synth::selectModes(synth::gainRanking(mg), request);
      printGainTable(std::cout, mg, &sel);
      std::cout << '\n';
    } else {
      // Elastic modes only, for every boundary (the library drops the rigid-body modes).
      const bool byShare =
          *kind == synth::Criterion::Target || *kind == synth::Criterion::Threshold;
      sel = synth::selectModes(byShare ? synth::mpfRanking(p, dirs) : synth::frequencyRanking(p),
                               request);
    }
    printParticipationTable(std::cout, p, shown, c.units, &sel);

    c.participation = p.toSchema();
    c.selection = sel;
    db.writeComponent(c);
  } catch (const synth::ParticipationError& e) {
    throw std::runtime_error(dbPath + ": " + e.what());
  }
  std::cerr << "flexdyn select: wrote participation and selection of '" << name << "' to " << dbPath
            << '\n';
  return 0;
}

} // namespace flexdyn::cli
