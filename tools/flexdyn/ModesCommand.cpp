// flexdyn modes DECK --out DB.h5 --component NAME [...]: real modes of a deck into the modal
// database (DESIGN.md "CLI"); --export-matrices writes the a-set K, M, K_G as Matrix Market.
#include "MatrixExport.hpp"
#include "ModeTable.hpp"
#include "Options.hpp"

#include "fem/ConstrainedSystem.hpp"
#include "fem/DeckReader.hpp"
#include "synth/ComponentModeBuilder.hpp"
#include "synth/ModalDatabase.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace flexdyn::cli {

namespace {

synth::Units parseUnits(const std::string& text) {
  synth::Units u;
  std::istringstream in(text);
  std::string item;
  while (in >> item) {
    const auto eq = item.find('=');
    const std::string key = item.substr(0, eq),
                      value = eq == std::string::npos ? "" : item.substr(eq + 1);
    if (key == "length")
      u.length = value;
    else if (key == "mass")
      u.mass = value;
    else if (key == "time")
      u.time = value;
    else if (key == "force")
      u.force = value;
    else
      throw UsageError{"--units: unknown item '" + item + "'"};
  }
  if (u.length.empty() || u.mass.empty() || u.time.empty() || u.force.empty())
    throw UsageError{"--units needs length=.. mass=.. time=.. force=.."};
  return u;
}

std::pair<double, double> parseBand(const std::string& text) {
  double f1 = 0, f2 = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf%c", &f1, &f2, &tail) != 2 || f1 < 0 || f2 <= f1)
    throw UsageError{"--band expects F1,F2 with 0 <= F1 < F2, got '" + text + "'"};
  return {f1, f2};
}

} // namespace

int runModes(const std::vector<std::string>& args) {
  po::options_description desc("options");
  desc.add_options()("deck", po::value<std::string>()->required(), "bulk-data deck")(
      "out", po::value<std::string>(), "modal database (HDF5) to add the component to")(
      "component", po::value<std::string>(), "component name in the database")(
      "nmodes", po::value<int>(), "lowest N modes (rigid-body modes included, as EIGRL ND)")(
      "fmax", po::value<double>(), "every mode below this frequency [Hz]")(
      "band", po::value<std::string>(),
      "modes in F1,F2 [Hz]")("spc", po::value<int>(), "SPC set (default: the deck's SPC = n)")(
      "interface", po::value<int>(), "clamp this grid: a cantilever component")(
      "normalize", po::value<std::string>()->default_value("mass"),
      "mass | max | grid:GID,C (unit value at a DOF, basic axes)")(
      "damping", po::value<double>()->default_value(0.0), "structural damping g of every mode")(
      "units", po::value<std::string>(),
      "\"length=ft mass=slug time=s force=lbf\" (default: the deck's units comment)")(
      "export-matrices", po::value<std::string>(),
      "also write the a-set K, M, K_G (Matrix Market) and dofs.csv into this new directory")(
      "quiet,q", "no progress on stderr");
  po::positional_options_description pos;
  pos.add("deck", 1);
  po::variables_map vm;
  if (!parseOptions("flexdyn modes DECK --out DB.h5 --component NAME [--nmodes N | --fmax F | "
                    "--band F1,F2] [options]",
                    desc, pos, args, vm))
    return 0;
  const int requests = static_cast<int>(vm.count("nmodes") + vm.count("fmax") + vm.count("band"));
  if (requests > 1) throw UsageError{"give at most one of --nmodes, --fmax, --band"};
  if (vm.count("out") && !vm.count("component")) throw UsageError{"--out needs --component"};
  if (!vm.count("out") && !vm.count("export-matrices"))
    throw UsageError{"nothing to do: give --out DB.h5 --component NAME and/or --export-matrices"};
  if (vm.count("nmodes") && vm["nmodes"].as<int>() < 1)
    throw UsageError{"--nmodes must be at least 1"};
  if (vm.count("fmax") && !(vm["fmax"].as<double>() > 0 && std::isfinite(vm["fmax"].as<double>())))
    throw UsageError{"--fmax must be a positive frequency [Hz]"};
  if (const double g = vm["damping"].as<double>(); !(g >= 0 && std::isfinite(g)))
    throw UsageError{"--damping must be a finite g >= 0"};

  const fem::Model model = fem::readDeck(vm["deck"].as<std::string>());
  const bool quiet = vm.count("quiet") > 0;
  synth::ModeExtractionOptions o;
  if (vm.count("component")) o.component = vm["component"].as<std::string>();
  if (vm.count("nmodes")) o.nmodes = vm["nmodes"].as<int>();
  if (vm.count("fmax")) o.fmax = vm["fmax"].as<double>();
  if (vm.count("band")) o.band = parseBand(vm["band"].as<std::string>());
  if (vm.count("spc")) o.spcSet = vm["spc"].as<int>();
  if (vm.count("interface")) o.interfaceGrid = vm["interface"].as<int>();
  if (vm.count("units")) o.units = parseUnits(vm["units"].as<std::string>());
  o.normalization = vm["normalize"].as<std::string>();
  o.damping = vm["damping"].as<double>();
  if (!quiet)
    o.progress = [](const std::string& m) { std::cerr << "flexdyn modes: " << m << '\n'; };

  const fem::StructuralMatrices g = fem::assemble(model);
  const fem::ConstrainedSystem a = synth::constrainForModes(model, g, o);
  if (vm.count("export-matrices")) {
    exportMatrices(a, vm["export-matrices"].as<std::string>());
    if (!quiet)
      std::cerr << "flexdyn modes: matrices written to " << vm["export-matrices"].as<std::string>()
                << " (" << a.dofs.size() << " DOFs)\n";
  }
  if (!vm.count("out")) return 0;

  synth::ModeExtractionReport report;
  synth::ComponentModes c = [&] {
    try {
      return synth::extractComponentModes(model, g, a, o, &report);
    } catch (const synth::ModeExtractionError& e) { // name the deck
      throw synth::ModeExtractionError(model.source + ": " + e.what());
    }
  }();
  c.provenance.creator = "flexdyn " FLEXDYN_VERSION " modes";

  const std::filesystem::path out = vm["out"].as<std::string>();
  const bool existed = std::filesystem::exists(out);
  try {
    synth::ModalDatabase db = synth::ModalDatabase::openOrCreate(out, c.units);
    db.writeComponent(c);
  } catch (...) {
    if (!existed) std::filesystem::remove(out); // no empty database left behind
    throw;
  }

  std::cout << "component " << c.name << " (" << synth::toString(c.boundary);
  if (c.interfaceGrid) std::cout << " at grid " << *c.interfaceGrid;
  std::cout << ") from " << model.source << " -> " << out.string() << '\n'
            << "DOFs: g-set " << report.gDofs << ", a-set " << report.aDofs << ", AUTOSPC "
            << report.autoSpc << "; rigid-body motions " << report.rigidBodyMotions << " (residual "
            << report.rigidResidual << ")"
            << (report.groundedRigidMotions > 0
                    ? ", " + std::to_string(report.groundedRigidMotions) +
                          " more held elastically (springs to ground)"
                    : std::string())
            << '\n'
            << (report.everyMode ? "every finite mode: " + std::to_string(c.frequencyHz.size()) +
                                       ", the rank of the a-set mass (--nmodes asked for as "
                                       "many or more)\n"
                                 : std::string())
            << "Sturm count " << report.solve.sturmCount << " below the top shift; max backward"
            << " error " << report.maxBackwardError << "; " << report.solve.factorizations
            << " factorisations, " << report.solve.seconds << " s\n";
  printModeTable(std::cout, c);
  return 0;
}

} // namespace flexdyn::cli
