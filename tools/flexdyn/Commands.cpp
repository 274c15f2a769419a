#include "Command.hpp"

namespace flexdyn::cli {

int runSummary(const std::vector<std::string>& args);
int runMesh(const std::vector<std::string>& args);
int runPlot(const std::vector<std::string>& args);
int runPeaks(const std::vector<std::string>& args);
int runReport(const std::vector<std::string>& args);
int runRun(const std::vector<std::string>& args);
int runSimulate(const std::vector<std::string>& args);
int runSweep(const std::vector<std::string>& args);
int runSystemModes(const std::vector<std::string>& args);
int runTransient(const std::vector<std::string>& args);
int runSelect(const std::vector<std::string>& args);
int runModes(const std::vector<std::string>& args);
int runBuckling(const std::vector<std::string>& args);
int runInspect(const std::vector<std::string>& args);

const std::vector<Command>& commands() {
  static const std::vector<Command> list{
      {"summary", "read a deck, check it and print the model summary", runSummary},
      {"modes", "real modes of a deck (and complex modes, spinning) into the HDF5 modal database",
       runModes},
      {"buckling", "critical factors of a deck's prestress (linear buckling) and their modes",
       runBuckling},
      {"inspect", "tables of a modal database's components and modes", runInspect},
      {"select", "interface participation and mode selection of a component", runSelect},
      {"transient", "full-FE direct transient response (Newmark/HHT) into HDF5", runTransient},
      {"simulate", "coupled rigid + flexible time-domain solve with interaction loads",
       runSimulate},
      {"system-modes", "frequencies or time-zero response of the assembled linear system",
       runSystemModes},
      {"sweep", "a scenario over lists, grids and Monte Carlo draws of its keys: a loads table",
       runSweep},
      {"mesh", "write a generated model (beam, lattice, t-beam, station) as decks", runMesh},
      {"plot", "PNG/SVG time histories of a results file through gnuplot", runPlot},
      {"peaks", "peak |value|, sign and time of each time history of a results file", runPeaks},
      {"report", "one self-contained HTML loads report of a simulate run or a sweep's table",
       runReport},
      {"run", "the whole job of a scenario: modes from decks, simulation, plots and report",
       runRun},
  };
  return list;
}

} // namespace flexdyn::cli
