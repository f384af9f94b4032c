// barsim's own law flown through the bridge kit: the scenario's gains,
// integrator and attitude loop (core VehicleController, paper eq. 12 with
// eqs. 6-7), started from the scenario's initial onboard state and resumed
// from the plant's when the agent joins a run in progress.
#pragma once

#include <map>
#include <string>

#include "barsim/bridge.hpp"
#include "core/control/vehicle_controller.hpp"
#include "core/scenario/scenario.hpp"

namespace barsim::agent {

class ReferenceLaw : public bridge::Law {
 public:
  /// Reads the vehicle's scenario file for its gains and initial state.
  explicit ReferenceLaw(const bridge::Vehicle& vehicle);
  bridge::Command update(const bridge::State& state, const bridge::Setpoint& setpoint,
                         const bridge::Vehicle& vehicle) override;
  /// The scenario's gains, estimates and saturations, by their keys.
  std::map<std::string, double> parameters() const override;

 private:
  Scenario scenario_;
  int index_;
  VehicleController controller_;
  std::uint32_t applied_setpoint_ = 0;  ///< the sequence number the controller was last given
};

}  // namespace barsim::agent
