// flexdyn sweep SWEEP.toml --out DIR: a base scenario run over the cases of its varied keys
// (docs/sweep.md), each case by `flexdyn simulate` in a child process, a table of their peak
// interface loads (CSV, HDF5), the envelope and plots. Under mpirun the cases are spread over
// the ranks and the rows gathered on rank 0, which writes the table.
#include "AtomicOutput.hpp"
#include "CaseCaches.hpp"
#include "CaseProcesses.hpp"
#include "CaseRow.hpp"
#include "InterruptSignals.hpp"
#include "Options.hpp"
#include "OutputLock.hpp"
#include "SweepFolder.hpp"
#include "SweepPlots.hpp"

#include "mpi/comm/MpiRanks.hpp"
#include "solve/CaseScenario.hpp"
#include "solve/ScenarioInputs.hpp"
#include "solve/SweepCases.hpp"
#include "solve/SweepDefinition.hpp"
#include "solve/SweepTableWriter.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>

namespace flexdyn::cli {

namespace fs = std::filesystem;

namespace {

constexpr const char* kUsage =
    "flexdyn sweep SWEEP.toml --out DIR [--jobs N] [--resume] [--fail-on-error] [-q]\n"
    "       mpirun -n N flexdyn sweep SWEEP.toml --out DIR [--jobs K] [--resume]\n\n"
    "Runs the sweep's base scenario over the cases of its parameters (lists, grids, Monte\n"
    "Carlo draws: docs/sweep.md), each case by `flexdyn simulate` in a process of its own\n"
    "(DIR/cases/NNNN/), and writes DIR/sweep.csv, DIR/sweep.h5 (docs/schema.md \"Sweep table\"),\n"
    "DIR/envelope.csv and DIR/plots/. A failed case is recorded with its error and the sweep\n"
    "goes on (exit 0 unless --fail-on-error). Ctrl-C or SIGTERM stops it, keeping the cases\n"
    "done and writing the table; --resume continues it, running only the cases not done.";

/// Progress and the end of each case on stderr.
class Progress {
public:
  Progress(bool quiet, std::string prefix) : quiet_(quiet), prefix_(std::move(prefix)) {}
  void toRun(std::size_t n) { total_ = n; }
  void line(const std::string& text) const {
    if (!quiet_) std::fprintf(stderr, "flexdyn sweep%s: %s\n", prefix_.c_str(), text.c_str());
  }
  void ended(const solve::CaseRow& r, std::size_t running) {
    ++done_;
    if (r.status == solve::CaseStatus::Failed) ++failed_;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    char b[160];
    std::snprintf(b, sizeof b, "case %zu %s (%zu of %zu done, %zu running, %zu failed, %.1f s)",
                  r.index, solve::toString(r.status), done_, total_, running, failed_, s);
    line(b + (r.message.empty() ? std::string() : ": " + r.message));
  }

private:
  bool quiet_;
  std::size_t total_ = 0, done_ = 0, failed_ = 0;
  std::string prefix_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// A failed case's row; its message names files in DIR relative to it (cases/0007/...), so
/// that tables of one sweep in two folders are the same bytes.
solve::CaseRow failedRow(std::size_t index, std::string message, const fs::path& dir) {
  solve::CaseRow row;
  row.index = index;
  row.status = solve::CaseStatus::Failed;
  const std::string prefix = dir.string() + "/";
  for (std::size_t at = message.find(prefix); at != std::string::npos; at = message.find(prefix))
    message.erase(at, prefix.size());
  row.message = std::move(message);
  return row;
}

/// Rank 0's work before any case runs: DIR claimed, every case's scenario written and read,
/// the deck caches built. Returns the rows of the cases that need not run (done before, or
/// invalid now).
std::map<std::size_t, solve::CaseRow> prepare(const solve::SweepDefinition& d,
                                              const std::vector<solve::SweepCase>& cases,
                                              const std::vector<std::string>& texts,
                                              const SweepFolder& folder, bool resume,
                                              const Progress& progress) {
  folder.claim(d, cases.size(), resume);
  std::map<std::size_t, solve::CaseRow> settled;
  std::vector<CaseWithDecks> toRun;
  std::size_t reused = 0;
  std::size_t changed = 0;
  solve::ScenarioInputDigest digest;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::size_t k = cases[i].index;
    std::optional<solve::Scenario> scenario;
    std::string invalid;
    try {
      scenario = solve::parseScenario(texts[i], folder.caseFolder(k) / "scenario.toml");
    } catch (const solve::ScenarioError& e) {
      invalid = e.what();
    }
    const std::string inputs = scenario ? digest(*scenario) : "";
    if (resume && folder.outcome(k, texts[i])) {
      if (folder.inputs(k) == inputs) {
        ++reused;
        continue;
      }
      ++changed;
    }
    folder.writeScenario(k, texts[i], inputs);
    if (scenario)
      toRun.push_back({k, folder.caseFolder(k), texts[i], std::move(*scenario)});
    else
      settled[k] = failedRow(k, invalid, folder.path());
  }
  if (resume)
    progress.line(std::to_string(reused) + " cases done before, kept" +
                  (changed ? "; " + std::to_string(changed) +
                                 " done before with input files that changed since, run again"
                           : ""));
  const fs::path seed = d.scenario.parent_path() / (d.scenario.stem().string() + ".cache.h5");
  prepareCaseCaches(
      toRun, folder.path() / "cache", seed,
      [&](std::size_t k, const std::string& why) { settled[k] = failedRow(k, why, folder.path()); },
      [&](const std::string& line) { progress.line(line.substr(line.find(": ") + 2)); });
  for (auto& [k, row] : settled) folder.record(k, {row.status, row.message});
  return settled;
}

/// The row of a case that ran to an end (or was recorded so): its peaks from its results.
solve::CaseRow finishedRow(const solve::SweepDefinition& d, const SweepFolder& folder,
                           std::size_t index, solve::CaseStatus status, std::string message) {
  solve::CaseRow row = failedRow(index, std::move(message), folder.path());
  row.status = status;
  if (status != solve::CaseStatus::Ok) return row;
  try {
    readCaseRow(folder.caseFolder(index) / "results.h5", d.appendages, d.peaks, row);
  } catch (const std::exception& e) {
    return failedRow(index, e.what(), folder.path());
  }
  return row;
}

std::string caseList(const solve::SweepTableWriter& t, solve::CaseStatus s) {
  std::string list;
  for (const solve::CaseRow& r : t.rows())
    if (r.status == s) list += (list.empty() ? "" : ", ") + std::to_string(r.index);
  return list;
}

} // namespace

int runSweep(const std::vector<std::string>& args) {
  po::options_description desc("options");
  desc.add_options()("sweep", po::value<std::string>(),
                     "sweep file (TOML)")("out", po::value<std::string>(), "output folder DIR")(
      "jobs", po::value<long>(),
      "cases run at once (each a process): default the cores, 1 per rank under mpirun")(
      "resume", po::bool_switch(),
      "continue the sweep in DIR, running only the cases not done (refused if the sweep or its "
      "base scenario changed)")("fail-on-error", po::bool_switch(), "exit 1 when any case failed")(
      "quiet,q", po::bool_switch(), "no progress on stderr");
  po::positional_options_description pos;
  pos.add("sweep", 1);
  po::variables_map vm;
  if (!parseOptions(kUsage, desc, pos, args, vm)) return 0;
  if (!vm.count("sweep")) throw UsageError{"give the sweep file"};
  if (!vm.count("out")) throw UsageError{"the option '--out' is required"};
  if (vm.count("jobs") && vm["jobs"].as<long>() < 1) throw UsageError{"--jobs must be >= 1"};
  const bool resume = vm["resume"].as<bool>(), quiet = vm["quiet"].as<bool>();

  // Under mpirun: MPI through its module, or a clear refusal (every rank would run every case).
  std::optional<mpi::MpiRanks> ranks;
  if (const int n = mpi::launchedRanks(); n > 1) {
    try {
      ranks.emplace();
    } catch (const mpi::MpiUnavailable& e) {
      throw std::runtime_error("started by mpirun on " + std::to_string(n) +
                               " ranks, but cannot use MPI: " + e.what() +
                               "; run flexdyn sweep without mpirun (--jobs N)");
    }
  }
  const int rank = ranks ? ranks->rank() : 0, size = ranks ? ranks->size() : 1;
  const std::size_t jobs = vm.count("jobs") ? static_cast<std::size_t>(vm["jobs"].as<long>())
                           : ranks          ? 1
                                            : availableCores();

  const solve::SweepDefinition d = solve::readSweep(vm["sweep"].as<std::string>());
  const std::vector<solve::SweepCase> cases = solve::sweepCases(d);
  std::vector<std::string> texts;
  for (const solve::SweepCase& c : cases) texts.push_back(solve::caseScenarioText(d, c));
  const SweepFolder folder(fs::absolute(vm["out"].as<std::string>()));
  Progress progress(quiet, size > 1 ? " [rank " + std::to_string(rank) + "]" : "");

  // Rank 0 prepares; the others learn whether it could.
  std::optional<OutputLock> lock; // a second sweep into DIR waits for this one
  std::map<std::size_t, solve::CaseRow> settled;
  std::string failure;
  if (rank == 0) {
    try {
      fs::create_directories(folder.path());
      lock.emplace(folder.path() / "manifest.txt");
      settled = prepare(d, cases, texts, folder, resume, progress);
    } catch (const std::exception& e) {
      failure = e.what();
    }
  }
  if (ranks) failure = ranks->broadcast(failure);
  if (!failure.empty()) throw std::runtime_error(failure);

  // This rank's share: case k on rank (k - 1) mod size; the cases settled or done are rows now.
  std::vector<solve::CaseRow> rows;
  std::vector<CaseJob> toRun;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::size_t k = cases[i].index;
    if (static_cast<int>((k - 1) % static_cast<std::size_t>(size)) != rank) continue;
    if (auto s = settled.find(k); s != settled.end()) {
      rows.push_back(s->second);
    } else if (auto o = folder.outcome(k, texts[i])) {
      rows.push_back(finishedRow(d, folder, k, o->status, o->message));
    } else {
      toRun.push_back({k, folder.path(), folder.caseFolder(k).lexically_relative(folder.path())});
    }
  }
  progress.toRun(toRun.size());
  progress.line(std::to_string(toRun.size()) + " of " + std::to_string(cases.size()) +
                " cases to run, " + std::to_string(jobs) + " at a time");
  // The cases share the cores: each gets its share of BLAS threads, unless the user chose.
  const std::string threads = std::to_string(std::max<std::size_t>(1, availableCores() / jobs));
  setenv("OPENBLAS_NUM_THREADS", threads.c_str(), 0);
  setenv("OMP_NUM_THREADS", threads.c_str(), 0);
  InterruptSignals signals;
  runCases(toRun, jobs, signals.flag(), [&](const CaseExit& e) {
    solve::CaseRow row = finishedRow(d, folder, e.index, e.status, e.message);
    if (row.status != solve::CaseStatus::Interrupted)
      folder.record(row.index, {row.status, row.message});
    progress.ended(row, e.running);
    rows.push_back(std::move(row));
  });
  const bool interrupted = *signals.flag() != 0;

  // The rows on rank 0 (the cases that did not start are not_run), which writes the table.
  if (ranks) {
    const std::string mine = solve::encodeRows(rows);
    ranks->barrier(); // every rank done: what follows times the gather alone
    const auto start = std::chrono::steady_clock::now();
    const std::vector<std::string> all = ranks->gather(mine);
    if (rank != 0) return interrupted ? signals.exitCode() : 0;
    rows.clear();
    std::size_t bytes = 0;
    for (const std::string& b : all) {
      bytes += b.size();
      for (solve::CaseRow& r : solve::decodeRows(b)) rows.push_back(std::move(r));
    }
    char b[160];
    std::snprintf(
        b, sizeof b, "gathered %zu rows (%zu bytes) from %d ranks in %.3f ms", rows.size(), bytes,
        size,
        1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    progress.line(b);
  }
  const solve::SweepTableWriter table(d, cases, std::move(rows));
  std::string command = "flexdyn sweep";
  for (const std::string& s : args) command += " " + s;
  writeTextAtomically(folder.path() / "sweep.csv", table.csv());
  writeTextAtomically(folder.path() / "envelope.csv", table.envelopeCsv());
  writeAtomically(folder.path() / "sweep.h5", [&](const fs::path& tmp) {
    table.writeHdf5(tmp, {"flexdyn " FLEXDYN_VERSION, command});
  });
  std::size_t plots = 0;
  try {
    plots = writeSweepPlots(folder.path() / "sweep.h5", folder.path() / "plots").size();
  } catch (const std::exception& e) { // gnuplot missing or failing: the table stands
    std::fprintf(stderr, "flexdyn sweep: warning: no plots: %s\n", e.what());
  }

  using S = solve::CaseStatus;
  std::fprintf(stderr,
               "flexdyn sweep: %zu cases: %zu ok, %zu failed%s, %zu interrupted, %zu not run; "
               "wrote %s/sweep.csv, sweep.h5, envelope.csv and %zu plots\n",
               cases.size(), table.count(S::Ok), table.count(S::Failed),
               table.count(S::Failed) ? (" (" + caseList(table, S::Failed) + ")").c_str() : "",
               table.count(S::Interrupted), table.count(S::NotRun), folder.path().c_str(), plots);
  for (const solve::CaseRow& r : table.rows())
    if (r.status == S::Failed)
      std::fprintf(stderr, "flexdyn sweep: case %zu failed: %s\n", r.index, r.message.c_str());
  if (table.count(S::Interrupted) + table.count(S::NotRun) > 0) {
    std::fprintf(stderr, "flexdyn sweep: interrupted; --resume runs the %zu cases left\n",
                 table.count(S::Interrupted) + table.count(S::NotRun));
    return interrupted ? signals.exitCode() : 130;
  }
  return vm["fail-on-error"].as<bool>() && table.count(S::Failed) > 0 ? 1 : 0;
}

} // namespace flexdyn::cli
