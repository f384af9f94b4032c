// Linear and quadratic drag on the vehicles and crosswise linear drag on the
// bar, integrated along its length (docs/model.md, "Drag and wind"); no
// equation of the papers, whose system moves in still air without drag.

#include "core/model/drag.hpp"

namespace barsim {

Vector3 vehicle_drag(const VehicleDrag& drag, const Vector3& v, const Vector3& air) {
  const Vector3 relative = v - air;
  if (drag.model == DragModel::kQuadratic) return -drag.coefficient * relative.norm() * relative;
  return -drag.coefficient * relative;
}

void add_drag(const DragSettings& drag, const MechanicalState& x, const Vector3& air, Loads& loads) {
  for (int j = 0; j < kVehicles; ++j) {
    if (drag.vehicle[j].coefficient > 0.0) loads.vehicle_force[j] += vehicle_drag(drag.vehicle[j], x.v_vehicle(j), air);
  }
  if (!(drag.bar_per_length > 0.0)) return;
  // The bar's point at s along n moves at v + s w x n; the crosswise part
  // P (v + s w x n - w_air), integrated over s in [-L/2, L/2], gives
  // L P (v - w_air); its moment, n x (...) s integrated, gives (L^3/12) P w.
  const Vector3 n = x.n();
  const double L = drag.bar_length;
  const Vector3 relative = x.v() - air;
  const Vector3 w = x.w();
  loads.bar_force -= drag.bar_per_length * L * (relative - n.dot(relative) * n);
  loads.bar_torque -= drag.bar_per_length * L * L * L / 12.0 * (w - n.dot(w) * n);
}

Loads steady_wind_loads(const DragSettings& drag, const Vector3& mean_wind, const MechanicalState& x_equilibrium) {
  MechanicalState at_rest = x_equilibrium;
  at_rest.v().setZero();
  at_rest.w().setZero();
  for (int j = 0; j < kVehicles; ++j) at_rest.v_vehicle(j).setZero();
  Loads loads;
  add_drag(drag, at_rest, mean_wind, loads);
  return loads;
}

}  // namespace barsim
