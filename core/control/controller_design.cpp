// Implements the choice between designed (companion eqs. 85, 92a, 98) and
// given gains, and the input bound check of companion eqs. 49-50.
#include "core/control/controller_design.hpp"

#include "core/control/integral_equilibrium.hpp"
#include "core/control/saturation.hpp"
#include "core/model/equilibrium.hpp"

namespace barsim {

std::array<ControllerParameters, kVehicles> controllers_of(const Model& model, const ControllerDesign& d) {
  if (d.mode == GainMode::kDesigned) {
    return designed_controllers(model, d.base, d.saturation, d.bar_mass_estimate, d.vehicle_mass_estimates,
                                d.fully_actuated);
  }
  std::array<ControllerParameters, kVehicles> c;
  for (size_t i = 0; i < kVehicles; ++i) {
    c[i] = ControllerParameters{d.gains[i], d.saturation, d.bar_mass_estimate, d.vehicle_mass_estimates[i]};
  }
  return c;
}

std::optional<InputBoundExcess> input_bound_excess(const Model& model,
                                                   const std::array<ControllerParameters, kVehicles>& c) {
  if (!c[0].saturation.all_finite()) return std::nullopt;
  for (int j = 0; j < kVehicles; ++j) {
    const ControllerParameters& cj = c[static_cast<size_t>(j)];
    const double bound = input_bound(model.m_vehicle(j), model.d(j), cj.gains, cj.saturation);
    const double feedforward = hover_input(model, j, cj.bar_mass_estimate, cj.vehicle_mass_estimate).norm();
    if (!(bound < feedforward)) return InputBoundExcess{j, bound, feedforward};
  }
  return std::nullopt;
}

}  // namespace barsim
