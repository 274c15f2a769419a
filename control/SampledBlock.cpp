#include "control/SampledBlock.hpp"

#include <algorithm>
#include <cmath>

namespace flexdyn::control {

SampledBlock::SampledBlock(std::unique_ptr<ControlBlock> block, double period)
    : block_(std::move(block)), period_(period) {
  if (!block_) throw std::invalid_argument("sampled block: no block");
  if (!(period > 0) || !std::isfinite(period))
    throw std::invalid_argument("sample_period must be finite and > 0");
  heldInputs_.assign(static_cast<std::size_t>(block_->inputCount()), 0.0);
  heldOutputs_.assign(static_cast<std::size_t>(block_->outputCount()), 0.0);
}

void SampledBlock::initialize(double t0, const double* u, double* x) {
  block_->initialize(t0, u, x);
  sample(t0, x, u);
}

void SampledBlock::derivatives(double t, const double* x, const double* /*u*/, double* xdot) const {
  block_->derivatives(t, x, heldInputs_.data(), xdot);
}

void SampledBlock::outputs(double /*t*/, const double* /*x*/, const double* /*u*/,
                           double* y) const {
  std::copy(heldOutputs_.begin(), heldOutputs_.end(), y);
}

void SampledBlock::switching(double t, const double* x, const double* /*u*/, double* g) const {
  block_->switching(t, x, heldInputs_.data(), g);
}

void SampledBlock::onEvent(double t, double* x, const double* /*u*/,
                           const std::vector<int>& crossed) {
  block_->onEvent(t, x, heldInputs_.data(), crossed);
}

void SampledBlock::sample(double t, double* x, const double* u) {
  std::copy(u, u + block_->inputCount(), heldInputs_.begin());
  block_->outputs(t, x, heldInputs_.data(), heldOutputs_.data());
}

int SampledBlock::discreteSize() const {
  return block_->discreteSize() + static_cast<int>(heldInputs_.size() + heldOutputs_.size());
}

void SampledBlock::saveDiscrete(double* d) const {
  block_->saveDiscrete(d);
  d = std::copy(heldInputs_.begin(), heldInputs_.end(), d + block_->discreteSize());
  std::copy(heldOutputs_.begin(), heldOutputs_.end(), d);
}

void SampledBlock::restoreDiscrete(const double* d) {
  block_->restoreDiscrete(d);
  d += block_->discreteSize();
  for (std::size_t i = 0; i < heldInputs_.size() + heldOutputs_.size(); ++i)
    if (!std::isfinite(d[i])) throw DiscreteStateError("saved held sample is not finite");
  std::copy(d, d + heldInputs_.size(), heldInputs_.begin());
  d += heldInputs_.size();
  std::copy(d, d + heldOutputs_.size(), heldOutputs_.begin());
}

} // namespace flexdyn::control
