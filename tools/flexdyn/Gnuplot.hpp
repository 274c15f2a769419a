#pragma once
// Line plots of time histories through gnuplot (pngcairo and svg terminals): a data file and a
// script in a work directory, gnuplot run as a child process, its first error line reported.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexdyn::cli {

/// gnuplot is missing or failed.
class GnuplotError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

struct PlotCurve {
  std::string title;
  std::vector<double> y; // one value per sample of the plot's x
};

/// A panel of a figure: its y label and its curves, against the figure's x, and an optional
/// title of its own.
struct PlotPanel {
  std::string ylabel;
  std::vector<PlotCurve> curves;
  std::string title;
};

/// One panel (ylabel, curves) and any further `panels` after it, sharing x: stacked in one
/// column, or filled column by column into `columns` columns.
struct Plot {
  std::string title, xlabel, ylabel;
  const std::vector<double>* x = nullptr;
  std::vector<PlotCurve> curves;
  std::vector<PlotPanel> panels;
  size_t columns = 1;
  bool points = false; // a marker at each sample and no lines (values of separate runs)
};

enum class PlotFormat { Png, Svg };

/// The gnuplot executable on PATH; GnuplotError naming the Debian package if there is none.
std::filesystem::path findGnuplot();

/// A private temporary directory, removed with everything in it on destruction.
class WorkDirectory {
public:
  WorkDirectory();
  ~WorkDirectory();
  WorkDirectory(const WorkDirectory&) = delete;
  WorkDirectory& operator=(const WorkDirectory&) = delete;
  const std::filesystem::path& path() const { return path_; }

private:
  std::filesystem::path path_;
};

/// Renders `plot` to `output` (which gnuplot creates). `stem` names the data and script files
/// in `work`. Throws GnuplotError if gnuplot fails or writes nothing.
void renderPlot(const Plot& plot, PlotFormat format, const std::filesystem::path& output,
                const std::filesystem::path& gnuplot, const std::filesystem::path& work,
                const std::string& stem);

} // namespace flexdyn::cli
