// pd-bridge SCENARIO --vehicle N --domain D [--dds-config FILE]: flies one
// vehicle of a barsim run with a law of its own, hover feedforward plus a PD
// on the vehicle's position, for setpoints without a normal force (with one,
// the cables tilt: docs/bridge.md). The template for a hardware bridge: there,
// update() would send the force (or the attitude and thrust it implies) to
// the autopilot and return what was sent; the kit does the rest of the
// protocol (docs/bridge.md).
#include <barsim/bridge.hpp>

#include <cmath>
#include <map>
#include <memory>
#include <string>

namespace {

using barsim::bridge::Vector;

class PdLaw : public barsim::bridge::Law {
 public:
  explicit PdLaw(const barsim::bridge::Vehicle& vehicle)
      : carried_mass_(vehicle.hover_thrust[2] / vehicle.gravity) {}  // the vehicle and its share of the bar

  barsim::bridge::Command update(const barsim::bridge::State& state, const barsim::bridge::Setpoint& setpoint,
                                 const barsim::bridge::Vehicle& vehicle) override {
    // Where the vehicle hovers when the bar is at the setpoint: p* + d_j n* + l_j e3.
    const double c = std::cos(setpoint.pitch);
    const Vector n{c * std::cos(setpoint.yaw), c * std::sin(setpoint.yaw), std::sin(setpoint.pitch)};
    const std::size_t j = static_cast<std::size_t>(vehicle.id - 1);
    barsim::bridge::Command command;
    for (std::size_t axis = 0; axis < 3; ++axis) {
      const double target =
          setpoint.position[axis] + vehicle.attachment * n[axis] + (axis == 2 ? vehicle.cable_length : 0.0);
      const double error = state.p_vehicle[j][axis] - target;
      command.thrust[axis] = vehicle.hover_thrust[axis] - carried_mass_ * (kP * error + kD * state.v_vehicle[j][axis]);
    }
    return command;  // u, r and the onboard state take their defaults (no integrator)
  }

  // What the run's records say of this law: a position PD and nothing else.
  std::map<std::string, double> parameters() const override {
    return {{"kp_x", kP}, {"kd_x", kD}, {"kp_y", kP}, {"kd_y", kD}, {"kp_z", kP}, {"kd_z", kD}};
  }

 private:
  static constexpr double kP = 2.0;  // [1/s^2]
  static constexpr double kD = 3.0;  // [1/s]
  double carried_mass_;              // [kg]
};

}  // namespace

int main(int argc, char** argv) {
  return barsim::bridge::run_agent(
      argc, argv, "pd-bridge", [](const barsim::bridge::Vehicle& vehicle) { return std::make_unique<PdLaw>(vehicle); });
}
