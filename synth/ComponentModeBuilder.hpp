#pragma once
// Deck to component modes: assemble, constrain, solve K phi = w^2 M phi, classify the boundary,
// build and verify rigid-body modes, detect mechanisms, normalise, and fill ComponentModes
// (shapes and mass over every grid's 6 DOFs in basic axes).

#include "eigen/RealModeSolver.hpp"
#include "fem/ConstrainedSystem.hpp"
#include "fem/Model.hpp"
#include "fem/StructuralMatrices.hpp"
#include "synth/ComponentModes.hpp"

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

namespace flexdyn::synth {

/// A structure whose zero-frequency modes outnumber its rigid-body motions, a solver that did
/// not converge, or a mode request the model cannot satisfy.
class ModeExtractionError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

struct ModeExtractionOptions {
  std::string component;      // name in the database
  std::optional<int> nmodes;  // lowest N (rigid-body modes count, as Nastran's ND)
  std::optional<double> fmax; // every mode below f_max [Hz]
  std::optional<std::pair<double, double>> band; // [f1, f2] Hz
  std::optional<int> spcSet;                     // default: the deck's SPC = n
  std::optional<int> mpcSet;                     // default: the deck's MPC = n
  std::optional<int> interfaceGrid;              // clamp this grid: a cantilever component
  std::string normalization = "mass"; // "mass" | "max" | "grid:G,C" (C = 1..6, basic axes)
  double damping = 0.0;               // structural damping g for every mode
  std::optional<Units> units;         // overrides the deck's "$ flexdyn units:" line
  eig::ProgressCallback progress;
  /// Another real-mode engine in place of eig::RealModeSolver (e.g. the SLEPc engine under MPI,
  /// mpi/SlepcModeSolver.hpp), with its contract: the a-set K and M, the request, the options.
  std::function<eig::RealModeResult(const Eigen::SparseMatrix<double>& K,
                                    const Eigen::SparseMatrix<double>& M, const eig::ModeRequest&,
                                    const eig::RealModeOptions&)>
      engine;
};

struct ModeExtractionReport {
  int gDofs = 0, aDofs = 0, autoSpc = 0;
  int rigidBodyMotions = 0;     // rigid motions the constraints allow (6 free-free, 0 cantilever)
  double rigidResidual = 0;     // max ||K d|| / (||K|| ||d||) of the built rigid-body vectors
  int groundedRigidMotions = 0; // rigid motions no SPC removes but springs to ground hold
  double maxBackwardError = 0;
  bool everyMode = false;    // --nmodes reached the DOFs with mass: every finite mode returned
  eig::RealModeResult solve; // the solver's outcome (shapes moved out)
};

/// The mode request: --nmodes, --fmax or --band, else the case control's METHOD (EIGRL).
/// Throws fem::DeckError when there is none.
eig::ModeRequest modeRequest(const fem::Model& model, const ModeExtractionOptions& options);

/// The analysis set the modes are solved on: the options' SPC set, plus the interface grid
/// clamped. Throws fem::DeckError for bad input.
fem::ConstrainedSystem constrainForModes(const fem::Model& model, const fem::StructuralMatrices& g,
                                         const ModeExtractionOptions& options);

/// Throws fem::DeckError for bad input, ModeExtractionError for the cases above.
ComponentModes extractComponentModes(const fem::Model& model, const ModeExtractionOptions& options,
                                     ModeExtractionReport* report = nullptr);
/// The same from matrices already assembled (g) and constrained (a = constrainForModes(...)).
ComponentModes extractComponentModes(const fem::Model& model, const fem::StructuralMatrices& g,
                                     const fem::ConstrainedSystem& a,
                                     const ModeExtractionOptions& options,
                                     ModeExtractionReport* report = nullptr);

} // namespace flexdyn::synth
