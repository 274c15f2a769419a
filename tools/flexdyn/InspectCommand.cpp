// flexdyn inspect DB.h5 [--component NAME] [--verify]: tables of components and their modes, or
// every check of the database with its measured value and tolerance.
#include "ModeTable.hpp"
#include "Options.hpp"
#include "ParticipationTable.hpp"

#include "synth/DatabaseVerifier.hpp"
#include "synth/ModalDatabase.hpp"

#include <cstdio>
#include <iostream>

namespace flexdyn::cli {

namespace {

/// One line per check (component, what, measured, tolerance, OK/FAIL); 1 if any failed.
int printVerification(const std::string& path, const std::string* only) {
  std::vector<synth::VerifyCheck> checks = synth::verifyDatabase(path);
  if (only) {
    std::erase_if(checks, [&](const synth::VerifyCheck& c) {
      return !c.component.empty() && c.component != *only;
    });
    if (checks.size() == 1 && checks.front().ok) // only the file's check is left
      throw std::runtime_error(path + ": no component '" + *only + "'");
  }
  std::printf("%s: verify\n%-6s %-16s %-60s %-10s %s\n", path.c_str(), "result", "component",
              "check", "tolerance", "measured");
  int failed = 0;
  for (const synth::VerifyCheck& c : checks) {
    failed += c.ok ? 0 : 1;
    std::printf("%-6s %-16s %-60s %-10s %s\n", c.ok ? "OK" : "FAIL",
                c.component.empty() ? "(file)" : c.component.c_str(), c.check.c_str(),
                c.tolerance.c_str(), c.measured.c_str());
  }
  std::printf("%d of %zu checks failed\n", failed, checks.size());
  return failed ? 1 : 0;
}

} // namespace

int runInspect(const std::vector<std::string>& args) {
  po::options_description desc("options");
  desc.add_options()("db", po::value<std::string>()->required(), "modal database (HDF5)")(
      "component", po::value<std::string>(), "show only this component")(
      "verify", "run every check (also those too costly for every read: generalized masses, "
                "M-orthogonality, normalisation, rigid properties, checksums of every dataset); "
                "one line per check per component with its tolerance and measured value; exit "
                "status 1 if any fails");
  po::positional_options_description pos;
  pos.add("db", 1);
  po::variables_map vm;
  if (!parseOptions("flexdyn inspect DB.h5 [--component NAME] [--verify]", desc, pos, args, vm))
    return 0;
  if (vm.count("verify")) {
    const std::string only = vm.count("component") ? vm["component"].as<std::string>() : "";
    return printVerification(vm["db"].as<std::string>(), only.empty() ? nullptr : &only);
  }

  const synth::ModalDatabase db = synth::ModalDatabase::open(vm["db"].as<std::string>());
  const synth::Units& u = db.units();
  std::cout << db.path().string() << ": units length=" << u.length << " mass=" << u.mass
            << " time=" << u.time << " force=" << u.force << '\n';
  std::vector<std::string> names = db.listComponents();
  if (vm.count("component")) {
    const std::string want = vm["component"].as<std::string>();
    if (!db.hasComponent(want))
      throw std::runtime_error(db.path().string() + ": no component '" + want + "'");
    names = {want};
  }
  char line[200];
  std::snprintf(line, sizeof line, "\n%-20s %-12s %9s %8s %6s %14s %14s\n", "component", "boundary",
                "interface", "DOFs", "modes", "f_max [Hz]", ("mass [" + u.mass + "]").c_str());
  std::cout << line;
  std::vector<synth::ComponentModes> comps;
  for (const std::string& n : names) comps.push_back(db.readComponent(n));
  for (const synth::ComponentModes& c : comps) {
    std::snprintf(line, sizeof line, "%-20s %-12s %9s %8zu %6ld %14.6g %14.6g\n", c.name.c_str(),
                  std::string(synth::toString(c.boundary)).c_str(),
                  c.interfaceGrid ? std::to_string(*c.interfaceGrid).c_str() : "-", c.dofs.size(),
                  static_cast<long>(c.frequencyHz.size()),
                  c.frequencyHz.size() ? c.frequencyHz.maxCoeff() : 0.0, c.rigid.mass);
    std::cout << line;
  }
  for (const synth::ComponentModes& c : comps) {
    std::cout << "\n" << c.name << ": " << c.sourceDeck << ", normalization " << c.normalization;
    if (c.sturmCount) std::cout << ", Sturm count " << *c.sturmCount;
    if (c.interrupted()) std::cout << "\n  status interrupted: " << c.statusMessage;
    std::cout << "\n";
    printModeTable(std::cout, c);
    printComplexModeTable(std::cout, c);
    printStoredParticipation(std::cout, c);
  }
  return 0;
}

} // namespace flexdyn::cli
