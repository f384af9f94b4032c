// Unit tests for core/sim/actuators: thrust saturation with attitude
// priority, the motor lag's exact step response and impulse, and the plant
// applying them (momentum follows the applied impulse; unlimited actuators
// change nothing, to the bit).
#include "core/sim/actuators.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/model/equilibrium.hpp"
#include "core/sim/plant.hpp"
#include "core/sim/timeline.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::array<ActuatorSettings, kVehicles> both(const ActuatorSettings& s) { return {s, s}; }

Vector3 momentum(const Model& m, const MechanicalState& x) {
  return m.m() * x.v() + m.m_vehicle(0) * x.v_vehicle(0) + m.m_vehicle(1) * x.v_vehicle(1);
}

TEST(Actuators, SaturationKeepsTheDirectionAndClipsTheMagnitude) {
  Actuators a({ActuatorSettings{20.0, 0.0}, ActuatorSettings{}}, 0.01);
  ASSERT_TRUE(a.configured());
  const Vector3 strong(3.0, -4.0, 30.0);  // |.| = 30.4 N > 20 N
  const Vector3 weak(1.0, 2.0, 15.0);
  const std::array<Vector3, kVehicles> applied = a.apply({strong, strong});
  EXPECT_NEAR(applied[0].norm(), 20.0, 1e-13);
  EXPECT_LT(applied[0].normalized().cross(strong.normalized()).norm(), 1e-15);
  EXPECT_GT(applied[0].dot(strong), 0.0);
  EXPECT_EQ(applied[1], strong) << "vehicle 2 has no limit";
  const std::array<Vector3, kVehicles> below = a.apply({weak, weak});
  EXPECT_EQ(below[0], weak) << "below the bound the command is applied unchanged, to the bit";
}

TEST(Actuators, TheLagFollowsTheExactStepResponseAtTheStepBoundariesWithTheExactImpulse) {
  const double h = 0.01, tau = 0.045, f0 = 10.0, f_sat = 26.0;
  Actuators a(both(ActuatorSettings{kInf, tau}), h);
  const Vector3 r = Vector3(0.1, -0.2, 1.0).normalized();
  // The first step starts at its own f_sat: no start-up transient.
  EXPECT_NEAR(a.apply({f0 * r, f0 * r})[0].norm(), f0, 1e-13);
  EXPECT_NEAR(a.thrust_magnitude(0), f0, 1e-13);
  double impulse = 0.0;
  for (int k = 1; k <= 60; ++k) {
    const Vector3 applied = a.apply({f_sat * r, 5.0 * r})[0];
    EXPECT_LT(applied.normalized().cross(r).norm(), 1e-15);
    impulse += applied.norm() * h;
    const double t = k * h;
    const double f = f_sat + (f0 - f_sat) * std::exp(-t / tau);
    EXPECT_NEAR(a.thrust_magnitude(0), f, 1e-12) << "step " << k;
    // The integral of f_sat + (f0 - f_sat) exp(-t/tau) over [0, t].
    const double exact = f_sat * t + (f0 - f_sat) * tau * (1.0 - std::exp(-t / tau));
    EXPECT_NEAR(impulse, exact, 1e-12) << "step " << k;
  }
  EXPECT_NEAR(a.thrust_magnitude(1), 5.0 + (f0 - 5.0) * std::exp(-0.6 / tau), 1e-12) << "vehicle 2 settles down";
}

TEST(Actuators, TheLagSettlesAtTheBoundNotAtTheCommand) {
  Actuators a(both(ActuatorSettings{30.0, 0.05}), 0.01);
  a.apply({20.0 * kE3, 20.0 * kE3});
  for (int k = 0; k < 500; ++k) a.apply({50.0 * kE3, 0.0 * kE3});
  EXPECT_NEAR(a.thrust_magnitude(0), 30.0, 1e-9);
  EXPECT_NEAR(a.thrust_magnitude(1), 0.0, 1e-9);
  // A zero command keeps the last direction: the decaying thrust stays along it.
  Actuators b(both(ActuatorSettings{kInf, 0.05}), 0.01);
  const Vector3 r = Vector3(1.0, 0.0, 1.0).normalized();
  b.apply({10.0 * r, 10.0 * r});
  const Vector3 applied = b.apply({Vector3::Zero(), Vector3::Zero()})[0];
  EXPECT_GT(applied.norm(), 1.0);
  EXPECT_LT(applied.normalized().cross(r).norm(), 1e-15);
}

TEST(Actuators, RefusesABoundThatIsNotPositiveAndANegativeTimeConstant) {
  EXPECT_THROW(Actuators(both(ActuatorSettings{0.0, 0.0}), 0.01), std::invalid_argument);
  EXPECT_THROW(Actuators(both(ActuatorSettings{kInf, -0.1}), 0.01), std::invalid_argument);
  EXPECT_THROW(Actuators(both(ActuatorSettings{kInf, kInf}), 0.01), std::invalid_argument);
  EXPECT_THROW(Actuators(both(ActuatorSettings{}), 0.0), std::invalid_argument);
  EXPECT_FALSE(Actuators(both(ActuatorSettings{}), 0.01).configured());
}

TEST(Actuators, ThePlantsMomentumFollowsTheLaggedImpulseEveryStep) {
  const Model model = test::experiment_model();
  const PoseSetpoint sp{Vector3(0.0, 0.0, 1.0), 0.3, 0.0};
  PlantSettings settings;
  settings.actuators = both(ActuatorSettings{kInf, 0.08});
  Plant plant(model, settings, equilibrium_state(model, sp, {0, 0}).mechanical());
  const double h = settings.step, tau = 0.08;
  std::array<Vector3, kVehicles> hover{equilibrium_input(model, 0), equilibrium_input(model, 1)};
  plant.step(Loads{}, hover);  // f starts at the hover thrust
  const double weight = (model.m() + model.m_vehicle(0) + model.m_vehicle(1)) * model.g();
  std::array<double, kVehicles> f{hover[0].norm(), hover[1].norm()};
  const std::array<Vector3, kVehicles> climb{1.3 * hover[0], 1.1 * hover[1]};
  for (int k = 0; k < 40; ++k) {
    const Vector3 before = momentum(model, plant.state());
    plant.step(Loads{}, climb);
    Vector3 impulse = -weight * h * kE3;
    for (int j = 0; j < kVehicles; ++j) {
      const double f_sat = climb[j].norm();
      const double average = f_sat + (f[j] - f_sat) * (tau / h) * (1.0 - std::exp(-h / tau));
      f[j] = f_sat + (f[j] - f_sat) * std::exp(-h / tau);
      impulse += average * h * climb[j].normalized();
      EXPECT_NEAR(plant.applied_thrust()[j].norm(), average, 1e-12);
    }
    EXPECT_LT((momentum(model, plant.state()) - before - impulse).norm(), 1e-11) << "step " << k;
  }
  EXPECT_GT(plant.applied_thrust()[0].norm(), 1.25 * hover[0].norm()) << "it has nearly reached the command";
}

TEST(Actuators, ABoundThatIsNeverReachedLeavesThePlantBitForBitAsWithout) {
  std::mt19937 rng(3);
  const Model model = test::experiment_model();
  const MechanicalState start = test::random_manifold_mechanical(model, rng);
  PlantSettings bounded;
  bounded.actuators = both(ActuatorSettings{1e6, 0.0});
  Plant limited(model, bounded, start);
  Plant plain(model, PlantSettings{}, start);
  Loads disturbance;
  disturbance.bar_force = Vector3(0.5, -0.2, 0.1);
  for (int k = 0; k < 200; ++k) {
    const std::array<Vector3, kVehicles> thrust{equilibrium_input(model, 0) + test::random_vector(rng),
                                                equilibrium_input(model, 1) + test::random_vector(rng)};
    limited.step(disturbance, thrust);
    plain.step(with_thrust(disturbance, thrust));
    ASSERT_EQ(limited.state().x, plain.state().x) << "step " << k;
  }
}

}  // namespace
}  // namespace barsim
