// Fuzzes the bulk-data lexer and deck reader (fem/DeckReader.hpp, fem/detail/BulkDataLexer.hpp)
// through a deck file, and the assembly of K, M, K_G (fem/StructuralMatrices.hpp) and the
// constraints (fem/ConstrainedSystem.hpp) of every deck that reads, which must be finite. The input
// is split at the first 0x01 byte: the main deck before it, after it the file inc.bdf beside the
// deck, for `INCLUDE 'inc.bdf'`. Bad input must throw fem::DeckError.
#include "tools/fuzz/FuzzSupport.hpp"

#include "fem/ConstrainedSystem.hpp"
#include "fem/DeckError.hpp"
#include "fem/DeckReader.hpp"
#include "fem/StructuralMatrices.hpp"

namespace {

constexpr size_t kMaxInput = 64 * 1024;
constexpr size_t kMaxPointsToAssemble = 2000; // grids and scalar points

bool finite(const flexdyn::fem::SparseMatrix& m) {
  return m.nonZeros() == 0 || m.coeffs().allFinite();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace flexdyn;
  if (size > kMaxInput) return -1;
  const std::filesystem::path deck = fuzz::writeInputFiles(data, size, "main.bdf", "inc.bdf");
  try {
    const fem::Model model = fem::readDeck(deck.string());
    if (model.grids.size() + model.scalarPoints.size() > kMaxPointsToAssemble) return 0;
    const fem::StructuralMatrices g = fem::assemble(model);
    fuzz::require(finite(g.K) && finite(g.M) && finite(g.KG) && finite(g.B),
                  "assemble gave a non-finite matrix");
    const fem::ConstrainedSystem a = fem::applyConstraints(model, g);
    fuzz::require(finite(a.K) && finite(a.M), "applyConstraints gave a non-finite matrix");
  } catch (const fem::DeckError&) {
  }
  return 0;
}
