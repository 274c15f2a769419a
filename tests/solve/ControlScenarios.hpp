#pragma once
// Scenario text shared by the control-system tests: the units, a jet's table and a scenario with
// every control section (ControlScenarioTest reads it; ControlCheckpointTest resumes it).
#include <string>

namespace flexdyn::test {

inline const std::string kUnits = R"([units]
length = "ft"
mass = "slug"
time = "s"
force = "lbf"
)";

/// A [[control.reaction_jets.jet]] table (after a blank line).
inline std::string jet(const std::string& point, const std::string& direction,
                       const std::string& thrust, const std::string& axis, int sign) {
  return "\n[[control.reaction_jets.jet]]\npoint = " + point + "\ndirection = " + direction +
         "\nthrust = " + thrust + "\naxis = \"" + axis + "\"\nsign = " + std::to_string(sign) +
         "\n";
}

/// Every section: a rigid station carrying a two-axis wing (database wing.h5), an orbit with an
/// epoch, LVLH hold, jets, a CMG with its own loop, a sun tracker commanding a continuous drive,
/// and an on-off drive on the second axis.
inline const std::string kEvery = kUnits + R"(
[station]
mass = 1.0e4
inertia = [[1.0e6, 0.0, 0.0], [0.0, 1.2e6, 0.0], [0.0, 0.0, 5.0e5]]

[[appendage]]
name = "wing"
database = "wing.h5"
component = "wing"
modes = "all"
attach_point = [0.0, 10.0, 0.0]
orientation = { axis = [0.0, 0.0, 1.0], angle_deg = 90.0 }
hinge_axes = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]

[simulation]
duration = 1.0
output_interval = 0.1

[orbit]
semi_major_axis = 6778137.0
eccentricity = 0.001
inclination_deg = 51.6
raan_deg = 30.0
epoch = "2024-03-20T12:00:00"

[orbit.earth]
j5 = 0.0

[attitude_reference]
mode = "lvlh"

[[control.reaction_jets]]
name = "rcs"
sample_period = 0.5
impulse = false

[[control.reaction_jets.channel]]
axis = "x"
k1 = 2.0
k2 = 0.5
deadband = 0.01
minimum_on_time = 0.2
)" + jet("[0.0, 15.0, 0.0]", "[0.0, 0.0, 1.0]", "100.0", "x", 1) +
                                  jet("[0.0, 15.0, 0.0]", "[0.0, 0.0, -1.0]", "100.0", "x", -1) +
                                  R"(
[[control.cmg]]
name = "cmg"
cmg_loop = true
natural_frequency = 2.0
initial_momentum = [0.0, 10.0, 0.0]

[[control.cmg.channel]]
axis = "y"
gain = 0.01
lead_time = 10.0
lag_time = 1.0
torque_limit = 1000.0

[[control.sun_tracker]]
name = "tracker"
appendage = "wing"
array_normal = [0.0, 0.0, 2.0]

[[control.array_drive]]
name = "orbit_adjust"
appendage = "wing"
type = "continuous"
sun_tracker = "tracker"
A = 100.0
K_B = 10.0
T_F = 0.5
T_M = 0.1
G = 10.0
K_G = 10.0
torque_limit = 500.0

[[control.array_drive]]
name = "seasonal"
appendage = "wing"
axis = 2
type = "on_off"
command_deg = 3.0
K_M = 200.0
K_F = 50.0
theta_eps_deg = 1.0
)";

} // namespace flexdyn::test
