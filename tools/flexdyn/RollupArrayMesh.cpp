#include "RollupArrayMesh.hpp"

#include "AtomicOutput.hpp"
#include "Options.hpp"

#include "fem/RollupArray.hpp"

#include <iostream>

namespace flexdyn::cli {

int runMeshRollupArray(const std::vector<std::string>& args) {
  fem::RollupArraySpec s;
  po::options_description desc("options (in, lbf, s; docs/models.md)");
  desc.add_options()("kind", po::value<std::string>()->required(),
                     "rollup-array")("out", po::value<std::string>()->required(), "deck to write")(
      "strips", po::value<std::string>()->default_value("string"),
      "string (the report's Figure 26 analogy, CSTRING) | membrane (CQUAD4)")(
      "in-plane", po::value<std::string>()->default_value("as-out-of-plane"),
      "as-out-of-plane (the report's assumption: the tension's stiffness) | elastic "
      "(plane stress; membranes)")("half",
                                   "the half wing y >= 0 with the four symmetry sets SPC 1..4")(
      "artificial-g", "the artificial-G wing: the 4 innermost strips deployed (Figure 29)")(
      "strip-count", po::value<int>(&s.stripsPerWing)->default_value(s.stripsPerWing),
      "strips per wing (even)")("deployed",
                                po::value<int>(&s.deployedStrips)->default_value(s.deployedStrips),
                                "strips deployed, the innermost (0: all)")(
      "strip-elements", po::value<int>(&s.stripElements)->default_value(s.stripElements),
      "elements along each strip")(
      "width-elements", po::value<int>(&s.stripWidthElements)->default_value(s.stripWidthElements),
      "membrane elements across each strip")(
      "boom-elements", po::value<int>(&s.boomElements)->default_value(s.boomElements),
      "CBARs of the boom")("length", po::value<double>(&s.length)->default_value(s.length),
                           "boom and strip length [in]")(
      "half-width", po::value<double>(&s.halfWidth)->default_value(s.halfWidth),
      "support half length [in]")("tension",
                                  po::value<double>(&s.stripTension)->default_value(s.stripTension),
                                  "tension of each strip [lbf]")(
      "spring-rate", po::value<double>(&s.springRate)->default_value(s.springRate),
      "strip root spring [lbf/in]")("strip-weight",
                                    po::value<double>(&s.stripWeight)->default_value(s.stripWeight),
                                    "running weight of a strip [lbf/in]")(
      "strip-ea", po::value<double>(&s.stripEA)->default_value(s.stripEA),
      "axial stiffness of a strip [lbf]")(
      "wire", po::value<std::string>()->default_value("diagonal"),
      "guy wires: diagonal (boom tip to the inner support's extremities) | edge (outer to "
      "inner support extremities)")("wire-tension",
                                    po::value<double>(&s.wireTension)->default_value(s.wireTension),
                                    "guy wire tension [lbf]")(
      "wire-ea", po::value<double>(&s.wireEA)->default_value(s.wireEA), "guy wire EA [lbf]")(
      "boom-gj", po::value<double>(&s.boomTorsion)->default_value(s.boomTorsion),
      "boom torsional rigidity [lbf in^2]")(
      "wing-weight", po::value<double>(&s.wingWeight)->default_value(s.wingWeight),
      "weight of the wing [lbf]");
  po::positional_options_description pos;
  pos.add("kind", 1);
  po::variables_map vm;
  if (!parseOptions("flexdyn mesh rollup-array [options] --out DECK.bdf", desc, pos, args, vm))
    return 0;
  const std::string strips = vm["strips"].as<std::string>();
  if (strips == "membrane")
    s.strips = fem::RollupArraySpec::Strips::Membrane;
  else if (strips != "string")
    throw UsageError{"--strips: '" + strips + "' is not string or membrane"};
  const std::string inPlane = vm["in-plane"].as<std::string>();
  if (inPlane == "elastic")
    s.inPlane = fem::RollupArraySpec::InPlane::Elastic;
  else if (inPlane != "as-out-of-plane")
    throw UsageError{"--in-plane: '" + inPlane + "' is not as-out-of-plane or elastic"};
  const std::string wire = vm["wire"].as<std::string>();
  if (wire == "edge")
    s.wire = fem::RollupArraySpec::Wire::Edge;
  else if (wire != "diagonal")
    throw UsageError{"--wire: '" + wire + "' is not diagonal or edge"};
  if (vm.count("half")) s.extent = fem::RollupArraySpec::Extent::HalfWing;
  if (vm.count("artificial-g")) {
    if (!vm["deployed"].defaulted())
      throw UsageError{"--artificial-g deploys 4 strips: give it or --deployed, not both"};
    s.deployedStrips = 4;
  }
  std::string deck;
  try {
    deck = fem::rollupArrayDeck(s);
  } catch (const std::invalid_argument& e) {
    throw UsageError{e.what()};
  }
  const std::filesystem::path out = vm["out"].as<std::string>();
  writeTextAtomically(out, deck);
  std::cerr << "flexdyn mesh: wrote " << out.string() << '\n';
  return 0;
}

} // namespace flexdyn::cli
