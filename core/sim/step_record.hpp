// One sample of a run: what the plant published for step k and what each
// vehicle answered. The in-process loop builds it directly; the distributed
// recorder builds it from the topics. Both write it the same way.
#pragma once

#include <array>
#include <cstdint>

#include "core/control/vehicle_controller.hpp"
#include "core/model/state.hpp"

namespace barsim {

struct StepRecord {
  std::int64_t step = 0;
  double t = 0.0;  ///< k h [s]
  MechanicalState x;
  std::array<VehicleCommand, 2> command;
  std::array<double, 2> tension{};  ///< at t_k under the thrust of the previous step [N]
  double residual = 0.0;            ///< constraint_residual(x)
};

}  // namespace barsim
