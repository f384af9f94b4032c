// A vehicle's description as its agent publishes it (barsim/vehicle), and
// what the recorder reads from one: whether the vehicle flies barsim's law.
#pragma once

#include <string>

#include "core/control/control_law.hpp"
#include "core/model/parameters.hpp"
#include "core/run/run_summary.hpp"
#include "runtime/protocol/messages.hpp"

namespace barsim::dds {

/// Vehicle index (0-based) of the model as flown with controller c.
VehicleDescription vehicle_description(const Model& model, int index, const ControllerParameters& c,
                                       const std::string& origin);

/// Which law a described vehicle flies: barsim's when the description's
/// gains and mass estimates are the scenario's for it (the summary's xi_j*
/// is computed from those), else its own.
VehicleLaw law_of(const VehicleDescription& d, const ControllerParameters& scenario);

}  // namespace barsim::dds
