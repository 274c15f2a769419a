// flexdyn system-modes SCENARIO.toml [--out FILE.csv] [--initial-response]: frequencies of the
// assembled, linearised system (hinges locked), or its time-zero response to the scenario's
// step [load] (report eq. 34-38).
#include "AtomicOutput.hpp"
#include "Options.hpp"

#include "solve/ComponentCache.hpp"
#include "solve/Scenario.hpp"

#include <cstdio>
#include <iostream>
#include <sstream>

namespace flexdyn::cli {

namespace {

std::string number(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", x + 0.0); // + 0.0: no "-0"
  return buf;
}

std::string vec(const Eigen::Vector3d& v) {
  char buf[120];
  std::snprintf(buf, sizeof buf, "[%14.6e %14.6e %14.6e]", v.x() + 0.0, v.y() + 0.0, v.z() + 0.0);
  return buf;
}

std::string describeCoordinates(const synth::LinearAssembly& a) {
  std::string rigid;
  for (Eigen::Index k = 0; k < a.rigidCount(); ++k)
    rigid += (k ? " " : "") + a.coordinates()[static_cast<std::size_t>(k)].label;
  std::string s = std::to_string(a.size()) +
                  " coordinates (rigid: " + (rigid.empty() ? "none" : rigid) +
                  "; station modes: " + std::to_string(a.stationModeCount());
  for (std::size_t j = 0; j < a.appendageCount(); ++j)
    s += "; " + a.appendage(j).name + ": " + std::to_string(a.appendageModeCount(j)) +
         (a.appendageModeCount(j) == 1 ? " mode" : " modes");
  return s + ")";
}

std::string describeLoad(const solve::Scenario& s) {
  const solve::LoadSpec& l = *s.load;
  std::ostringstream o;
  o << number(l.magnitude) << " " << s.units.force << " along [" << number(l.direction.x()) << ", "
    << number(l.direction.y()) << ", " << number(l.direction.z()) << "] at ";
  if (!l.appendage.empty()) o << "appendage " << l.appendage << " ";
  if (l.grid)
    o << "grid " << *l.grid;
  else
    o << "point [" << number(l.point->x()) << ", " << number(l.point->y()) << ", "
      << number(l.point->z()) << "]";
  return o.str();
}

} // namespace

int runSystemModes(const std::vector<std::string>& args) {
  po::options_description desc("options");
  desc.add_options()("scenario", po::value<std::string>()->required(), "scenario file (TOML)")(
      "out", po::value<std::string>(), "also write the table as CSV to this file")(
      "initial-response",
      "time-zero accelerations and interface loads under the scenario's step [load]");
  po::positional_options_description pos;
  pos.add("scenario", 1);
  po::variables_map vm;
  if (!parseOptions("flexdyn system-modes SCENARIO.toml [--out FILE.csv] [--initial-response]",
                    desc, pos, args, vm))
    return 0;

  const std::string path = vm["scenario"].as<std::string>();
  const solve::Scenario scenario = solve::readScenario(path);
  const bool initial = vm.count("initial-response") > 0;
  if (initial && !scenario.load)
    throw solve::ScenarioError({path, 1, 1}, "load",
                               "missing: --initial-response needs a [load] table");
  const solve::Structure structure = solve::buildStructure(scenario);
  for (const std::string& line : solve::describeCache(structure.cache, "system-modes"))
    std::cerr << line << '\n';
  const synth::LinearAssembly& a = structure.assembly;

  std::ostringstream text, csv;
  csv << "# flexdyn system-modes" << (initial ? " --initial-response" : "") << ": " << path
      << "\n# " << describeCoordinates(a) << "\n";
  text << "flexdyn system-modes: " << path << "\n" << describeCoordinates(a) << "\n";
  if (!initial) {
    const synth::SystemModes m = a.modes();
    text << "\n mode   frequency [Hz]   kind\n";
    csv << "mode,frequency_hz,kind\n";
    for (Eigen::Index i = 0; i < m.frequencyHz.size(); ++i) {
      const char* kind = i < m.rigidBodyModes ? "rigid" : "elastic";
      char line[100];
      std::snprintf(line, sizeof line, "%5lld  %15.8g   %s\n", static_cast<long long>(i + 1),
                    m.frequencyHz[i], kind);
      text << line;
      csv << i + 1 << "," << number(m.frequencyHz[i]) << "," << kind << "\n";
    }
  } else {
    const synth::InitialResponse r = a.initialResponse(*structure.load);
    const std::string moment = scenario.units.force + "*" + scenario.units.length;
    text << "step load: " << describeLoad(scenario) << "\n\n"
         << "accelerations at t = 0 (eq. 34-35: q'' = M^-1 f)\n";
    csv << "# step load: " << describeLoad(scenario) << "\n"
        << "# interface loads: exerted by the appendage on the station, station axes, moment "
           "about the interface point ("
        << scenario.units.force << ", " << moment << ")\nquantity,name,value\n";
    for (Eigen::Index i = 0; i < a.size(); ++i) {
      const std::string& label = a.coordinates()[static_cast<std::size_t>(i)].label;
      char line[120];
      std::snprintf(line, sizeof line, "  %-24s %15.6e\n", label.c_str(), r.acceleration[i]);
      text << line;
      csv << "acceleration," << label << "," << number(r.acceleration[i]) << "\n";
    }
    text << "\ninterface loads at t = 0 (eq. 37-38), exerted by the appendage on the station,\n"
            "station axes, moment about the interface point\n";
    for (std::size_t j = 0; j < a.appendageCount(); ++j) {
      const synth::InterfaceLoad& l = r.interfaceLoads[j];
      const std::string& name = a.appendage(j).name;
      text << "  " << name << "\n    force  " << vec(l.force) << " " << scenario.units.force
           << "\n    moment " << vec(l.moment) << " " << moment << "\n";
      const char* axes = "xyz";
      for (int k = 0; k < 3; ++k)
        csv << "force_" << axes[k] << "," << name << "," << number(l.force[k]) << "\n";
      for (int k = 0; k < 3; ++k)
        csv << "moment_" << axes[k] << "," << name << "," << number(l.moment[k]) << "\n";
    }
  }

  if (vm.count("out")) {
    const std::string out = vm["out"].as<std::string>();
    writeTextAtomically(out, csv.str());
    std::cerr << "flexdyn system-modes: wrote " << out << '\n';
  }
  std::cout << text.str();
  return 0;
}

} // namespace flexdyn::cli
