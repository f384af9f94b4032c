// Aerodynamic drag on the vehicles and on the bar, relative to the air
// (docs/model.md, "Drag and wind"). The forms are exactly these (the
// analysis relies on them), with w_air the air's velocity:
//   vehicle j, linear:    F_j = -c_j (v_j - w_air)                 [c_j in N s/m]
//   vehicle j, quadratic: F_j = -c_j |v_j - w_air| (v_j - w_air)   [c_j in N s^2/m^2]
//   bar (crosswise, linear, integrated over its length L, centred on p):
//     F_bar   = -c_b L P (v - w_air),  P = I - n n'
//     tau_bar = -c_b (L^3 / 12) P w = -c_b (L^3 / 12) (w - (n'w) n)
// The plant evaluates them at every RK4 stage (they depend on the state);
// they live in core/model so that the analysis can use them too.
#pragma once

#include <array>

#include "core/model/dynamics.hpp"
#include "core/model/parameters.hpp"
#include "core/model/state.hpp"

namespace barsim {

enum class DragModel {
  kLinear,     ///< F = -c (v - w_air)
  kQuadratic,  ///< F = -c |v - w_air| (v - w_air)
};

struct VehicleDrag {
  double coefficient = 0.0;  ///< c_j [N s/m] (linear) or [N s^2/m^2] (quadratic)
  DragModel model = DragModel::kLinear;
};

struct DragSettings {
  std::array<VehicleDrag, kVehicles> vehicle;
  double bar_per_length = 0.0;  ///< c_b [N s/m per m of bar]
  double bar_length = 0.0;      ///< L [m], the bar's extent, centred on its centre of mass
  bool configured() const {
    return vehicle[0].coefficient > 0.0 || vehicle[1].coefficient > 0.0 || bar_per_length > 0.0;
  }
};

/// The drag on a vehicle moving at velocity v in air moving at air [N].
Vector3 vehicle_drag(const VehicleDrag& drag, const Vector3& v, const Vector3& air);

/// Adds the drag on both vehicles and on the bar at the state x to loads.
void add_drag(const DragSettings& drag, const MechanicalState& x, const Vector3& air, Loads& loads);

/// The loads of the mean wind (gusts left out) on the system at rest in the
/// pose of x_equilibrium: each vehicle's drag at v_j = 0 and the bar's
/// crosswise drag at v = 0, w = 0 (so no torque). Only the drag: no thrust,
/// no gravity. A plant's are steady_wind_loads(settings.drag,
/// settings.wind.mean, x) (PlantSettings, core/sim/plant.hpp).
Loads steady_wind_loads(const DragSettings& drag, const Vector3& mean_wind, const MechanicalState& x_equilibrium);

}  // namespace barsim
