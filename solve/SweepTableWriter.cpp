#include "solve/SweepTableWriter.hpp"

#include "solve/ContentHash.hpp"
#include "solve/ResultsFile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>

namespace flexdyn::solve {

const char* toString(CaseStatus s) {
  switch (s) {
  case CaseStatus::Ok:
    return "ok";
  case CaseStatus::Failed:
    return "failed";
  case CaseStatus::Interrupted:
    return "interrupted";
  case CaseStatus::NotRun:
    return "not_run";
  }
  return "?";
}

std::optional<CaseStatus> caseStatusFromString(std::string_view s) {
  for (CaseStatus c :
       {CaseStatus::Ok, CaseStatus::Failed, CaseStatus::Interrupted, CaseStatus::NotRun})
    if (s == toString(c)) return c;
  return std::nullopt;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class Encoder {
public:
  void size(std::size_t n) { raw(&n, sizeof n); }
  void number(double v) { raw(&v, sizeof v); }
  void text(const std::string& s) {
    size(s.size());
    out += s;
  }
  std::string out;

private:
  void raw(const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); }
};

class Decoder {
public:
  explicit Decoder(std::string_view in) : in_(in) {}
  std::size_t size() {
    std::size_t n = 0;
    raw(&n, sizeof n);
    return n;
  }
  double number() {
    double v = 0;
    raw(&v, sizeof v);
    return v;
  }
  std::string text() {
    const std::size_t n = size();
    if (n > in_.size() - at_) throw std::invalid_argument("sweep rows: truncated text");
    std::string s(in_.substr(at_, n));
    at_ += n;
    return s;
  }
  bool done() const { return at_ == in_.size(); }

private:
  void raw(void* p, std::size_t n) {
    if (n > in_.size() - at_) throw std::invalid_argument("sweep rows: truncated");
    std::memcpy(p, in_.data() + at_, n);
    at_ += n;
  }
  std::string_view in_;
  std::size_t at_ = 0;
};

/// %.17g: reads back exactly; the same number gives the same bytes.
std::string g17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string withUnits(const std::string& name, const std::string& units) {
  return name + " [" + units + "]";
}

/// "/loads/a/modal_acceleration/force" -> "loads.a.modal_acceleration.force".
std::string dotted(const std::string& path) {
  std::string s = path.substr(path.find_first_not_of('/'));
  std::replace(s.begin(), s.end(), '/', '.');
  return s;
}

std::string joined(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

} // namespace

std::string encodeRows(const std::vector<CaseRow>& rows) {
  Encoder e;
  e.size(rows.size());
  for (const CaseRow& r : rows) {
    e.size(r.index);
    e.size(static_cast<std::size_t>(r.status));
    e.text(r.message);
    e.number(r.attitudeError);
    e.number(r.attitudeTime);
    e.text(r.attitudeSource);
    e.size(r.peaks.size());
    for (const CasePeak& p : r.peaks) {
      e.text(p.path);
      e.text(p.column);
      e.text(p.units);
      e.number(p.peak);
      e.number(p.value);
      e.number(p.time);
    }
  }
  return e.out;
}

std::vector<CaseRow> decodeRows(std::string_view bytes) {
  Decoder d(bytes);
  std::vector<CaseRow> rows(d.size());
  for (CaseRow& r : rows) {
    r.index = d.size();
    const std::size_t status = d.size();
    if (status > static_cast<std::size_t>(CaseStatus::NotRun))
      throw std::invalid_argument("sweep rows: bad status");
    r.status = static_cast<CaseStatus>(status);
    r.message = d.text();
    r.attitudeError = d.number();
    r.attitudeTime = d.number();
    r.attitudeSource = d.text();
    r.peaks.resize(d.size());
    for (CasePeak& p : r.peaks) {
      p.path = d.text();
      p.column = d.text();
      p.units = d.text();
      p.peak = d.number();
      p.value = d.number();
      p.time = d.number();
    }
  }
  if (!d.done()) throw std::invalid_argument("sweep rows: trailing bytes");
  return rows;
}

SweepTableWriter::SweepTableWriter(const SweepDefinition& d, const std::vector<SweepCase>& cases,
                                   std::vector<CaseRow> rows)
    : d_(d), cases_(cases) {
  rows_.resize(cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) rows_[i].index = cases[i].index;
  for (CaseRow& r : rows) {
    if (r.index < 1 || r.index > rows_.size())
      throw std::invalid_argument("sweep table: no case " + std::to_string(r.index));
    rows_[r.index - 1] = std::move(r);
  }
  // The datasets in the order the ok cases first name them (lowest case first).
  std::map<std::string, std::size_t> at;
  std::map<std::pair<std::size_t, std::string>, std::size_t> columnAt;
  for (const CaseRow& r : rows_) {
    if (r.status != CaseStatus::Ok) continue;
    for (const CasePeak& p : r.peaks) {
      auto [it, added] = at.emplace(p.path, datasets_.size());
      if (added) datasets_.push_back({p.path, p.units, {}});
      if (columnAt
              .emplace(std::make_pair(it->second, p.column), datasets_[it->second].columns.size())
              .second)
        datasets_[it->second].columns.push_back(p.column);
    }
  }
  byColumn_.resize(rows_.size());
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    byColumn_[i].resize(datasets_.size());
    for (std::size_t k = 0; k < datasets_.size(); ++k)
      byColumn_[i][k].assign(datasets_[k].columns.size(), nullptr);
    if (rows_[i].status != CaseStatus::Ok) continue;
    for (const CasePeak& p : rows_[i].peaks) {
      const std::size_t k = at.at(p.path);
      byColumn_[i][k][columnAt.at({k, p.column})] = &p;
    }
  }
}

std::size_t SweepTableWriter::count(CaseStatus s) const {
  return static_cast<std::size_t>(
      std::count_if(rows_.begin(), rows_.end(), [s](const CaseRow& r) { return r.status == s; }));
}

const CasePeak* SweepTableWriter::peak(std::size_t row, std::size_t d, std::size_t k) const {
  return byColumn_[row][d][k];
}

std::vector<std::vector<std::size_t>> SweepTableWriter::envelope() const {
  std::vector<std::vector<std::size_t>> best(datasets_.size());
  for (std::size_t d = 0; d < datasets_.size(); ++d) {
    best[d].assign(datasets_[d].columns.size(), rows_.size());
    for (std::size_t k = 0; k < datasets_[d].columns.size(); ++k)
      for (std::size_t i = 0; i < rows_.size(); ++i)
        if (const CasePeak* p = peak(i, d, k);
            p && (best[d][k] == rows_.size() || p->peak > peak(best[d][k], d, k)->peak))
          best[d][k] = i;
  }
  return best;
}

std::size_t SweepTableWriter::attitudeEnvelope() const {
  std::size_t best = rows_.size();
  for (std::size_t i = 0; i < rows_.size(); ++i)
    if (rows_[i].status == CaseStatus::Ok && std::isfinite(rows_[i].attitudeError) &&
        (best == rows_.size() || rows_[i].attitudeError > rows_[best].attitudeError))
      best = i;
  return best;
}

std::string SweepTableWriter::csv() const {
  const std::string& tu = d_.units.time;
  std::string out = "case,status,message";
  for (const SweepParameter& p : d_.parameters) out += "," + csvField(withUnits(p.name, p.unit));
  for (const Dataset& ds : datasets_)
    for (const std::string& c : ds.columns) {
      // A signal's one column is named as its dataset (/control/cmg/torque_x): named once.
      const bool named = ds.columns.size() == 1 && c == ds.path.substr(ds.path.rfind('/') + 1);
      const std::string base = dotted(ds.path) + (named ? "" : "." + c);
      out += "," + csvField(withUnits(base + ".peak", ds.units)) + "," +
             csvField(withUnits(base + ".signed", ds.units)) + "," +
             csvField(withUnits(base + ".time", tu));
    }
  out += ",attitude_error.peak [rad]," + withUnits("attitude_error.time", tu) + "\n";
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    const CaseRow& r = rows_[i];
    out += std::to_string(r.index) + "," + toString(r.status) + "," + csvField(r.message);
    for (double v : cases_[i].inputs) out += "," + g17(v);
    for (std::size_t d = 0; d < datasets_.size(); ++d)
      for (std::size_t k = 0; k < datasets_[d].columns.size(); ++k) {
        const CasePeak* p = peak(i, d, k);
        out += p ? "," + g17(p->peak) + "," + g17(p->value) + "," + g17(p->time) : ",,,";
      }
    const bool att = r.status == CaseStatus::Ok && std::isfinite(r.attitudeError);
    out += att ? "," + g17(r.attitudeError) + "," + g17(r.attitudeTime) : ",,";
    out += "\n";
  }
  return out;
}

std::string SweepTableWriter::envelopeCsv() const {
  std::string out = "quantity,column,peak,signed,time,case,units\n";
  const auto best = envelope();
  for (std::size_t d = 0; d < datasets_.size(); ++d)
    for (std::size_t k = 0; k < datasets_[d].columns.size(); ++k) {
      out += csvField(datasets_[d].path) + "," + csvField(datasets_[d].columns[k]) + ",";
      const std::size_t i = best[d][k];
      if (i < rows_.size()) {
        const CasePeak* p = peak(i, d, k);
        out += g17(p->peak) + "," + g17(p->value) + "," + g17(p->time) + "," +
               std::to_string(rows_[i].index);
      } else {
        out += ",,,";
      }
      out += "," + csvField(datasets_[d].units) + "\n";
    }
  const std::size_t a = attitudeEnvelope();
  out += "attitude_error,angle,";
  out += a < rows_.size() ? g17(rows_[a].attitudeError) + "," + g17(rows_[a].attitudeError) + "," +
                                g17(rows_[a].attitudeTime) + "," + std::to_string(rows_[a].index)
                          : std::string(",,,");
  out += ",rad\n";
  return out;
}

void SweepTableWriter::writeHdf5(const std::filesystem::path& file,
                                 const SweepRunInfo& info) const {
  ResultsWriter w(file.string());
  const std::size_t n = rows_.size();
  const auto u64 = [](std::size_t v) { return static_cast<std::uint64_t>(v); };
  const auto i64 = [](std::size_t v) { return static_cast<std::int64_t>(v); };
  w.attribute("/", "format", std::string("flexdyn-sweep"));
  w.attribute("/", "kind", std::string("sweep"));
  w.attribute("/", "schema_version", std::int64_t{1});
  w.attribute("/", "tool_version", info.toolVersion);
  w.attribute("/", "command", info.command);
  w.attribute("/", "sweep_file", d_.file.string());
  w.attribute("/", "sweep", d_.text);
  w.attribute("/", "scenario_file", d_.scenario.string());
  w.attribute("/", "scenario", d_.scenarioText);
  w.attribute("/", "sweep_hash", fnv1a64(d_.text));
  w.attribute("/", "scenario_hash", fnv1a64(d_.scenarioText));
  w.attribute("/", "units_length", d_.units.length);
  w.attribute("/", "units_mass", d_.units.mass);
  w.attribute("/", "units_time", d_.units.time);
  w.attribute("/", "units_force", d_.units.force);
  const bool complete = count(CaseStatus::Interrupted) + count(CaseStatus::NotRun) == 0;
  w.attribute("/", "status", std::string(complete ? "complete" : "interrupted"));
  w.attribute("/", "cases", i64(n));
  for (CaseStatus s :
       {CaseStatus::Ok, CaseStatus::Failed, CaseStatus::Interrupted, CaseStatus::NotRun})
    w.attribute("/", toString(s), i64(count(s)));
  if (d_.draws > 0) {
    w.attribute("/", "seed", static_cast<std::int64_t>(d_.seed));
    w.attribute("/", "draws", d_.draws);
  }

  std::vector<std::int64_t> index;
  std::vector<std::string> status, message, folder;
  for (const CaseRow& r : rows_) {
    index.push_back(i64(r.index));
    status.emplace_back(toString(r.status));
    message.push_back(r.message);
    char b[32];
    std::snprintf(b, sizeof b, "cases/%04zu", r.index);
    folder.emplace_back(b);
  }
  w.dataset("/cases/index", index, {u64(n)});
  w.dataset("/cases/status", status);
  w.dataset("/cases/message", message);
  w.dataset("/cases/directory", folder);

  std::vector<std::string> names;
  for (std::size_t j = 0; j < d_.parameters.size(); ++j) {
    const SweepParameter& p = d_.parameters[j];
    std::vector<double> v;
    for (const SweepCase& c : cases_) v.push_back(c.inputs[j]);
    const std::string path = "/inputs/" + p.name;
    w.dataset(path, v, {u64(n)}, p.unit);
    w.attribute(path, "key", p.targets.front().key);
    w.attribute(path, "kind", std::string(toString(p.kind)));
    names.push_back(p.name);
  }
  w.attribute("/inputs", "columns", joined(names, " "));

  const std::string& tu = d_.units.time;
  const auto best = envelope();
  std::vector<std::string> paths;
  for (std::size_t d = 0; d < datasets_.size(); ++d) {
    const Dataset& ds = datasets_[d];
    const std::size_t k = ds.columns.size();
    std::vector<double> peak(n * k, kNaN), value(n * k, kNaN), time(n * k, kNaN);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t c = 0; c < k; ++c)
        if (const CasePeak* p = this->peak(i, d, c)) {
          peak[i * k + c] = p->peak;
          value[i * k + c] = p->value;
          time[i * k + c] = p->time;
        }
    std::vector<double> ePeak(k, kNaN), eValue(k, kNaN), eTime(k, kNaN);
    std::vector<std::int64_t> eCase(k, 0);
    for (std::size_t c = 0; c < k; ++c)
      if (best[d][c] < n) {
        const CasePeak* p = this->peak(best[d][c], d, c);
        ePeak[c] = p->peak;
        eValue[c] = p->value;
        eTime[c] = p->time;
        eCase[c] = i64(rows_[best[d][c]].index);
      }
    const std::string columns = joined(ds.columns, " ");
    const auto put = [&](const std::string& at, const std::vector<double>& v,
                         std::vector<std::uint64_t> dims, const std::string& units) {
      w.dataset(at, v, dims, units);
      w.attribute(at, "columns", columns);
    };
    put("/peaks" + ds.path + "/peak", peak, {u64(n), u64(k)}, ds.units);
    put("/peaks" + ds.path + "/signed", value, {u64(n), u64(k)}, ds.units);
    put("/peaks" + ds.path + "/time", time, {u64(n), u64(k)}, tu);
    put("/envelope" + ds.path + "/peak", ePeak, {u64(k)}, ds.units);
    put("/envelope" + ds.path + "/signed", eValue, {u64(k)}, ds.units);
    put("/envelope" + ds.path + "/time", eTime, {u64(k)}, tu);
    w.dataset("/envelope" + ds.path + "/case", eCase, {u64(k)});
    w.attribute("/envelope" + ds.path + "/case", "columns", columns);
    paths.push_back(ds.path);
  }
  if (!paths.empty()) w.attribute("/peaks", "datasets", joined(paths, "\n"));

  std::vector<double> att(n, kNaN), attTime(n, kNaN);
  std::string source;
  for (std::size_t i = 0; i < n; ++i)
    if (rows_[i].status == CaseStatus::Ok && std::isfinite(rows_[i].attitudeError)) {
      att[i] = rows_[i].attitudeError;
      attTime[i] = rows_[i].attitudeTime;
      if (source.empty()) source = rows_[i].attitudeSource;
    }
  w.dataset("/attitude_error/peak", att, {u64(n)}, "rad");
  w.dataset("/attitude_error/time", attTime, {u64(n)}, tu);
  w.attribute("/attitude_error/peak", "source", source);
  const std::size_t a = attitudeEnvelope();
  w.dataset("/envelope/attitude_error/peak", std::vector<double>{a < n ? att[a] : kNaN}, {1},
            "rad");
  w.dataset("/envelope/attitude_error/time", std::vector<double>{a < n ? attTime[a] : kNaN}, {1},
            tu);
  w.dataset("/envelope/attitude_error/case",
            std::vector<std::int64_t>{a < n ? i64(rows_[a].index) : 0}, {1});
  w.save(file);
}

} // namespace flexdyn::solve
