#pragma once
// A summary listing in the manner of the report's Figure 6 ("Solar array space station dynamic
// interaction analysis"): at a chosen interval, the attitude (Euler 3-2-1 angles and
// quaternion, hinge angles), body and hinge rates, position, velocity and acceleration, the
// modal response (ETA, ETADOT, ETADDOT of every mode), applied forces and torques, interaction
// forces and torques at each interface (both methods, station axes), the control systems'
// torque on the station (CONTROL SYSTEM TORQUE, with [control]) and the hinge torques of each
// hinged appendage (DRIVER CONTROL TORQUE: histories, drives, held hinges). A
// spinning station's (artificial G) lists its attitude, rates (and their departure from the
// spin), position, velocity, acceleration, every pair's Z1, Z2, forces and interaction loads.

#include "solve/Simulation.hpp"
#include "solve/SimulationSetup.hpp"

#include <ostream>

namespace flexdyn::solve {

/// Whether the listing has a block at output time t: t = 0, and every multiple of `interval`
/// (within half an output interval).
bool summaryListed(const SimulationOptions& o, double t, double interval);

/// Writes a block for every output of r that summaryListed says (r may hold only those).
void writeSummaryListing(std::ostream& out, const SimulationSetup& setup, const SimulationResult& r,
                         double interval);

} // namespace flexdyn::solve
