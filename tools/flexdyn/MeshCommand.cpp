// flexdyn mesh beam|lattice|t-beam [params] --out DECK.bdf, flexdyn mesh station --out DIR:
// write a generated model as a deck (station: several decks into a directory).
#include "AtomicOutput.hpp"
#include "Options.hpp"
#include "RollupArrayMesh.hpp"

#include "fem/ModelGenerators.hpp"

#include <filesystem>
#include <iostream>

namespace flexdyn::cli {

int runMesh(const std::vector<std::string>& args) {
  if (!args.empty() && args.front() == "rollup-array") return runMeshRollupArray(args);
  fem::UniformBeamSpec beam;
  fem::LatticeSpec lattice;
  fem::TBeamSpec tbeam;
  fem::StationModelSpec station;
  po::options_description desc("options");
  desc.add_options()(
      "kind", po::value<std::string>()->required(),
      "beam | lattice | t-beam | station | rollup-array (flexdyn mesh rollup-array --help)")(
      "out", po::value<std::string>()->required(), "deck to write (station: directory)")(
      "elements", po::value<int>(&beam.elements)->default_value(beam.elements),
      "beam: number of CBAR elements")(
      "length", po::value<double>(&beam.length)->default_value(beam.length), "beam: length")(
      "mass", po::value<double>(&beam.mass)->default_value(beam.mass), "beam: total mass")(
      "f1", po::value<double>(&beam.cantileverF1)->default_value(beam.cantileverF1),
      "beam: cantilever fundamental frequency [Hz], sets EI")(
      "area", po::value<double>(&beam.area)->default_value(beam.area),
      "beam: section area")("free", "beam: free-free (default: clamped at grid 1)")(
      "planar", "beam, t-beam: constrain out-of-plane DOFs (3, 4, 5) at every grid")(
      "lumped", "beam, t-beam: lumped mass (default: coupled, PARAM,COUPMASS,1)")(
      "units", po::value<std::string>(&beam.units)->default_value(beam.units),
      "beam: units comment")("nx", po::value<int>(&lattice.nx)->default_value(lattice.nx),
                             "lattice: cells along x")(
      "ny", po::value<int>(&lattice.ny)->default_value(lattice.ny), "lattice: cells along y")(
      "nz", po::value<int>(&lattice.nz)->default_value(lattice.nz), "lattice: cells along z")(
      "spacing", po::value<double>(&lattice.spacing)->default_value(lattice.spacing),
      "lattice: cell size [m]")("clamp-base", "lattice: clamp the z = 0 face")(
      "part", po::value<std::string>()->default_value("full"), "t-beam: full | centre | appendage")(
      "centre-elements", po::value<int>(&tbeam.centreElements)->default_value(tbeam.centreElements),
      "t-beam: CBARs of the centre member")(
      "appendage-elements",
      po::value<int>(&tbeam.appendageElements)->default_value(tbeam.appendageElements),
      "t-beam: CBARs of each appendage")(
      "module-elements",
      po::value<int>(&station.moduleElements)->default_value(station.moduleElements),
      "station: CBARs of a module")(
      "array-elements",
      po::value<int>(&station.arrayElements)->default_value(station.arrayElements),
      "station: CBARs of an array wing")(
      "modules", po::value<int>(&station.modules)->default_value(station.modules),
      "station: modules on the full configuration, 0 | 2 (at grid 21) | 4")(
      "array", po::value<std::string>()->default_value("stick"),
      "station: wings of the full configuration, stick | rollup | none")(
      "idealization", po::value<std::string>()->default_value("tube"),
      "station: tube | table5 (the report's Table 5 points, docs/models.md)");
  po::positional_options_description pos;
  pos.add("kind", 1);
  po::variables_map vm;
  if (!parseOptions("flexdyn mesh beam|lattice|t-beam [options] --out DECK.bdf\n"
                    "       flexdyn mesh station [options] --out DIR",
                    desc, pos, args, vm))
    return 0;

  const std::string kind = vm["kind"].as<std::string>();
  const std::filesystem::path out = vm["out"].as<std::string>();
  if (kind == "station") {
    const std::string array = vm["array"].as<std::string>();
    if (array == "stick")
      station.array = fem::StationModelSpec::Array::Stick;
    else if (array == "rollup")
      station.array = fem::StationModelSpec::Array::Rollup;
    else if (array == "none")
      station.array = fem::StationModelSpec::Array::None;
    else
      throw UsageError{"unknown station array '" + array + "' (stick | rollup | none)"};
    const std::string ideal = vm["idealization"].as<std::string>();
    if (ideal == "tube")
      station.idealization = fem::StationModelSpec::Idealization::Tube;
    else if (ideal == "table5")
      station.idealization = fem::StationModelSpec::Idealization::Table5;
    else
      throw UsageError{"unknown station idealization '" + ideal + "' (tube | table5)"};
    if (station.modules != 0 && station.modules != 2 && station.modules != 4)
      throw UsageError{"--modules must be 0, 2 or 4"};
    // All decks are generated before anything is written; each file is renamed into place.
    const std::vector<fem::GeneratedDeck> decks = fem::stationDecks(station);
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec) throw std::runtime_error(out.string() + ": cannot create directory: " + ec.message());
    for (const fem::GeneratedDeck& d : decks) writeTextAtomically(out / d.name, d.text);
    std::cerr << "flexdyn mesh: wrote " << decks.size() << " decks into " << out.string() << '\n';
    return 0;
  }
  std::string deck;
  if (kind == "beam") {
    if (vm.count("free")) beam.boundary = fem::UniformBeamSpec::Boundary::Free;
    beam.planar = vm.count("planar") > 0;
    beam.coupledMass = vm.count("lumped") == 0;
    deck = fem::uniformBeamDeck(beam);
  } else if (kind == "lattice") {
    lattice.clampBase = vm.count("clamp-base") > 0;
    deck = fem::latticeDeck(lattice);
  } else if (kind == "t-beam") {
    const std::string part = vm["part"].as<std::string>();
    if (part == "full")
      tbeam.part = fem::TBeamSpec::Part::Full;
    else if (part == "centre")
      tbeam.part = fem::TBeamSpec::Part::Centre;
    else if (part == "appendage")
      tbeam.part = fem::TBeamSpec::Part::Appendage;
    else
      throw UsageError{"unknown t-beam part '" + part + "' (full | centre | appendage)"};
    tbeam.planar = vm.count("planar") > 0;
    tbeam.coupledMass = vm.count("lumped") == 0;
    deck = fem::tBeamDeck(tbeam);
  } else {
    throw UsageError{"unknown mesh kind '" + kind +
                     "' (beam | lattice | t-beam | station | rollup-array)"};
  }
  writeTextAtomically(out, deck);
  std::cerr << "flexdyn mesh: wrote " << out.string() << '\n';
  return 0;
}

} // namespace flexdyn::cli
