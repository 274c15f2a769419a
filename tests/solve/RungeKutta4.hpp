#pragma once
// Fixed-step classical Runge-Kutta for the solver tests (any system with
// derivatives(t, y, ydot) returning solve::EvaluationStatus), with a callback after every step.
#include "solve/CoupledSystem.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace flexdyn::test {

template <class System, class F>
void rungeKutta4(System& sys, Eigen::VectorXd& y, double dt, int steps, F&& after) {
  const Eigen::Index n = y.size();
  Eigen::VectorXd k1(n), k2(n), k3(n), k4(n), tmp(n);
  double t = 0;
  for (int s = 0; s < steps; ++s) {
    ASSERT_EQ(sys.derivatives(t, y.data(), k1.data()), solve::EvaluationStatus::Ok);
    tmp = y + 0.5 * dt * k1;
    ASSERT_EQ(sys.derivatives(t + 0.5 * dt, tmp.data(), k2.data()), solve::EvaluationStatus::Ok);
    tmp = y + 0.5 * dt * k2;
    ASSERT_EQ(sys.derivatives(t + 0.5 * dt, tmp.data(), k3.data()), solve::EvaluationStatus::Ok);
    tmp = y + dt * k3;
    ASSERT_EQ(sys.derivatives(t + dt, tmp.data(), k4.data()), solve::EvaluationStatus::Ok);
    y += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t += dt;
    after(t, y);
  }
}

} // namespace flexdyn::test
