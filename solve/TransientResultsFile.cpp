#include "solve/TransientResultsFile.hpp"

#include "solve/ResultsFile.hpp"
#include "solve/ResultsReader.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace flexdyn::solve {

namespace {

std::vector<std::int64_t> toInt64(const std::vector<int>& v) {
  return {v.begin(), v.end()};
}

/// The results file's `status` for a run's.
const char* statusName(TransientStatus s) {
  if (s == TransientStatus::Success) return "complete";
  return s == TransientStatus::Interrupted ? "interrupted" : "failed";
}

/// One streamed dataset: where its values are in an output, and its rows not yet written.
struct Series {
  std::string path;
  std::vector<std::uint64_t> rowShape;
  std::string units;
  const double* (*values)(const TransientOutput&) = nullptr;
  std::size_t count = 1; // values a row
  std::size_t id = 0;    // the growing dataset
  std::vector<double> buffer;
};

} // namespace

struct TransientResultsFile::Impl {
  ResultsWriter w;
  const TransientState* resumed = nullptr; // the checkpoint continued from
  ResultUnits units{fem::Units{}};
  std::int64_t dampers = 0; // CDAMP1-4 in the deck
  std::vector<Series> series;
  std::size_t flushRows = 1, pending = 0;

  Impl(const std::filesystem::path& file, bool append) : w(file.string(), file, append) {}

  void write() {
    for (Series& s : series) w.appendRows(s.id, s.buffer.data(), pending);
    pending = 0;
    w.flush();
  }
};

TransientResultsFile::TransientResultsFile(const std::filesystem::path& file,
                                           const fem::Model& model, const TransientOptions& options,
                                           const TransientRunInfo& info)
    : impl_(std::make_unique<Impl>(file, false)) {
  impl_->units = ResultUnits(model.units);
  impl_->dampers = static_cast<std::int64_t>(model.dampers.size());
  ResultsWriter& w = impl_->w;
  const std::string root = "/";
  w.attribute(root, "format", std::string("flexdyn-results"));
  w.attribute(root, "schema_version", std::int64_t{1});
  w.attribute(root, "kind", std::string("direct-transient"));
  w.attribute(root, "status", std::string("running"));
  w.attribute(root, "tool_version", info.toolVersion);
  w.attribute(root, "deck", model.source);
  w.attribute(root, "method", std::string(toString(options.method)));
  w.attribute(root, "dt", options.dt);
  w.attribute(root, "duration", options.duration);
  w.attribute(root, "output_interval",
              options.outputInterval > 0 ? options.outputInterval : options.dt);
  w.attribute(root, "rayleigh_alpha", options.rayleighAlpha);
  w.attribute(root, "rayleigh_beta", options.rayleighBeta);
  w.attribute(root, "loads", info.loads);
  if (!info.command.empty()) w.attribute(root, "command", info.command);
  if (!info.arguments.empty()) w.attribute(root, "arguments", info.arguments);
  if (!info.resumeKey.empty()) w.attribute(root, "resume_key", info.resumeKey);
  w.attribute(root, "units_length", model.units.length);
  w.attribute(root, "units_mass", model.units.mass);
  w.attribute(root, "units_time", model.units.time);
  w.attribute(root, "units_force", model.units.force);
  w.flush(); // a valid file, "running", from the start
}

TransientResultsFile::TransientResultsFile(const std::filesystem::path& file,
                                           const TransientState& from)
    : impl_(std::make_unique<Impl>(file, true)) {
  impl_->resumed = &from;
  ResultsWriter& w = impl_->w;
  for (const char* stale : {"status_message", "failure_time"}) w.removeRootAttribute(stale);
  w.attribute("/", "status", std::string("running"));
  w.attribute("/", "resumed_at", from.time);
  w.flush();
}

TransientResultsFile::~TransientResultsFile() = default;

void TransientResultsFile::start(const TransientResult& run) {
  Impl& m = *impl_;
  ResultsWriter& w = m.w;
  const ResultUnits& u = m.units;
  const std::uint64_t ng = run.gridIds.size(), np = run.scalarPointIds.size(),
                      ne = run.elementIds.size(), ns = run.spcDofs.size();
  using O = const TransientOutput&;
  const auto add = [&m](std::string path, std::vector<std::uint64_t> shape, std::string units,
                        const double* (*values)(O)) {
    Series s;
    s.path = std::move(path);
    s.rowShape = std::move(shape);
    s.units = std::move(units);
    s.values = values;
    m.series.push_back(std::move(s));
  };
  add("/time", {}, u.time(), [](O o) { return &o.time; });
  add("/grids/displacement", {ng, 6}, u.motion(0), [](O o) { return o.displacement; });
  add("/grids/velocity", {ng, 6}, u.motion(1), [](O o) { return o.velocity; });
  add("/grids/acceleration", {ng, 6}, u.motion(2), [](O o) { return o.acceleration; });
  if (np > 0) { // SPOINTs (extension)
    add("/scalar_points/displacement", {np}, "", [](O o) { return o.scalarDisplacement; });
    add("/scalar_points/velocity", {np}, "", [](O o) { return o.scalarVelocity; });
    add("/scalar_points/acceleration", {np}, "", [](O o) { return o.scalarAcceleration; });
  }
  if (ne > 0)
    add("/elements/forces", {ne, 12}, u.forceAndMoment(), [](O o) { return o.elementForces; });
  if (ns > 0) add("/spc_forces/values", {ns}, u.forceAndMoment(), [](O o) { return o.spcForces; });
  add("/energy/kinetic", {}, u.energy(), [](O o) { return &o.kineticEnergy; });
  add("/energy/strain", {}, u.energy(), [](O o) { return &o.strainEnergy; });

  std::size_t rowBytes = 0;
  for (Series& s : m.series) {
    for (std::uint64_t d : s.rowShape) s.count *= d;
    rowBytes += s.count * sizeof(double);
  }
  m.flushRows = std::clamp<std::size_t>(
      std::min(kBufferBytes / rowBytes, static_cast<std::size_t>(run.totalOutputs)), 1, kFlushRows);
  for (Series& s : m.series) s.buffer.resize(m.flushRows * s.count);

  if (m.resumed) { // the datasets are there: cut them to the checkpoint's outputs
    const auto rows = static_cast<std::size_t>(m.resumed->outputs);
    for (Series& s : m.series) s.id = w.reopenGrowing(s.path, rows);
    w.flush();
    return;
  }
  for (Series& s : m.series) s.id = w.growingDataset(s.path, s.rowShape, m.flushRows, s.units);

  const std::string root = "/";
  w.attribute(root, "newmark_beta", run.beta);
  w.attribute(root, "newmark_gamma", run.gamma);
  w.attribute(root, "hht_alpha", run.alpha);
  if (run.viscousDampers) // C = B + a_R M + b_R K
    w.attribute(root, "viscous_dampers", m.dampers);
  w.attribute(root, "initial_acceleration",
              std::string(run.exactInitialAcceleration ? "exact" : "regularised"));

  w.dataset("/grids/id", toInt64(run.gridIds), {ng});
  w.attribute("/grids", "frame", std::string("CD (each grid's displacement system)"));
  if (np > 0) w.dataset("/scalar_points/id", toInt64(run.scalarPointIds), {np});
  if (ne > 0) {
    w.dataset("/elements/id", toInt64(run.elementIds), {ne});
    w.attribute("/elements/forces", "columns",
                std::string("axial_a shear1_a shear2_a torque_a moment1_a moment2_a "
                            "axial_b shear1_b shear2_b torque_b moment1_b moment2_b"));
    w.attribute("/elements", "frame", std::string("element axes (CBAR/CBEAM x, y, z)"));
    w.attribute("/elements", "sign_convention",
                std::string("section resultants: axial tension +, M1 stretches +y fibres, "
                            "M2 stretches +z fibres, V1 = dM1/dx, V2 = dM2/dx"));
  }
  if (ns > 0) {
    std::vector<std::int64_t> dofs;
    for (const fem::Dof& d : run.spcDofs) {
      dofs.push_back(d.grid);
      dofs.push_back(d.component);
    }
    w.dataset("/spc_forces/dofs", dofs, {ns, 2});
    w.attribute("/spc_forces", "definition",
                std::string("force of the constraint on the structure: (K u + C v + M a - f) "
                            "at the constrained DOF, CD frame"));
  }
  w.flush();
}

void TransientResultsFile::output(const TransientOutput& out) {
  Impl& m = *impl_;
  for (Series& s : m.series)
    if (s.count > 0)
      std::memcpy(s.buffer.data() + m.pending * s.count, s.values(out), s.count * sizeof(double));
  if (++m.pending == m.flushRows) m.write();
}

std::size_t TransientResultsFile::flushRows() const {
  return impl_->flushRows;
}

void TransientResultsFile::checkpoint(const TransientState& state) {
  Impl& m = *impl_;
  m.write();
  const auto n = static_cast<std::uint64_t>(state.u.size());
  std::vector<double> x(4 * n);
  for (std::uint64_t k = 0; k < 4; ++k) {
    const Eigen::VectorXd& from = k == 0 ? state.u : k == 1 ? state.v : k == 2 ? state.a : state.f;
    std::copy(from.data(), from.data() + n, x.data() + k * n);
  }
  m.w.overwrite("/checkpoint/counters",
                {state.time, static_cast<double>(state.step), static_cast<double>(state.outputs)},
                {3});
  m.w.attribute("/checkpoint/counters", "columns", std::string("time step outputs"));
  m.w.overwrite("/checkpoint/state", x, {4, n});
  m.w.attribute("/checkpoint/state", "rows", std::string("u v a f"));
  m.w.flush();
}

void TransientResultsFile::finish(const TransientResult& r) {
  Impl& m = *impl_;
  ResultsWriter& w = m.w;
  m.write();
  w.attribute("/", "steps", static_cast<std::int64_t>(r.steps));
  if (r.status != TransientStatus::Success) {
    w.attribute("/", "status_message", r.message);
    w.attribute("/", "failure_time", r.stopTime);
  } else {
    w.remove("/checkpoint"); // nothing left to resume
  }
  w.attribute("/", "status", std::string(statusName(r.status)));
  w.close();
}

TransientState readTransientCheckpoint(const std::filesystem::path& file) {
  const ResultsReader r(file);
  if (r.rootAttribute("kind").value_or("") != "direct-transient")
    throw ResultsReadError(file.string() +
                           ": not a flexdyn transient results file (kind is not direct-transient)");
  if (r.status() == "complete")
    throw ResultsReadError(file.string() + ": the run is complete: nothing to resume");
  if (!r.hasDataset("/checkpoint/counters") || !r.hasDataset("/checkpoint/state"))
    throw ResultsReadError(file.string() + ": has no checkpoint to resume from (/checkpoint)");
  const ResultsSeries counters = r.read("/checkpoint/counters");
  const ResultsSeries state = r.read("/checkpoint/state");
  if (counters.values.size() != 3 || state.dims.size() != 2 || state.dims[0] != 4)
    throw ResultsReadError(file.string() + ": /checkpoint: counters or state of the wrong shape");
  TransientState s;
  s.time = counters.values[0];
  s.step = static_cast<long>(counters.values[1]);
  s.outputs = static_cast<long>(counters.values[2]);
  const auto n = static_cast<Eigen::Index>(state.dims[1]);
  for (Eigen::Index k = 0; k < 4; ++k)
    (k == 0   ? s.u
     : k == 1 ? s.v
     : k == 2 ? s.a
              : s.f) = Eigen::Map<const Eigen::VectorXd>(state.values.data() + k * n, n);
  if (s.outputs < 1 || static_cast<std::size_t>(s.outputs) > r.time().size() ||
      r.time()[static_cast<std::size_t>(s.outputs) - 1] > s.time)
    throw ResultsReadError(file.string() + ": /checkpoint: " + std::to_string(s.outputs) +
                           " outputs at t = " + std::to_string(s.time) +
                           " are not among the results");
  return s;
}

void writeTransientResults(const std::filesystem::path& file, const fem::Model& model,
                           const TransientOptions& options, const TransientResult& result,
                           const TransientRunInfo& info) {
  if (result.status != TransientStatus::Success)
    throw std::invalid_argument(std::string("refusing to write a failed transient run: ") +
                                result.message);
  TransientResultsFile f(file, model, options, info);
  f.start(result);
  const std::size_t ng = result.gridIds.size() * 6, np = result.scalarPointIds.size(),
                    ne = result.elementIds.size() * 12, ns = result.spcDofs.size();
  for (std::size_t k = 0; k < result.time.size(); ++k)
    f.output({0, result.time[k], result.displacement.data() + k * ng,
              result.velocity.data() + k * ng, result.acceleration.data() + k * ng,
              result.scalarDisplacement.data() + k * np, result.scalarVelocity.data() + k * np,
              result.scalarAcceleration.data() + k * np, result.elementForces.data() + k * ne,
              result.spcForces.data() + k * ns, result.kineticEnergy[k], result.strainEnergy[k]});
  f.finish(result);
}

} // namespace flexdyn::solve
