#include "solve/SweepCases.hpp"

#include "solve/RandomDraws.hpp"

#include <map>
#include <string>

namespace flexdyn::solve {

std::vector<SweepCase> sweepCases(const SweepDefinition& d) {
  constexpr double kMaxCases = 1e7;
  const std::vector<SweepParameter>& ps = d.parameters;
  std::map<std::string, std::size_t> byName;
  for (std::size_t i = 0; i < ps.size(); ++i) byName[ps[i].name] = i;
  std::vector<std::size_t> dims; // the product's dimensions: parameter indices
  double total = d.draws > 0 ? static_cast<double>(d.draws) : 1.0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (!ps[i].drawn() && ps[i].zip.empty()) {
      dims.push_back(i);
      total *= static_cast<double>(ps[i].values.size());
    }
  if (total > kMaxCases)
    throw ScenarioError(ps.front().at, "parameter",
                        "the sweep has " + std::to_string(static_cast<long long>(total)) +
                            " cases, more than 10^7");
  const std::size_t repeats = d.draws > 0 ? static_cast<std::size_t>(d.draws) : 1;
  const std::size_t points = static_cast<std::size_t>(total) / repeats;

  RandomDraws draws(d.seed);
  std::vector<SweepCase> cases;
  cases.reserve(static_cast<std::size_t>(total));
  std::vector<std::size_t> at(ps.size(), 0); // each list parameter's value index
  for (std::size_t point = 0; point < points; ++point) {
    std::size_t rest = point; // mixed-radix digits, the last dimension fastest
    for (std::size_t k = dims.size(); k-- > 0;) {
      const std::size_t n = ps[dims[k]].values.size();
      at[dims[k]] = rest % n;
      rest /= n;
    }
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (!ps[i].zip.empty()) at[i] = at[byName.at(ps[i].zip)];
    for (std::size_t r = 0; r < repeats; ++r) {
      SweepCase c;
      c.index = cases.size() + 1;
      for (std::size_t i = 0; i < ps.size(); ++i) {
        const SweepParameter& p = ps[i];
        switch (p.kind) {
        case ParameterKind::Uniform:
          c.inputs.push_back(draws.uniform(p.low, p.high));
          break;
        case ParameterKind::Normal:
          c.inputs.push_back(draws.normal(p.mean, p.sd));
          break;
        default:
          c.inputs.push_back(p.values[at[i]]);
        }
      }
      cases.push_back(std::move(c));
    }
  }
  return cases;
}

} // namespace flexdyn::solve
