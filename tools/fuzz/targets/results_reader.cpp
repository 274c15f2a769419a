// Fuzzes the results reader (solve/ResultsReader.hpp) with the values and shapes a valid results
// file holds: the fuzz bytes choose datasets (paths, float or integer, rank, dims, raw values,
// /time among them or not) and attributes (units, columns, root units_*, of any type), which
// solve::ResultsWriter writes; the reader then opens the file, lists it and reads every dataset
// and a few paths the bytes name. Raw HDF5 bytes are not fuzzed (HDF5 is not flexdyn's code).
// Bad files must throw solve::ResultsReadError; a float dataset must read back bit for bit.
#include "tools/fuzz/FuzzSupport.hpp"

#include "solve/ResultsFile.hpp"
#include "solve/ResultsReader.hpp"
#include "synth/ModalDatabase.hpp"

#include <array>
#include <cstring>
#include <map>
#include <vector>

namespace {

using flexdyn::fuzz::ByteReader;

constexpr size_t kMaxInput = 4096;
constexpr std::array<const char*, 8> kNames{"time",  "loads", "grids", "array1",
                                            "force", "units", "x y",   "control"};
constexpr std::array<const char*, 6> kAttributes{"units",       "columns",      "units_time",
                                                 "units_force", "units_length", "status"};

std::string path(ByteReader& in) {
  std::string p;
  for (unsigned depth = 1 + in.below(3); depth > 0; --depth)
    p += '/' + std::string(kNames[in.below(kNames.size())]);
  return p;
}

struct Written {
  std::vector<std::uint64_t> dims;
  std::vector<double> values;
};

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace flexdyn;
  if (size > kMaxInput) return -1;
  ByteReader in(data, size);
  const std::filesystem::path file = fuzz::scratchDirectory() / "results.h5";
  std::map<std::string, Written> floats;
  std::vector<std::string> queries;
  try {
    solve::ResultsWriter w(file.string());
    for (int item = 0; item < 12 && !in.empty(); ++item) {
      const unsigned kind = in.below(5);
      if (kind <= 1) { // a dataset, float or integer
        const std::string p = path(in);
        std::vector<std::uint64_t> dims(in.below(4));
        size_t count = 1;
        for (auto& d : dims) count *= (d = in.below(5));
        const std::string units = in.below(2) ? in.string(12) : "";
        if (kind == 0) {
          std::vector<double> v(count);
          for (double& x : v) x = in.rawDouble();
          w.dataset(p, v, dims, units);
          floats[p] = {dims, v};
        } else {
          std::vector<std::int64_t> v(count);
          for (auto& x : v) x = in.rawInt64();
          w.dataset(p, v, dims, units);
        }
      } else if (kind <= 3) { // an attribute of the root or of a dataset or group written
        const std::string p = in.below(2) ? "/" : path(in);
        const std::string name =
            in.below(4) ? kAttributes[in.below(kAttributes.size())] : in.string(8);
        switch (in.below(3)) {
        case 0:
          w.attribute(p, name, in.string(24));
          break;
        case 1:
          w.attribute(p, name, in.rawDouble());
          break;
        default:
          w.attribute(p, name, in.rawInt64());
        }
      } else {
        queries.push_back(in.below(2) ? path(in) : in.string(16));
      }
    }
    w.save(file);
  } catch (const synth::DatabaseError&) { // the writer refused: a name taken, a bad name
    return 0;
  } catch (const std::invalid_argument&) {
    return 0;
  }

  try {
    const solve::ResultsReader r(file);
    fuzz::require(!r.time().empty(), "an empty /time was accepted");
    r.timeUnits();
    for (const char* name : kAttributes) r.rootAttribute(name);
    for (const std::string& g : {std::string("/"), std::string("/loads")}) r.groups(g);
    for (const std::string& q : queries) {
      r.groups(q);
      r.datasets(q);
      if (r.hasDataset(q)) try {
          r.read(q);
        } catch (const solve::ResultsReadError&) {
        }
    }
    for (const std::string& p : r.datasets()) {
      try {
        const solve::ResultsSeries s = r.read(p);
        if (const auto it = floats.find(p); it != floats.end()) {
          fuzz::require(s.dims == it->second.dims, "dims read back otherwise");
          fuzz::require(sameBits(s.values, it->second.values), "values read back otherwise");
        }
      } catch (const solve::ResultsReadError&) {
        fuzz::require(!floats.count(p), "a float dataset written was refused");
      }
    }
  } catch (const solve::ResultsReadError&) {
  }
  return 0;
}
