// The vertical integrators at the closed-loop equilibrium (companion eq. 51
// with the sign of errata E3; errata E4 unsaturated), the slope of the integral
// saturation there (companion eq. 53, Remark 14) and its compensation in the
// designed gains.

#include "core/control/integral_equilibrium.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "core/control/gain_design.hpp"
#include "core/control/saturation.hpp"
#include "core/model/equilibrium.hpp"

namespace barsim {

namespace {

double missing_acceleration(const Model& model, const ControllerParameters& c, int j) {
  return missing_acceleration(model, j, c.bar_mass_estimate, c.vehicle_mass_estimate);
}

}  // namespace

double missing_acceleration(const Model& model, int j, double bar_mass_estimate, double vehicle_mass_estimate) {
  const double u_hat = hover_input(model, j, bar_mass_estimate, vehicle_mass_estimate)(2);
  return (u_hat - equilibrium_input(model, j)(2)) / model.m_vehicle(j);
}

std::array<double, 2> equilibrium_integrators(const Model& model, const std::array<ControllerParameters, 2>& c) {
  std::array<double, 2> xi{};
  for (int j = 0; j < 2; ++j) {
    const double needed = missing_acceleration(model, c[j], j);
    if (c[j].gains.ki_z == 0.0) {
      if (needed != 0.0) {
        throw std::invalid_argument(
            fmt::format("vehicle {}: ki_z = 0 but the feedforward misses the weight by {} m/s^2; expected ki_z != 0",
                        j + 1, needed));
      }
      continue;
    }
    try {
      xi[j] = saturate_inverse(c[j].saturation.integral, needed) / c[j].gains.ki_z;
    } catch (const std::domain_error&) {
      throw std::invalid_argument(
          fmt::format("vehicle {}: integral saturation sigma_i,z = {} m/s^2 cannot supply the missing {} m/s^2 of the "
                      "feedforward; expected sigma_i,z > {} (companion, after eq. 50)",
                      j + 1, c[j].saturation.integral, std::abs(needed), std::abs(needed)));
    }
  }
  return xi;
}

std::array<double, 2> integral_saturation_slopes(const Model& model, const std::array<ControllerParameters, 2>& c) {
  std::array<double, 2> alpha{};
  for (int j = 0; j < 2; ++j) {
    const double sigma = c[j].saturation.integral;
    const double needed = missing_acceleration(model, c[j], j);
    alpha[j] = std::abs(needed) < sigma ? saturation_slope(sigma, saturate_inverse(sigma, needed)) : 0.0;
  }
  return alpha;
}

void compensate_integral_saturation(const Model& model, std::array<ControllerParameters, 2>& c) {
  const std::array<double, 2> alpha = integral_saturation_slopes(model, c);
  for (int j = 0; j < 2; ++j) {
    if (alpha[j] > 0.0) c[j].gains.ki_z /= alpha[j];
  }
}

std::array<ControllerParameters, 2> designed_controllers(const Model& model, const BaseGains& base,
                                                         const SaturationLimits& saturation, double bar_mass_estimate,
                                                         const std::array<double, 2>& vehicle_mass_estimates,
                                                         const std::array<bool, 2>& fully_actuated) {
  BaseGains ideal = base;
  ideal.k_r = kIdealAttitudeGain;
  const VehicleGainsPair gains = design_gains(model, base);
  const VehicleGainsPair ideal_gains = design_gains(model, ideal);
  std::array<ControllerParameters, 2> c;
  for (size_t j = 0; j < 2; ++j) {
    const VehicleGains& g = fully_actuated[j] ? ideal_gains[j] : gains[j];
    c[j] = ControllerParameters{g, saturation, bar_mass_estimate, vehicle_mass_estimates[j]};
  }
  compensate_integral_saturation(model, c);
  return c;
}

}  // namespace barsim
