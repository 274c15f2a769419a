#include "Gnuplot.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <fstream>
#include <spawn.h>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace flexdyn::cli {

namespace fs = std::filesystem;

namespace {

/// A gnuplot single-quoted string: no escapes, '' for a quote.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "''";
    else if (c == '\n')
      q += ' ';
    else
      q += c;
  }
  return q + "'";
}

std::string firstLine(const fs::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t^") == std::string::npos) continue;
    if (line.find("line ") != std::string::npos || line.find("error") != std::string::npos)
      return line;
    if (last.empty()) last = line;
  }
  return last;
}

} // namespace

fs::path findGnuplot() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (dir.empty()) continue;
    const fs::path candidate = fs::path(dir) / "gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0 && fs::is_regular_file(candidate)) return candidate;
  }
  throw GnuplotError("gnuplot not found on PATH (install the Debian package gnuplot-nox)");
}

WorkDirectory::WorkDirectory() {
  std::string tmpl = (fs::temp_directory_path() / "flexdyn-plot-XXXXXX").string();
  if (!::mkdtemp(tmpl.data()))
    throw std::runtime_error("cannot create a temporary directory in " +
                             fs::temp_directory_path().string());
  path_ = tmpl;
}

WorkDirectory::~WorkDirectory() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

void renderPlot(const Plot& plot, PlotFormat format, const fs::path& output,
                const fs::path& gnuplot, const fs::path& work, const std::string& stem) {
  std::vector<PlotPanel> panels;
  if (!plot.curves.empty()) panels.push_back({plot.ylabel, plot.curves, ""});
  panels.insert(panels.end(), plot.panels.begin(), plot.panels.end());
  const fs::path data = work / (stem + ".dat");
  if (!fs::exists(data)) { // one data file serves both formats
    std::ofstream d(data);
    char buf[32];
    for (size_t i = 0; i < plot.x->size(); ++i) {
      std::snprintf(buf, sizeof buf, "%.10g", (*plot.x)[i]);
      d << buf;
      for (const PlotPanel& p : panels)
        for (const PlotCurve& c : p.curves) {
          std::snprintf(buf, sizeof buf, " %.10g", c.y[i]);
          d << buf;
        }
      d << '\n';
    }
    if (!d.flush()) throw std::runtime_error(data.string() + ": cannot write");
  }
  const bool png = format == PlotFormat::Png;
  const fs::path script = work / (stem + (png ? ".png.gp" : ".svg.gp"));
  {
    const size_t n = panels.size(), columns = std::clamp<size_t>(plot.columns, 1, n),
                 rows = (n + columns - 1) / columns;
    const std::string size =
        columns == 1 ? "size 1000," + std::to_string(std::max<size_t>(600, 250 * n))
                     : "size " + std::to_string(640 * columns) + "," + std::to_string(300 * rows);
    std::ofstream g(script);
    g << (png ? "set terminal pngcairo noenhanced " + size + " font 'Sans,10'\n"
              : "set terminal svg noenhanced " + size + " dynamic font 'Sans,10'\n")
      << "set output " << quoted(output.string()) << "\n"
      << (n > 1 ? "set multiplot layout " + std::to_string(rows) + "," + std::to_string(columns) +
                      " columnsfirst title "
                : std::string("set title "))
      << quoted(plot.title) << "\nset grid\nset autoscale xfix\n"
      << (plot.points ? "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n" : "")
      << (plot.points   ? "set key below\n" // not over the markers
          : columns > 1 ? "set key inside right top opaque box\n"
                        : "set key outside right top\n")
      << (n > 1 && columns == 1 ? "set lmargin at screen 0.1\nset rmargin at screen 0.78\n" : "");
    size_t column = 2;
    for (size_t k = 0; k < n; ++k) {
      const bool bottom = k % rows == rows - 1 || k + 1 == n; // of its column
      if (n > 1) g << "set title " << quoted(panels[k].title) << "\n";
      g << "set xlabel " << quoted(bottom ? plot.xlabel : "") << "\nset ylabel "
        << quoted(panels[k].ylabel) << "\nplot ";
      for (size_t c = 0; c < panels[k].curves.size(); ++c, ++column)
        g << (c ? ", " : "") << quoted(data.string()) << " using 1:" << column
          << (plot.points ? " with points pt 7 ps 1.3" : " with lines lw 1.5") << " title "
          << quoted(panels[k].curves[c].title);
      g << "\n";
    }
    if (n > 1) g << "unset multiplot\n";
    g << "unset output\n";
    if (!g.flush()) throw std::runtime_error(script.string() + ": cannot write");
  }
  const fs::path err = work / (stem + ".err");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  const std::string exe = gnuplot.string(), arg = script.string();
  char* argv[] = {const_cast<char*>(exe.c_str()), const_cast<char*>(arg.c_str()), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw GnuplotError("cannot run " + exe);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw GnuplotError("cannot wait for " + exe);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw GnuplotError("gnuplot failed on " + stem + ": " + firstLine(err));
  std::error_code ec;
  if (!fs::is_regular_file(output, ec) || fs::file_size(output, ec) == 0)
    throw GnuplotError("gnuplot wrote no " + std::string(png ? "PNG" : "SVG") + " for " + stem);
}

} // namespace flexdyn::cli
