// flexdyn modes DECK --out DB.h5 --component NAME [...]: real modes of a deck into the modal
// database (DESIGN.md "CLI"); --export-matrices writes the a-set K, M, K_G as Matrix Market.
#include "AtomicOutput.hpp"
#include "DeckInput.hpp"
#include "InterruptSignals.hpp"
#include "MatrixExport.hpp"
#include "ModeEngine.hpp"
#include "ModeTable.hpp"
#include "Options.hpp"
#include "OutputLock.hpp"
#include "SpinArguments.hpp"

#include "fem/ConstrainedSystem.hpp"
#include "fem/DeckReader.hpp"
#include "fem/StaticPrestress.hpp"
#include "synth/ComponentModeBuilder.hpp"
#include "synth/GeometricStiffnessInvariants.hpp"
#include "synth/ModalDatabase.hpp"
#include "synth/SpinningSystem.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <optional>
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

bool spinRequested(const po::variables_map& vm) {
  return vm.count("rforce") || vm.count("spin-rate") || vm.count("spin-rates");
}

/// The spin the options ask for (axis and point from RFORCE or from the command line).
synth::SpinOptions spinOptions(const po::variables_map& vm, const fem::Model& model,
                               const std::string& timeUnit) {
  synth::SpinOptions o;
  o.coriolis = !vm.count("no-coriolis");
  o.softening = !vm.count("no-softening");
  o.stiffening = !vm.count("no-stiffening");
  if (vm.count("rforce")) {
    for (const char* k : {"spin-rate", "spin-axis", "spin-point"})
      if (vm.count(k)) throw UsageError{std::string("give --rforce or --") + k + ", not both"};
    o.spin = fem::spinFromRforce(model, vm["rforce"].as<int>());
    return o;
  }
  if (!vm.count("spin-axis")) throw UsageError{"--spin-rate and --spin-rates need --spin-axis"};
  const Eigen::Vector3d axis = parseVector3("--spin-axis", vm["spin-axis"].as<std::string>(), true);
  if (vm.count("spin-point"))
    o.spin.point = parseVector3("--spin-point", vm["spin-point"].as<std::string>(), false);
  const double rate =
      vm.count("spin-rate")
          ? parseSpinRate("--spin-rate", vm["spin-rate"].as<std::string>(), timeUnit)
          : 0.0;
  o.spin.omega = rate * axis;
  if (!vm.count("spin-rate")) o.spin.omega = axis; // direction only: the rates come from the list
  return o;
}

/// frequency-against-spin table: spin rate (rad per time unit and rpm), then one column a pair.
void writeCampbellCsv(const std::filesystem::path& file, const synth::CampbellTable& t,
                      const std::string& timeUnit) {
  writeAtomically(file, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp);
    out << "spin_rate_rad_per_" << timeUnit << (timeUnit == "s" ? ",spin_rate_rpm" : "");
    for (Eigen::Index j = 0; j < t.frequencyHz.cols(); ++j)
      out << ",pair_" << j + 1 << (timeUnit == "s" ? "_hz" : "_per_" + timeUnit);
    out << '\n' << std::setprecision(10);
    for (Eigen::Index r = 0; r < t.spinRates.size(); ++r) {
      out << t.spinRates[r];
      if (timeUnit == "s") out << ',' << t.spinRates[r] * 60 / (2 * std::numbers::pi);
      for (Eigen::Index j = 0; j < t.frequencyHz.cols(); ++j) out << ',' << t.frequencyHz(r, j);
      out << '\n';
    }
    if (!out.flush()) throw std::runtime_error(file.string() + ": cannot write");
  });
}

/// What the complex-mode solve did (the pairs themselves: printComplexModeTable).
void printComplexSolve(std::ostream& out, const synth::ComplexModes& x,
                       const synth::ComplexModeReport& rep) {
  if (x.stiffening)
    out << "centrifugal preloads: tension up to " << rep.maxTension << ", compression up to "
        << rep.maxCompression << '\n';
  out << "complex modes: " << rep.solve.operatorApplications << " solves, "
      << rep.solve.factorizations << " factorisations, max backward error "
      << (rep.solve.backwardErrors.size() ? rep.solve.backwardErrors.maxCoeff() : 0.0) << ", "
      << rep.solve.seconds << " s\n";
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
      "mpc", po::value<int>(),
      "MPC set to apply (default: the deck's MPC = n; an MPCADD set may be given)")(
      "interface", po::value<int>(), "clamp this grid: a cantilever component")(
      "normalize", po::value<std::string>()->default_value("mass"),
      "mass | max | grid:GID,C (unit value at a DOF, basic axes)")(
      "damping", po::value<double>()->default_value(0.0), "structural damping g of every mode")(
      "units", po::value<std::string>(),
      "\"length=ft mass=slug time=s force=lbf\" (default: the deck's units comment)")(
      "rforce", po::value<int>(), "spin as the deck's RFORCE set SID (complex modes)")(
      "spin-rate", po::value<std::string>(),
      "spin rate W[rpm|rad/s|Hz] (bare: rad per the deck's time unit; complex modes)")(
      "spin-axis", po::value<std::string>(), "spin axis X,Y,Z in basic")(
      "spin-point", po::value<std::string>(), "a point X,Y,Z on the spin axis (default 0,0,0)")(
      "spin-rates", po::value<std::string>(),
      "W1,W2,..[unit]: frequencies against spin (Campbell table; complex modes at the last)")(
      "campbell-csv", po::value<std::string>(),
      "the Campbell table's CSV (default: <out>_<component>_campbell.csv)")(
      "no-coriolis", "leave out the Coriolis matrix G")(
      "no-softening", "leave out the centrifugal softening -Omega^2 M_c")(
      "no-stiffening", "leave out the centrifugal stiffening K_G (the report's Gupta model)")(
      "no-geometric-stiffness",
      "skip the spin-stiffening invariants of a cantilever component (12 unit-load static "
      "solves; the simulator's include_spin_stiffening needs them)")(
      "export-matrices", po::value<std::string>(),
      "also write the a-set K, M, K_G (Matrix Market) and dofs.csv into this new directory")(
      "prestress-load", po::value<int>(),
      "add the differential stiffness of a static solve under FORCE/MOMENT/LOAD set SID "
      "(default: the deck's PRESTAT)")(
      "engine", po::value<std::string>()->default_value("arpack"),
      "real-mode engine: arpack (ARPACK shift-invert on CHOLMOD/MUMPS, one machine) | slepc "
      "(SLEPc Krylov-Schur spectrum slicing on MUMPS's parallel LDL^T: mpirun -n N flexdyn "
      "modes ... --engine slepc; rank 0 prints and writes; docs/performance.md)")(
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
  if (vm["engine"].as<std::string>() == "slepc" && spinRequested(vm))
    throw UsageError{"--engine slepc computes real modes only: complex (spin) modes need the "
                     "default engine"};
  ModeEngine engine(vm["engine"].as<std::string>());
  if (!engine.isRoot()) { // other ranks work in the solve, quietly
    std::cout.setstate(std::ios::badbit);
    std::cerr.setstate(std::ios::badbit);
  }

  const fem::Model model = readCommandDeck(vm["deck"].as<std::string>(), "modes");
  const bool quiet = vm.count("quiet") > 0;
  synth::ModeExtractionOptions o;
  if (vm.count("component")) o.component = vm["component"].as<std::string>();
  if (vm.count("nmodes")) o.nmodes = vm["nmodes"].as<int>();
  if (vm.count("fmax")) o.fmax = vm["fmax"].as<double>();
  if (vm.count("band")) o.band = parseBand(vm["band"].as<std::string>());
  if (vm.count("spc")) o.spcSet = vm["spc"].as<int>();
  if (vm.count("mpc")) o.mpcSet = vm["mpc"].as<int>();
  if (vm.count("interface")) o.interfaceGrid = vm["interface"].as<int>();
  if (vm.count("units")) o.units = parseUnits(vm["units"].as<std::string>());
  o.normalization = vm["normalize"].as<std::string>();
  o.damping = vm["damping"].as<double>();
  if (!quiet && engine.isRoot())
    o.progress = [](const std::string& m) { std::cerr << "flexdyn modes: " << m << '\n'; };
  engine.install(o);
  if (o.progress && engine.distributed())
    o.progress("SLEPc engine on " + std::to_string(engine.ranks()) + " MPI rank(s)");

  // The spin options are checked before any work.
  std::optional<synth::SpinOptions> spin;
  std::vector<double> spinRates;
  eig::ModeRequest spinRequest;
  if (spinRequested(vm)) {
    const std::string timeUnit = o.units ? o.units->time : model.units.time;
    spin = spinOptions(vm, model, timeUnit);
    if (vm.count("spin-rates"))
      spinRates = parseSpinRates("--spin-rates", vm["spin-rates"].as<std::string>(), timeUnit);
    if (vm.count("band"))
      throw UsageError{"--band is not available for complex modes: give --nmodes or --fmax"};
    spinRequest = synth::modeRequest(model, o);
    if (spinRequest.kind == eig::ModeRequest::Kind::Band)
      throw UsageError{"the deck's EIGRL asks for a band (V1 > 0), which complex modes do not "
                       "take: give --nmodes or --fmax"};
  }

  fem::StructuralMatrices g = fem::assemble(model);
  fem::ConstrainedSystem a = synth::constrainForModes(model, g, o);
  const std::optional<int> prestressLoad = vm.count("prestress-load")
                                               ? std::optional<int>(vm["prestress-load"].as<int>())
                                               : std::nullopt;
  const std::optional<fem::StaticPrestress> prestress =
      fem::addStaticPrestress(model, prestressLoad, g, a);
  if (vm.count("export-matrices") && engine.isRoot()) {
    exportMatrices(a, vm["export-matrices"].as<std::string>());
    if (!quiet)
      std::cerr << "flexdyn modes: matrices written to " << vm["export-matrices"].as<std::string>()
                << " (" << a.dofs.size() << " DOFs)\n";
  }
  if (!vm.count("out")) return 0;

  // SIGINT, SIGTERM: the sweep stops at its next restart and the verified modes are written,
  // marked interrupted; the stages not yet begun are left out. (Not under MPI: every rank would
  // have to stop at the same point.)
  std::optional<InterruptSignals> signals;
  if (!engine.distributed()) {
    signals.emplace();
    o.interrupt = signals->flag();
  }
  const auto stopped = [&](synth::ComponentModes& c, const std::string& missing) {
    if (!signals || !*signals->flag()) return false;
    c.statusMessage =
        (c.interrupted() ? c.statusMessage : "interrupted: the real modes are complete") + "; " +
        missing + " not computed";
    c.status = "interrupted";
    return true;
  };

  synth::ModeExtractionReport report;
  std::optional<synth::ComponentModes> extracted;
  try {
    extracted = synth::extractComponentModes(model, g, a, o, &report);
  } catch (const synth::ModeExtractionInterrupted& e) {
    std::cerr << "flexdyn modes: " << e.what() << "; " << vm["out"].as<std::string>()
              << " is unchanged\n";
    return signals->exitCode();
  } catch (const synth::ModeExtractionError& e) { // name the deck
    throw synth::ModeExtractionError(model.source + ": " + e.what());
  }
  synth::ComponentModes& c = *extracted;
  for (const std::string& w : report.warnings) std::cerr << "flexdyn modes: warning: " << w << '\n';
  c.provenance.creator = "flexdyn " FLEXDYN_VERSION " modes";
  if (!engine.isRoot()) return 0; // rank 0 writes the database

  std::optional<synth::GeometricStiffnessReport> stiffReport;
  if (c.boundary == synth::Boundary::Cantilever && !vm.count("no-geometric-stiffness") &&
      !stopped(c, "the geometric stiffness invariants")) {
    if (!quiet) std::cerr << "flexdyn modes: geometric stiffness invariants (12 unit loads)\n";
    stiffReport.emplace();
    try {
      c.geometricStiffness = synth::geometricStiffnessInvariants(model, g, a, c, &*stiffReport);
    } catch (const synth::ModeExtractionError& e) { // name the deck
      throw synth::ModeExtractionError(model.source + ": " + e.what());
    }
  }

  synth::ComplexModeReport spinReport;
  if (spin && !stopped(c, "the complex modes")) {
    if (report.rigidBodyMotions > 0)
      throw synth::ModeExtractionError(
          model.source + ": complex modes of a component that can move rigidly (" +
          std::string(synth::toString(c.boundary)) + ", " +
          std::to_string(report.rigidBodyMotions) +
          " rigid-body motions) are not available: a free body spinning has no vibration modes "
          "of its rigid motions in the rotating frame; clamp the interface (--interface GRID) "
          "or constrain it");
    try {
      if (!spinRates.empty()) {
        const Eigen::VectorXd rates = Eigen::Map<const Eigen::VectorXd>(
            spinRates.data(), static_cast<Eigen::Index>(spinRates.size()));
        c.campbell = synth::campbellTable(model, g, a, *spin, rates, spinRequest, o.progress);
        if (!vm.count("spin-rate") && !vm.count("rforce")) // the modes at the last rate
          spin->spin.omega *= rates[rates.size() - 1];     // omega holds the unit axis
      }
      if (c.boundary == synth::Boundary::Cantilever) spin->interfaceGrid = c.interfaceGrid;
      c.complexModes = synth::extractComplexModes(model, g, a, *spin, spinRequest, o.damping,
                                                  o.progress, &spinReport);
    } catch (const synth::ModeExtractionError& e) { // name the deck
      throw synth::ModeExtractionError(model.source + ": " + e.what());
    }
    c.spinRate = c.complexModes->spinRate;
  }

  const std::filesystem::path out = vm["out"].as<std::string>();
  const OutputLock lock(out); // another writer's components are read after it is done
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
            << " error " << report.maxBackwardError;
  if (!std::isnan(report.reciprocalCondition))
    std::cout << "; pivot rcond " << report.reciprocalCondition;
  std::cout << "; " << report.solve.factorizations << " factorisations, " << report.solve.seconds
            << " s\n";
  if (prestress) std::cout << fem::describe(*prestress) << '\n';
  printModeTable(std::cout, c);
  if (stiffReport)
    std::cout << "geometric stiffness invariants: 12 unit inertial loads x " << c.frequencyHz.size()
              << " modes (axial force per unit load: tension up to " << stiffReport->maxTension
              << ", compression up to " << stiffReport->maxCompression << "), "
              << stiffReport->seconds << " s\n";
  else if (c.boundary == synth::Boundary::Cantilever)
    std::cout << "geometric stiffness invariants: not computed ("
              << (c.interrupted() ? "interrupted" : "--no-geometric-stiffness") << ")\n";
  if (c.complexModes) printComplexSolve(std::cout, *c.complexModes, spinReport);
  printComplexModeTable(std::cout, c);
  if (c.campbell) {
    const std::filesystem::path csv =
        vm.count("campbell-csv")
            ? std::filesystem::path(vm["campbell-csv"].as<std::string>())
            : out.parent_path() / (out.stem().string() + "_" + c.name + "_campbell.csv");
    writeCampbellCsv(csv, *c.campbell, c.units.time);
    std::cout << "Campbell table (" << c.campbell->spinRates.size() << " spin rates) -> "
              << csv.string() << '\n';
  }
  if (!signals || !*signals->flag()) return 0;
  if (c.interrupted())
    std::cerr << "flexdyn modes: " << c.statusMessage << "; wrote " << out.string()
              << " (component " << c.name << ", status = interrupted)\n";
  else // the signal came during the last stage or the write, which it does not stop
    std::cerr << "flexdyn modes: interrupted after the last stage began: wrote " << out.string()
              << " complete\n";
  return signals->exitCode();
}

} // namespace flexdyn::cli
