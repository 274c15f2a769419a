#pragma once
// A control block declared discrete: a digital controller sampling its inputs every T and
// holding its outputs between samples (a zero-order hold at both ends). At sample time t_k the
// inputs u_k are read and held; the outputs y_k = h(t_k, x_k, u_k) are computed and held over
// [t_k, t_k+1). The block's own states integrate x' = f(t, x, u_k) with the held inputs, which
// is the exact zero-order-hold equivalent of its continuous dynamics, and its switching
// functions see the held inputs too, so that a mode changes between samples only through the
// block's own states. The first sample is at t0 (initialize), then at t0 + k T.

#include "control/ControlBlock.hpp"

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexdyn::control {

class SampledBlock : public ControlBlock {
public:
  /// Throws std::invalid_argument for a null block or a period that is not finite and > 0.
  SampledBlock(std::unique_ptr<ControlBlock> block, double period);

  const ControlBlock& block() const { return *block_; }

  int stateCount() const override { return block_->stateCount(); }
  int inputCount() const override { return block_->inputCount(); }
  int outputCount() const override { return block_->outputCount(); }
  int switchCount() const override { return block_->switchCount(); }
  std::vector<std::string> stateNames() const override { return block_->stateNames(); }
  std::vector<std::string> outputNames() const override { return block_->outputNames(); }

  void initialize(double t0, const double* u, double* x) override;
  void derivatives(double t, const double* x, const double* u, double* xdot) const override;
  /// The held outputs (u is not read).
  void outputs(double t, const double* x, const double* u, double* y) const override;
  void switching(double t, const double* x, const double* u, double* g) const override;
  void onEvent(double t, double* x, const double* u, const std::vector<int>& crossed) override;
  double samplePeriod() const override { return period_; }
  void sample(double t, double* x, const double* u) override;
  /// The block's, then the held inputs and outputs.
  int discreteSize() const override;
  void saveDiscrete(double* d) const override;
  void restoreDiscrete(const double* d) override;

private:
  std::unique_ptr<ControlBlock> block_;
  double period_;
  std::vector<double> heldInputs_, heldOutputs_;
};

} // namespace flexdyn::control
