// A small scenario's world and gains as text (two unequal vehicles, the
// paper's base gains), for the tests that add their own [simulation] and
// timeline to it.
#pragma once

#include <string>

namespace barsim::test {

inline std::string small_world_and_gains() {
  return R"([world.bar]
mass = 1.0
inertia = 0.5
[[world.vehicle]]
id = 1
mass = 2.0
cable_length = 1.0
attachment = 0.8
[[world.vehicle]]
id = 2
mass = 2.5
cable_length = 1.2
attachment = -0.8
[control]
kp_x = 1.0
kd_x = 1.5
kp_y = 1.0
kd_y = 1.5
kp_z = 2.0
kd_z = 2.5
ki_z = 0.5
k_r = 4.0
)";
}

}  // namespace barsim::test
