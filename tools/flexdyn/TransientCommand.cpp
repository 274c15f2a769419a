// flexdyn transient DECK.bdf --load GRID,COMP,SPEC ... --dt DT --duration T --out FE.h5:
// the full-FE direct transient reference (solve/DirectTransient.hpp), streamed to the results
// file as it runs; SIGINT/SIGTERM keep what it has, `--resume FE.h5` continues it.
#include "AtomicOutput.hpp"
#include "DeckInput.hpp"
#include "InterruptSignals.hpp"
#include "Options.hpp"
#include "OutputLock.hpp"

#include "fem/ConstrainedSystem.hpp"
#include "fem/DeckReader.hpp"
#include "fem/StaticPrestress.hpp"
#include "solve/DirectTransient.hpp"
#include "solve/ResultsReader.hpp"
#include "solve/TransientResultsFile.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

namespace flexdyn::cli {

namespace {

int toInt(const std::string& s, const std::string& what) {
  int v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size())
    throw solve::TransientInputError(what + ": '" + s + "' is not an integer");
  return v;
}

/// Comma-separated integers ("1,2,3").
std::vector<int> intList(const std::string& text, const std::string& option) {
  std::vector<int> out;
  size_t pos = 0;
  while (pos <= text.size()) {
    const size_t comma = std::min(text.find(',', pos), text.size());
    out.push_back(toInt(text.substr(pos, comma - pos), option));
    pos = comma + 1;
  }
  return out;
}

/// "GRID,COMP,SPEC" (SPEC in the grammar of solve/ForceHistory.hpp).
solve::NodalLoad parseLoad(const std::string& text) {
  const std::string what = "--load '" + text + "'";
  const size_t c1 = text.find(',');
  const size_t c2 = c1 == std::string::npos ? c1 : text.find(',', c1 + 1);
  if (c2 == std::string::npos)
    throw solve::TransientInputError(what + ": expected GRID,COMPONENT,SPEC");
  solve::NodalLoad load;
  load.grid = toInt(text.substr(0, c1), what + " grid");
  load.component = toInt(text.substr(c1 + 1, c2 - c1 - 1), what + " component");
  if (load.component < 0 || load.component > 6)
    throw solve::TransientInputError(what + ": component must be 1..6 (0: a scalar point)");
  try {
    load.history = solve::ForceHistory::parse(text.substr(c2 + 1), std::filesystem::current_path());
  } catch (const solve::ForceHistoryError& e) {
    throw solve::ForceHistoryError(what + ": " + e.what());
  }
  return load;
}

/// The options of a run; `opt` and `method` receive theirs.
po::options_description transientOptions(solve::TransientOptions& opt, std::string& method) {
  po::options_description desc("options");
  desc.add_options()("deck", po::value<std::string>(), "bulk-data deck")(
      "load", po::value<std::vector<std::string>>()->composing(),
      "GRID,COMP,SPEC: force history SPEC on component COMP (1..6, CD frame) of GRID, or "
      "COMP 0 of a scalar point; "
      "repeatable. SPEC: step:F[@T0], triangle:PEAK:DUR[@T0], half-sine:F:DUR[@T0], "
      "csv:FILE[@T0], joined by '+'")("dt", po::value<double>(&opt.dt), "time step")(
      "duration", po::value<double>(&opt.duration),
      "end time (from t = 0)")("method", po::value<std::string>(&method)->default_value(method),
                               "newmark (beta 1/4, gamma 1/2) | hht")(
      "alpha", po::value<double>(), "HHT alpha in [-1/3, 0] (default -0.05 with --method hht)")(
      "rayleigh", po::value<std::string>(), "A,B: damping C = A M + B K")(
      "spc", po::value<int>(), "SPC set to apply (default: the deck's SPC = n)")(
      "mpc", po::value<int>(),
      "MPC set to apply (default: the deck's MPC = n; an MPCADD set may be given)")(
      "prestress-load", po::value<int>(),
      "add the differential stiffness of a static solve under FORCE/MOMENT/LOAD set SID "
      "(default: the deck's PRESTAT)")("grids", po::value<std::string>(),
                                       "grids to output, e.g. 1,2,3 (default: all)")(
      "elements", po::value<std::string>(), "CBAR/CBEAM to output (default: all)")(
      "output-interval", po::value<double>(&opt.outputInterval)->default_value(0.0),
      "output every this much time, a multiple of dt (default: every step)")(
      "out", po::value<std::string>(),
      "results file (HDF5) to write, streamed as the run goes (with --resume: instead of "
      "replacing RESULTS.h5)")(
      "resume", po::value<std::string>(),
      "continue an interrupted run from the checkpoint in its results file RESULTS.h5; without "
      "DECK the run's deck and options recorded there, else the same as the run's")(
      "checkpoint-interval", po::value<double>()->default_value(0.0),
      "keep a checkpoint of the integrator's state in the results file every this much "
      "simulated time (also one when interrupted), for --resume")("quiet,q", po::bool_switch(),
                                                                  "no progress on stderr");
  return desc;
}

/// The shortest text that reads back as `v`.
std::string exact(double v) {
  char b[32];
  return {b, std::to_chars(b, b + sizeof b, v).ptr};
}

/// The run-defining arguments as one canonical "--name=value" a line (the deck's absolute path
/// first): what `--resume` without a deck runs again, and (without the path) what it must match.
std::vector<std::string> runArguments(const po::variables_map& vm,
                                      const solve::TransientOptions& opt) {
  std::vector<std::string> a{std::filesystem::absolute(vm["deck"].as<std::string>()).string()};
  if (vm.count("load"))
    for (const std::string& l : vm["load"].as<std::vector<std::string>>())
      a.push_back("--load=" + l);
  a.push_back("--dt=" + exact(opt.dt));
  a.push_back("--duration=" + exact(opt.duration));
  a.push_back(std::string("--method=") + solve::toString(opt.method));
  if (opt.method == solve::Integrator::HHT) a.push_back("--alpha=" + exact(opt.alpha));
  if (vm.count("rayleigh"))
    a.push_back("--rayleigh=" + exact(opt.rayleighAlpha) + "," + exact(opt.rayleighBeta));
  for (const char* key : {"spc", "mpc", "prestress-load"})
    if (vm.count(key))
      a.push_back(std::string("--") + key + "=" + std::to_string(vm[key].as<int>()));
  for (const char* key : {"grids", "elements"})
    if (vm.count(key)) a.push_back(std::string("--") + key + "=" + vm[key].as<std::string>());
  a.push_back("--output-interval=" + exact(opt.outputInterval));
  return a;
}

/// FNV-1a over the a-set system (K, K_G, M, B, T: structure and values) that the run integrates.
std::string modelHash(const fem::ConstrainedSystem& a) {
  std::uint64_t h = 14695981039346656037ull;
  const auto mix = [&h](const void* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      h ^= static_cast<const unsigned char*>(p)[i];
      h *= 1099511628211ull;
    }
  };
  for (const Eigen::SparseMatrix<double>* m : {&a.K, &a.KG, &a.M, &a.B, &a.T}) {
    const Eigen::Index dims[2] = {m->rows(), m->cols()};
    mix(dims, sizeof dims);
    for (Eigen::Index k = 0; k < m->outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(*m, k); it; ++it) {
        const Eigen::Index at[2] = {it.row(), it.col()};
        const double v = it.value();
        mix(at, sizeof at);
        mix(&v, sizeof v);
      }
  }
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

/// What a resume must match: the arguments but the deck's path, the a-set size and the model.
std::string resumeKey(const std::vector<std::string>& arguments, const fem::ConstrainedSystem& a) {
  std::string key = "--a-set-dofs=" + std::to_string(a.dofs.size()) + "\n--model=" + modelHash(a);
  for (std::size_t i = 1; i < arguments.size(); ++i) key += "\n" + arguments[i];
  return key;
}

/// "--name=value" lines by name (repeated names joined by "; ").
std::map<std::string, std::string> keyEntries(const std::string& key) {
  std::map<std::string, std::string> m;
  std::istringstream in(key);
  for (std::string line; std::getline(in, line);) {
    const size_t eq = line.find('=');
    std::string& v = m[line.substr(0, eq)];
    v += (v.empty() ? "" : "; ") + (eq == std::string::npos ? "" : line.substr(eq + 1));
  }
  return m;
}

/// Refuses a resume of `file` whose run had another key: names every entry that differs.
void checkResumeKey(const std::filesystem::path& file, const std::string& recorded,
                    const std::string& now) {
  if (recorded == now) return;
  const auto was = keyEntries(recorded), is = keyEntries(now);
  std::string diff;
  for (const auto& [name, value] : was) {
    const auto it = is.find(name);
    const std::string here = it == is.end() ? "(not given)" : it->second;
    if (here != value)
      diff += (diff.empty() ? "" : ", ") + name + " is " + value + " there, " + here + " here";
  }
  for (const auto& [name, value] : is)
    if (!was.count(name)) diff += (diff.empty() ? "" : ", ") + name + " " + value + " is new here";
  if (was.count("--model") && is.count("--model") && was.at("--model") != is.at("--model"))
    diff += " (the deck, or a file it includes, changed)";
  throw std::runtime_error(file.string() + ": cannot resume a different run: " + diff);
}

} // namespace

int runTransient(const std::vector<std::string>& args) {
  solve::TransientOptions opt;
  std::string method = "newmark";
  po::options_description desc = transientOptions(opt, method);
  po::positional_options_description pos;
  pos.add("deck", 1);
  po::variables_map vm;
  const std::string usage =
      "flexdyn transient DECK.bdf --load GRID,COMP,SPEC [--load ...] --dt DT --duration T "
      "--out FE.h5 [--checkpoint-interval T] [options]\n       flexdyn transient --resume FE.h5 "
      "[--out OTHER.h5] [-q]";
  if (!parseOptions(usage, desc, pos, args, vm)) return 0;

  // A resumed run: its checkpoint, and without a deck the run's arguments recorded in the file.
  const bool resume = vm.count("resume") > 0;
  std::optional<solve::TransientState> from;
  std::filesystem::path resumed;
  std::string recordedKey;
  if (resume) {
    resumed = vm["resume"].as<std::string>();
    from = solve::readTransientCheckpoint(resumed);
    const solve::ResultsReader r(resumed);
    const auto key = r.rootAttribute("resume_key"), recorded = r.rootAttribute("arguments");
    if (!key || !recorded)
      throw std::runtime_error(resumed.string() + ": records no run to resume (no resume_key)");
    recordedKey = *key;
    if (!vm.count("deck")) {
      std::vector<std::string> again;
      std::istringstream in(*recorded);
      for (std::string line; std::getline(in, line);) again.push_back(line);
      again.insert(again.end(), args.begin(), args.end());
      opt = {};
      method = "newmark";
      po::options_description recordedOptions = transientOptions(opt, method);
      vm = po::variables_map();
      parseOptions(usage, recordedOptions, pos, again, vm);
    }
  }
  for (const char* required : {"deck", "dt", "duration"})
    if (!vm.count(required))
      throw UsageError{std::string("the option '--") + required + "' is required"};
  if (!resume && !vm.count("out")) throw UsageError{"the option '--out' is required"};
  const double every = vm["checkpoint-interval"].as<double>();
  if (!(every >= 0) || !std::isfinite(every))
    throw UsageError{"--checkpoint-interval must be a time >= 0"};
  opt.checkpointInterval = every;

  if (method == "hht") {
    opt.method = solve::Integrator::HHT;
    opt.alpha = vm.count("alpha") ? vm["alpha"].as<double>() : -0.05;
  } else if (method == "newmark") {
    if (vm.count("alpha")) throw UsageError{"--alpha needs --method hht"};
  } else {
    throw UsageError{"unknown --method '" + method + "' (newmark | hht)"};
  }
  if (vm.count("rayleigh")) {
    const std::string r = vm["rayleigh"].as<std::string>();
    const size_t comma = r.find(',');
    double a = 0, b = 0;
    if (comma == std::string::npos || std::sscanf(r.substr(0, comma).c_str(), "%lf", &a) != 1 ||
        std::sscanf(r.substr(comma + 1).c_str(), "%lf", &b) != 1)
      throw solve::TransientInputError("--rayleigh '" + r + "': expected A,B");
    opt.rayleighAlpha = a;
    opt.rayleighBeta = b;
  }
  if (vm.count("grids")) opt.grids = intList(vm["grids"].as<std::string>(), "--grids");
  if (vm.count("elements")) opt.elements = intList(vm["elements"].as<std::string>(), "--elements");

  std::vector<solve::NodalLoad> loads;
  std::string loadText;
  if (vm.count("load"))
    for (const std::string& l : vm["load"].as<std::vector<std::string>>()) {
      loads.push_back(parseLoad(l));
      loadText += (loadText.empty() ? "" : "; ") + l;
    }
  if (loads.empty()) std::cerr << "flexdyn transient: warning: no --load given (free response)\n";

  const fem::Model model = readCommandDeck(vm["deck"].as<std::string>(), "transient");
  fem::ConstraintOptions copt;
  if (vm.count("spc")) copt.spcSet = vm["spc"].as<int>();
  if (vm.count("mpc")) copt.mpcSet = vm["mpc"].as<int>();
  fem::StructuralMatrices g = fem::assemble(model);
  fem::ConstrainedSystem a = fem::applyConstraints(model, g, copt);
  const std::optional<int> prestressLoad = vm.count("prestress-load")
                                               ? std::optional<int>(vm["prestress-load"].as<int>())
                                               : std::nullopt;
  const std::optional<fem::StaticPrestress> prestress =
      fem::addStaticPrestress(model, prestressLoad, g, a);

  const bool quiet = vm["quiet"].as<bool>();
  if (prestress && !quiet) std::cerr << "flexdyn transient: " << fem::describe(*prestress) << '\n';
  opt.progress = [quiet](const solve::TransientProgress& p) {
    if (quiet || p.steps < 2000) return; // short runs: no progress lines
    std::fprintf(stderr, "flexdyn transient: %3ld%%  step %ld of %ld  t = %g\n",
                 100 * p.step / p.steps, p.step, p.steps, p.time);
  };
  const std::vector<std::string> arguments = runArguments(vm, opt);
  const std::string key = resumeKey(arguments, a);
  if (resume) {
    checkResumeKey(resumed, recordedKey, key);
    opt.resume = &*from;
  }

  // Streamed to the temporary as the run goes; an interrupted or failed run keeps what it has.
  InterruptSignals signals;
  opt.interrupt = signals.flag();
  std::string command = "flexdyn transient";
  for (const std::string& s : args) command += " " + s;
  std::string joined;
  for (const std::string& s : arguments) joined += (joined.empty() ? "" : "\n") + s;
  const solve::TransientRunInfo info{"flexdyn " FLEXDYN_VERSION, loadText, command, joined, key};
  const std::string out = vm.count("out") ? vm["out"].as<std::string>() : resumed.string();
  solve::TransientResult res;
  const OutputLock lock(out); // a second run, or resume, into the same file waits for this one
  writeAtomically(out, [&](const std::filesystem::path& tmp) {
    std::optional<solve::TransientResultsFile> file;
    if (resume) {
      std::filesystem::copy_file(resumed, tmp);
      file.emplace(tmp, *from);
    } else {
      file.emplace(tmp, model, opt, info);
    }
    opt.sink = &*file;
    try { // a --load, --grids or --elements entry the deck lacks: the error names the deck
      res = solve::solveDirectTransient(model, g, a, loads, opt);
    } catch (const solve::TransientInputError& e) {
      throw solve::TransientInputError(model.source + ": " + e.what());
    }
    if (res.status == solve::TransientStatus::FactorizationFailed) // before any output: no file
      throw std::runtime_error(model.source + ": " + res.message);
    file->finish(res);
  });
  if (res.status == solve::TransientStatus::Interrupted) {
    std::fprintf(stderr, "flexdyn transient: %s; wrote %s (status = interrupted)\n",
                 res.message.c_str(), out.c_str());
    return signals.exitCode();
  }
  if (res.status != solve::TransientStatus::Success)
    throw std::runtime_error(model.source + ": " + res.message +
                             "; the results up to then are in " + out + " (status = failed)");
  if (!quiet)
    std::fprintf(stderr,
                 "flexdyn transient: %zu a-set DOFs, %ld steps (%s), factor %.3f s, loop %.3f s; "
                 "wrote %s\n",
                 a.dofs.size(), res.steps, solve::toString(opt.method), res.factorSeconds,
                 res.loopSeconds, out.c_str());
  return 0;
}

} // namespace flexdyn::cli
