#pragma once
// Fixed-step classical Runge-Kutta with exact event location for the control tests' closed
// loops (a control::ControlBlock wired to a plant). A System provides
//   int size() const;  int switchCount() const;
//   void derivatives(double t, const double* y, double* ydot) const;
//   void switching(double t, const double* y, double* g) const;
//   void onEvent(double t, double* y, const std::vector<int>& crossed);
// A switching function crosses when it goes from > 0 to <= 0 (crossed = -1) or from < 0 to
// >= 0 (+1) over a step; one starting at exactly 0 (just after an event) does not cross. The
// earliest crossing in a step is bracketed by bisection on the length of a single RK4 step from
// the step's start, down to round-off in t; the state is taken at the far side of the bracket
// (past the crossing), onEvent is called there and the switching functions re-read as the new
// reference. Events closer together than a step are found in order; two crossings of one
// function within a step are not (keep the step small against the modes' durations).
#include "control/ControlBlock.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace flexdyn::test {

struct HybridEvent {
  double t = 0;
  std::vector<int> crossed; ///< per switching function: +1 rising, -1 falling, 0
};

/// One RK4 step of length h from (t, y) into out (k1..k4 and tmp are work space of y's size).
template <class System>
void rk4Step(const System& sys, double t, const Eigen::VectorXd& y, double h, Eigen::VectorXd& out,
             Eigen::VectorXd (&k)[5]) {
  sys.derivatives(t, y.data(), k[0].data());
  k[4] = y + 0.5 * h * k[0];
  sys.derivatives(t + 0.5 * h, k[4].data(), k[1].data());
  k[4] = y + 0.5 * h * k[1];
  sys.derivatives(t + 0.5 * h, k[4].data(), k[2].data());
  k[4] = y + h * k[2];
  sys.derivatives(t + h, k[4].data(), k[3].data());
  out = y + h / 6 * (k[0] + 2 * k[1] + 2 * k[2] + k[3]);
}

/// Crossing of g from gOld to gNew: +1, -1 or 0 (see the header comment).
inline int crossing(double gOld, double gNew) {
  if (gOld > 0 && gNew <= 0) return -1;
  if (gOld < 0 && gNew >= 0) return 1;
  return 0;
}

/// Integrates sys from (t0, y) to tEnd with steps h (the last one shortened), locating every
/// event. after(t, y) is called after every step and every event. Returns the events in order.
template <class System, class After>
std::vector<HybridEvent> integrateHybrid(System& sys, double t0, Eigen::VectorXd& y, double tEnd,
                                         double h, After&& after) {
  const Eigen::Index n = y.size();
  const int m = sys.switchCount();
  Eigen::VectorXd k[5] = {Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n),
                          Eigen::VectorXd(n), Eigen::VectorXd(n)};
  Eigen::VectorXd yNew(n);
  std::vector<double> gOld(m), gNew(m);
  std::vector<int> crossed(m);
  std::vector<HybridEvent> events;
  const auto anyCrossed = [&](double t, const Eigen::VectorXd& yy) {
    sys.switching(t, yy.data(), gNew.data());
    bool any = false;
    for (int i = 0; i < m; ++i) {
      crossed[i] = crossing(gOld[i], gNew[i]);
      any = any || crossed[i] != 0;
    }
    return any;
  };

  double t = t0;
  sys.switching(t, y.data(), gOld.data());
  while (t < tEnd) {
    // The last step lands on tEnd (no sliver of a step left by round-off).
    const bool last = tEnd - t <= h * (1 + 1e-9);
    const double step = last ? tEnd - t : h;
    rk4Step(sys, t, y, step, yNew, k);
    if (!anyCrossed(t + step, yNew)) {
      y = yNew;
      t = last ? tEnd : t + step;
      gOld = gNew;
      after(t, y);
      continue;
    }
    // Bracket the earliest crossing: none at lo, one at hi.
    double lo = 0, hi = step;
    const double tol = 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t));
    while (hi - lo > tol) {
      const double mid = 0.5 * (lo + hi);
      rk4Step(sys, t, y, mid, yNew, k);
      if (anyCrossed(t + mid, yNew))
        hi = mid;
      else
        lo = mid;
    }
    rk4Step(sys, t, y, hi, yNew, k);
    anyCrossed(t + hi, yNew);
    y = yNew;
    t += hi;
    sys.onEvent(t, y.data(), crossed);
    events.push_back({t, crossed});
    sys.switching(t, y.data(), gOld.data());
    after(t, y);
  }
  return events;
}

/// A plant driven by one control::ControlBlock, as a System for integrateHybrid: the plant's
/// states z first, the block's states x after them. Plant provides
///   int size() const;
///   void sensors(double t, const double* z, double* u) const;      // the block's inputs
///   void derivatives(double t, const double* z, const double* y, double* zdot) const;
/// (y: the block's outputs). eventStates holds the whole state after every event.
template <class Plant> class ClosedLoop {
public:
  ClosedLoop(const Plant& plant, control::ControlBlock& block)
      : plant_(plant), block_(block), u_(block.inputCount()), y_(block.outputCount()) {}

  int size() const { return plant_.size() + block_.stateCount(); }
  int switchCount() const { return block_.switchCount(); }

  /// The block's states and mode at t0 from the plant part of y (set by the caller).
  void initialize(double t0, Eigen::VectorXd& y) {
    plant_.sensors(t0, y.data(), u_.data());
    block_.initialize(t0, u_.data(), y.data() + plant_.size());
  }
  void derivatives(double t, const double* y, double* ydot) const {
    const double* x = y + plant_.size();
    plant_.sensors(t, y, u_.data());
    block_.outputs(t, x, u_.data(), y_.data());
    plant_.derivatives(t, y, y_.data(), ydot);
    block_.derivatives(t, x, u_.data(), ydot + plant_.size());
  }
  void switching(double t, const double* y, double* g) const {
    plant_.sensors(t, y, u_.data());
    block_.switching(t, y + plant_.size(), u_.data(), g);
  }
  void onEvent(double t, double* y, const std::vector<int>& crossed) {
    plant_.sensors(t, y, u_.data());
    block_.onEvent(t, y + plant_.size(), u_.data(), crossed);
    eventStates.push_back(Eigen::Map<const Eigen::VectorXd>(y, size()));
  }
  /// The block's outputs at (t, y).
  Eigen::VectorXd outputs(double t, const Eigen::VectorXd& y) const {
    plant_.sensors(t, y.data(), u_.data());
    Eigen::VectorXd out(block_.outputCount());
    block_.outputs(t, y.data() + plant_.size(), u_.data(), out.data());
    return out;
  }

  std::vector<Eigen::VectorXd> eventStates;

private:
  const Plant& plant_;
  control::ControlBlock& block_;
  mutable Eigen::VectorXd u_, y_;
};

} // namespace flexdyn::test
