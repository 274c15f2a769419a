#include "synth/DatabaseVerifier.hpp"

#include "synth/ConsistencyChecks.hpp"
#include "synth/ModalDatabase.hpp"
#include "synth/detail/Hdf5.hpp"

#include <cstdio>
#include <stdexcept>

namespace flexdyn::synth {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

/// "object: message" of a database error, without the HDF5 stack.
std::string problem(const DatabaseError& e) {
  return (e.object().empty() ? "" : e.object() + ": ") + e.message();
}

/// A measured worst value against its tolerance; `where` names the modes or entry.
VerifyCheck measure(const std::string& component, const std::string& check, const Worst& w,
                    double tolerance, const std::string& where) {
  return {component, check, number(w.value) + (w.first >= 0 ? " (" + where + ")" : ""),
          number(tolerance), w.value <= tolerance};
}

std::string mode(const Worst& w) {
  return "mode " + std::to_string(w.first);
}

std::string checksumCheck(const std::filesystem::path& path, const std::string& name, bool& ok) {
  using namespace detail;
  const QuietErrors quiet;
  try {
    const Object root = openReadOnly(path.string());
    const ChecksumSurvey s = verifyChecksums(openChild(openChild(root, "components"), name));
    ok = true;
    return std::to_string(s.checksummed) + " datasets with Fletcher32 intact, " +
           std::to_string(s.plain) + " without a checksum";
  } catch (const DatabaseError& e) {
    ok = false;
    return problem(e);
  }
}

void verifyComponent(const ModalDatabase& db, const std::string& name,
                     std::vector<VerifyCheck>& out) {
  ComponentModes c;
  try {
    c = db.readComponent(name);
  } catch (const DatabaseError& e) {
    out.push_back({name, "read: datasets, shapes, dtypes, finite values, dofs/nodes", problem(e),
                   "-", false});
    return;
  }
  out.push_back(
      {name, "read: datasets, shapes, dtypes, finite values, dofs/nodes",
       std::to_string(c.dofs.size()) + " DOFs, " + std::to_string(c.frequencyHz.size()) + " modes",
       "-", true});
  const Worst asym = massAsymmetry(c.mass);
  out.push_back(
      measure(name, "mass symmetry max|M_ij - M_ji| / max|M|", asym, Tolerances::massSymmetry,
              "M[" + std::to_string(asym.first) + ", " + std::to_string(asym.second) + "]"));
  bool intact = false;
  const std::string sums = checksumCheck(db.path(), name, intact);
  out.push_back({name, "checksums (every dataset read back)", sums, "-", intact});

  const ModalMassMeasures m = modalMassMeasures(c);
  if (m.nonPositiveMode >= 0) {
    out.push_back({name, "generalized mass phi^T M phi > 0",
                   "mode " + std::to_string(m.nonPositiveMode) + " has phi^T M phi <= 0", "-",
                   false});
  } else {
    out.push_back(measure(name, "generalized_mass against phi_i^T M phi_i (relative)",
                          m.generalizedMass, Tolerances::generalizedMass, mode(m.generalizedMass)));
    out.push_back(measure(name, "M-orthogonality max|phi_i^T M phi_j| / sqrt(g_i g_j)",
                          m.orthogonality, Tolerances::orthogonality,
                          "modes " + std::to_string(m.orthogonality.first) + ", " +
                              std::to_string(m.orthogonality.second)));
    if (c.normalization.empty())
      out.push_back({name, "normalization", "none stated, not checked", "-", true});
    else
      out.push_back(measure(name, "normalization " + c.normalization, m.normalization,
                            Tolerances::normalization, mode(m.normalization)));
  }
  try {
    const double e = rigidPropertiesError(c);
    out.push_back(measure(name, "rigid/ mass, cg, inertia against the mass matrix (relative)",
                          {e, -1, -1}, Tolerances::rigidProperties, ""));
  } catch (const std::invalid_argument& e) {
    out.push_back({name, "rigid/ mass, cg, inertia against the mass matrix", e.what(), "-", false});
  }
}

} // namespace

std::vector<VerifyCheck> verifyDatabase(const std::filesystem::path& path) {
  std::vector<VerifyCheck> out;
  const std::string fileCheck = "format, schema_version, units";
  try {
    const ModalDatabase db = ModalDatabase::open(path);
    out.push_back({"", fileCheck,
                   std::string(ModalDatabase::kFormat) + ", version within 1.." +
                       std::to_string(ModalDatabase::kSchemaVersion),
                   "-", true});
    for (const std::string& name : db.listComponents()) verifyComponent(db, name, out);
  } catch (const DatabaseError& e) {
    out.push_back({"", fileCheck, problem(e), "-", false});
  }
  return out;
}

} // namespace flexdyn::synth
