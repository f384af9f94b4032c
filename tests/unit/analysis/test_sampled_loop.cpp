#include "core/analysis/sampled_loop.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "core/analysis/eigenvalue_matching.hpp"
#include "core/analysis/stability_report.hpp"
#include "tests/unit/analysis/real_loop.hpp"

namespace barsim {
namespace {

const Scenario& experiment() {
  static const Scenario s = load_scenario(BARSIM_SOURCE_DIR "/scenarios/experiment.toml");
  return s;
}

TEST(SampledLoop, OneStepAgreesWithThePlantAndControllersToFirstOrder) {
  const Scenario& s = experiment();
  const PoseSetpoint& setpoint = s.setpoints[0].setpoint;
  const double h = s.simulation.control_period;
  const SampledLoop loop = sampled_loop(s.model, s.control.vehicles, setpoint, h, s.analysis_lambda);
  const DiscreteLoop d = discrete_loop(loop, 0);
  const SystemState& z_star = loop.equilibrium;
  const double epsilon = 1e-6;
  const Eigen::Matrix<double, 32, 1> delta = test::tangent_direction(s.model, z_star, 7);

  // The real step from z* + epsilon delta, minus the one from z*.
  const auto step_from = [&](const SystemState& z) {
    Plant plant(s.model, s.simulation.plant(), z.mechanical());
    std::array<Vector3, kVehicles> thrust;
    SystemState next;
    for (int j = 0; j < kVehicles; ++j) {
      VehicleController c(s.model, j, s.control.vehicles[j]);
      c.set_setpoint(setpoint);
      c.reset(z.r(j), z.xi(j));
      const VehicleCommand command = c.update(plant.state(), h);
      thrust[j] = command.thrust;
      next.r(j) = command.r_next;
      next.xi(j) = command.xi_next;
    }
    plant.step(with_thrust(Loads{}, thrust));
    next.x.head<24>() = plant.state().x;
    return next.x;
  };
  SystemState perturbed = z_star;
  perturbed.x += epsilon * delta;
  const Eigen::Matrix<double, 32, 1> real = (step_from(perturbed) - step_from(z_star)) / epsilon;

  Eigen::VectorXd s0(d.A.rows());
  for (int k = 0; k < 32; ++k) {
    if (d.row[k] >= 0) s0(d.row[k]) = delta(k);
  }
  const Eigen::VectorXd linear = d.A * s0;
  double worst = 0.0;
  for (int k = 0; k < 32; ++k) {
    if (d.row[k] >= 0) worst = std::max(worst, std::abs(linear(d.row[k]) - real(k)));
  }
  EXPECT_LT(worst, 1e-5 * linear.cwiseAbs().maxCoeff());
  EXPECT_GT((linear - s0).cwiseAbs().maxCoeff(), 1e-3);  // the step moves the state
}

/// The largest relative mismatch between log(mu)/h of the sampled loop and
/// the continuous loop's eigenvalues.
double mismatch_with_continuous(const Scenario& s, double h) {
  const PoseSetpoint& setpoint = s.setpoints[0].setpoint;
  const SampledLoop loop = sampled_loop(s.model, s.control.vehicles, setpoint, h, s.analysis_lambda);
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(discrete_loop(loop, 0).A, false);
  EigenvalueList continuous_from_sampled;
  for (const std::complex<double>& mu : solver.eigenvalues()) continuous_from_sampled.push_back(std::log(mu) / h);
  const EquilibriumStability e = analyze_equilibrium(s.model, s.control.vehicles, setpoint, s.analysis_lambda, false);
  return max_matched_difference(continuous_from_sampled, e.jacobian_eigenvalues);
}

TEST(SampledLoop, ApproachesTheContinuousLoopAsThePeriodShrinks) {
  // mu = exp(h lambda) + O(h^2): log(mu)/h - lambda = O(h).
  const double coarse = mismatch_with_continuous(experiment(), 1e-2);
  const double fine = mismatch_with_continuous(experiment(), 1e-4);
  EXPECT_LT(fine, 2e-3);
  EXPECT_LT(fine, 0.05 * coarse);
}

TEST(SampledLoop, FullyActuatedVehiclesWithoutIntegratorsLeaveTheirOnboardStatesOut) {
  // The companion's system: no r_j, no xi_j in the loop (24 states), and the
  // same convergence to the continuous loop.
  const Scenario s = load_scenario(BARSIM_SOURCE_DIR "/scenarios/symmetric-ideal.toml");
  const SampledLoop loop = sampled_loop(s.model, s.control.vehicles, s.setpoints[0].setpoint, 0.01, s.analysis_lambda);
  EXPECT_EQ(discrete_loop(loop, 0).A.rows(), 24);
  EXPECT_EQ(discrete_loop(loop, 2).A.rows(), 24 + 2 * kMeasuredSignals);
  EXPECT_LT(mismatch_with_continuous(s, 1e-4), 2e-3);
}

TEST(SampledLoop, LatencyAddsTheDelayLine) {
  const Scenario& s = experiment();
  const SampledLoop loop = sampled_loop(s.model, s.control.vehicles, s.setpoints[0].setpoint, 0.01, s.analysis_lambda);
  EXPECT_EQ(discrete_loop(loop, 0).A.rows(), 32);
  EXPECT_EQ(discrete_loop(loop, 3).A.rows(), 32 + 3 * kMeasuredSignals);
  EXPECT_LT(spectral_radius(discrete_loop(loop, 0).A), 1.0);
}

TEST(SampledLoop, RejectsANonPositivePeriodAndANegativeLatency) {
  const Scenario& s = experiment();
  EXPECT_THROW(sampled_loop(s.model, s.control.vehicles, s.setpoints[0].setpoint, 0.0, 10.0), std::invalid_argument);
  const SampledLoop loop = sampled_loop(s.model, s.control.vehicles, s.setpoints[0].setpoint, 0.01, 10.0);
  EXPECT_THROW(discrete_loop(loop, -1), std::invalid_argument);
}

}  // namespace
}  // namespace barsim
