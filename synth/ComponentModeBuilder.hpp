#pragma once
// Deck to component modes: assemble, constrain, solve K phi = w^2 M phi, classify the boundary,
// build and verify rigid-body modes, detect mechanisms, normalise, and fill ComponentModes
// (shapes and mass over every grid's 6 DOFs in basic axes).

#include "eigen/RealModeSolver.hpp"
#include "fem/ConstrainedSystem.hpp"
#include "fem/Model.hpp"
#include "fem/StructuralMatrices.hpp"
#include "synth/ComponentModes.hpp"

#include <csignal>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexdyn::synth {

/// A structure whose zero-frequency modes outnumber its rigid-body motions, a solver that did
/// not converge, or a mode request the model cannot satisfy.
class ModeExtractionError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// The extraction was interrupted (ModeExtractionOptions::interrupt) before any elastic mode
/// was verified: there is nothing to keep.
class ModeExtractionInterrupted : public ModeExtractionError {
public:
  using ModeExtractionError::ModeExtractionError;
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
  /// Nonzero (a signal's number) stops the default engine's sweep: the component then holds the
  /// modes verified so far, with status "interrupted" (ComponentModes::statusMessage).
  const volatile std::sig_atomic_t* interrupt = nullptr;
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
  bool everyMode = false; // --nmodes reached the DOFs with mass: every finite mode returned
  /// The first factor's pivot ratio, the rigid-body pivots aside (NaN when it was not an LLᵀ):
  /// about log10(rcond / eps) digits of the lowest eigenvalues are sound.
  double reciprocalCondition = std::numeric_limits<double>::quiet_NaN();
  /// Numerical faults that do not stop the extraction, each naming the quantity, the DOF and
  /// the remedy: extreme stiffness ratios (rcond below kConditionWarning), a near-mechanism.
  std::vector<std::string> warnings;
  eig::RealModeResult solve; // the solver's outcome (shapes moved out)
};

/// An rcond below this leaves fewer than about 3 sound digits in the lowest eigenvalues.
constexpr double kConditionWarning = 1e-13;
/// Elastic modes below a jump of 1/kNearMechanismGap between neighbouring frequencies (and
/// above the zero modes, < 1e-4 of the next) are named near-mechanisms.
constexpr double kNearMechanismGap = 1e-2;

/// The mode request: --nmodes, --fmax or --band, else the case control's METHOD (EIGRL).
/// Throws fem::DeckError when there is none.
eig::ModeRequest modeRequest(const fem::Model& model, const ModeExtractionOptions& options);

/// The analysis set the modes are solved on: the options' SPC set, plus the interface grid
/// clamped. Throws fem::DeckError for bad input.
fem::ConstrainedSystem constrainForModes(const fem::Model& model, const fem::StructuralMatrices& g,
                                         const ModeExtractionOptions& options);

/// Throws fem::DeckError for bad input, ModeExtractionError for the cases above,
/// ModeExtractionInterrupted when stopped with nothing verified.
ComponentModes extractComponentModes(const fem::Model& model, const ModeExtractionOptions& options,
                                     ModeExtractionReport* report = nullptr);
/// The same from matrices already assembled (g) and constrained (a = constrainForModes(...)).
ComponentModes extractComponentModes(const fem::Model& model, const fem::StructuralMatrices& g,
                                     const fem::ConstrainedSystem& a,
                                     const ModeExtractionOptions& options,
                                     ModeExtractionReport* report = nullptr);

} // namespace flexdyn::synth
