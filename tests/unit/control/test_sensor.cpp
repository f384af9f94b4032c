#include "core/control/sensor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

namespace barsim {
namespace {

constexpr double kH = 0.01;

/// A state whose every part moves with k: vehicle 1 at (k, 2k, 3k) h, the
/// bar yawing at 0.5 rad/s.
MechanicalState moving(std::int64_t k) {
  MechanicalState x;
  const double t = static_cast<double>(k) * kH;
  x.p() = Vector3(0.1 * t, -0.2 * t, 1.0);
  x.v() = Vector3(0.1, -0.2, 0.0);
  x.n() = Vector3(std::cos(0.5 * t), std::sin(0.5 * t), 0.0);
  x.w() = Vector3(0.0, 0.0, 0.5);
  x.p_vehicle(0) = Vector3(t, 2.0 * t, 3.0 * t);
  x.v_vehicle(0) = Vector3(1.0, 2.0, 3.0);
  x.p_vehicle(1) = Vector3(-t, 0.0, 2.0);
  x.v_vehicle(1) = Vector3(-1.0, 0.0, 0.0);
  return x;
}

/// The law's state of sensor s at every step 0 .. steps-1 of the states `truth`.
std::vector<MechanicalState> seen(VehicleSensor& s, std::int64_t steps,
                                  const std::function<MechanicalState(std::int64_t)>& truth = moving) {
  std::vector<MechanicalState> out;
  for (std::int64_t k = 0; k < steps; ++k) out.push_back(s.measure(truth(k), k));
  return out;
}

TEST(VehicleSensor, ExactSettingsReturnTheTruthItself) {
  VehicleSensor s(SensingSettings{}, 0, 7, kH);
  for (std::int64_t k = 0; k < 5; ++k) {
    const MechanicalState x = moving(k);
    EXPECT_EQ(&s.measure(x, k), &x);
  }
  SensingSettings noisy;
  noisy.position_noise = 1e-3;
  VehicleSensor n(noisy, 0, 7, kH);
  const MechanicalState x = moving(3);
  EXPECT_NE(n.measure(x, 0).p_vehicle(0), x.p_vehicle(0));
}

TEST(VehicleSensor, LatencyGivesTheSampleOfLStepsBefore) {
  SensingSettings s;
  s.latency_steps = 3;
  VehicleSensor sensor(s, 0, 0, kH);
  const std::vector<MechanicalState> out = seen(sensor, 20);
  for (std::int64_t k = 0; k < 20; ++k) {
    const MechanicalState expected = moving(std::max<std::int64_t>(k - 3, 0));  // before step 3: the first sample
    const MechanicalState& x = out[static_cast<size_t>(k)];
    EXPECT_EQ(x.p_vehicle(0), expected.p_vehicle(0)) << k;
    EXPECT_EQ(x.v_vehicle(0), expected.v_vehicle(0)) << k;
    EXPECT_EQ(x.p(), expected.p()) << k;
    EXPECT_EQ(x.n(), expected.n()) << k;
    EXPECT_EQ(x.p_vehicle(1), moving(k).p_vehicle(1)) << "the other vehicle is not this sensor's: " << k;
  }
}

TEST(VehicleSensor, ARateDivisorHoldsEachSampleUntilTheNext) {
  SensingSettings s;
  s.period_steps = 4;
  VehicleSensor sensor(s, 0, 0, kH);
  const std::vector<MechanicalState> out = seen(sensor, 20);
  for (std::int64_t k = 0; k < 20; ++k) {
    EXPECT_EQ(out[static_cast<size_t>(k)].p_vehicle(0), moving(k / 4 * 4).p_vehicle(0)) << k;
  }
  // With a latency on top: the newest sample taken at or before k - L.
  s.latency_steps = 2;
  VehicleSensor late(s, 0, 0, kH);
  const std::vector<MechanicalState> held = seen(late, 20);
  for (std::int64_t k = 2; k < 20; ++k) {
    EXPECT_EQ(held[static_cast<size_t>(k)].p_vehicle(0), moving((k - 2) / 4 * 4).p_vehicle(0)) << k;
  }
}

struct Moments {
  double mean = 0.0, std = 0.0;
};

Moments moments(const std::vector<double>& v) {
  Moments m;
  for (const double x : v) m.mean += x;
  m.mean /= static_cast<double>(v.size());
  for (const double x : v) m.std += (x - m.mean) * (x - m.mean);
  m.std = std::sqrt(m.std / static_cast<double>(v.size() - 1));
  return m;
}

/// Mean within 5 standard errors of 0 and the std within 5 of its own of sigma.
void expect_white(const std::vector<double>& errors, double sigma, const std::string& what) {
  const Moments m = moments(errors);
  const double n = static_cast<double>(errors.size());
  EXPECT_LT(std::abs(m.mean), 5.0 * sigma / std::sqrt(n)) << what;
  EXPECT_LT(std::abs(m.std - sigma), 5.0 * sigma / std::sqrt(2.0 * n)) << what;
}

TEST(VehicleSensor, NoiseHasTheGivenStdAndZeroMean) {
  SensingSettings s;
  s.position_noise = 0.05;
  s.velocity_noise = 0.2;
  s.angle_noise = 0.01;
  s.angular_rate_noise = 0.03;
  VehicleSensor sensor(s, 1, 12345, kH, SensedParts::kWholeState);
  constexpr std::int64_t kSteps = 20000;
  std::array<std::vector<double>, 3> position, velocity, rate;
  std::vector<double> yaw_error;
  const MechanicalState x = moving(10);
  for (std::int64_t k = 0; k < kSteps; ++k) {
    const MechanicalState& m = sensor.measure(x, k);
    for (int a = 0; a < 3; ++a) {
      position[a].push_back(m.p_vehicle(1)(a) - x.p_vehicle(1)(a));
      velocity[a].push_back(m.v_vehicle(1)(a) - x.v_vehicle(1)(a));
      rate[a].push_back(m.w()(a) - x.w()(a));
    }
    EXPECT_NEAR(m.n().norm(), 1.0, 1e-15);
    // For a level bar the yaw error of the rotation eps x n is eps_z.
    yaw_error.push_back(
        std::remainder(std::atan2(m.n()(1), m.n()(0)) - std::atan2(x.n()(1), x.n()(0)), 2.0 * std::numbers::pi));
  }
  for (int a = 0; a < 3; ++a) {
    expect_white(position[static_cast<size_t>(a)], 0.05, std::string("position axis ").append(std::to_string(a)));
    expect_white(velocity[static_cast<size_t>(a)], 0.2, std::string("velocity axis ").append(std::to_string(a)));
    expect_white(rate[static_cast<size_t>(a)], 0.03, std::string("angular rate axis ").append(std::to_string(a)));
  }
  expect_white(yaw_error, 0.01, "yaw");
}

TEST(VehicleSensor, TheLawsInputsAreTheSameWhetherOrNotTheWholeStateIsSensed) {
  SensingSettings s;
  s.latency_steps = 2;
  s.position_noise = 0.05;
  s.velocity_noise = 0.2;
  s.angle_noise = 0.01;
  s.angular_rate_noise = 0.03;
  VehicleSensor law(s, 0, 77, kH), whole(s, 0, 77, kH, SensedParts::kWholeState);
  const MechanicalState x = moving(10);
  for (std::int64_t k = 0; k < 200; ++k) {
    const MechanicalState a = law.measure(x, k);
    const MechanicalState& b = whole.measure(x, k);
    EXPECT_EQ(a.p_vehicle(0), b.p_vehicle(0));
    EXPECT_EQ(a.v_vehicle(0), b.v_vehicle(0));
    EXPECT_EQ(a.n(), b.n());
    EXPECT_EQ(a.w()(2), b.w()(2));
    // Only the law's inputs carry noise for barsim sim's controllers.
    EXPECT_EQ(a.p(), x.p());
    EXPECT_EQ(a.v(), x.v());
    EXPECT_EQ(a.w().head<2>(), x.w().head<2>());
    EXPECT_NE(b.p(), x.p());
    EXPECT_NE(b.v(), x.v());
  }
}

TEST(VehicleSensor, BiasesShiftThePositionsAndYawTheDirection) {
  SensingSettings s;
  s.position_bias = Vector3(0.1, -0.2, 0.3);
  s.angle_bias = 0.25;
  VehicleSensor sensor(s, 0, 0, kH);
  const MechanicalState x = moving(40);
  const MechanicalState& m = sensor.measure(x, 0);
  EXPECT_LT((m.p_vehicle(0) - x.p_vehicle(0) - s.position_bias).norm(), 1e-15);
  EXPECT_LT((m.p() - x.p() - s.position_bias).norm(), 1e-15);
  EXPECT_NEAR(std::atan2(m.n()(1), m.n()(0)) - std::atan2(x.n()(1), x.n()(0)), 0.25, 1e-15);
  EXPECT_EQ(m.v_vehicle(0), x.v_vehicle(0));
}

TEST(VehicleSensor, FiniteDifferencesRecoverAConstantVelocity) {
  SensingSettings s;
  s.estimator = RateEstimator::kFiniteDifference;
  s.period_steps = 2;
  VehicleSensor sensor(s, 0, 0, kH);
  const std::vector<MechanicalState> out = seen(sensor, 10);
  EXPECT_EQ(out[0].v_vehicle(0), Vector3::Zero()) << "no sample before the first";
  for (size_t k = 2; k < out.size(); ++k) {
    EXPECT_LT((out[k].v_vehicle(0) - Vector3(1.0, 2.0, 3.0)).norm(), 1e-9) << k;
    EXPECT_LT((out[k].v() - Vector3(0.1, -0.2, 0.0)).norm(), 1e-9) << k;
    // (n_prev x n) / T = sin(0.5 T) / T e3 for a bar yawing at 0.5 rad/s
    EXPECT_NEAR(out[k].w()(2), std::sin(0.5 * 2 * kH) / (2 * kH), 1e-12) << k;
  }
}

TEST(VehicleSensor, TheKalmanFilterConvergesOnAConstantVelocity) {
  SensingSettings s;
  s.estimator = RateEstimator::kKalman;
  s.position_noise = 0.01;
  s.angle_noise = 0.005;
  s.process_noise = 0.1;
  VehicleSensor sensor(s, 0, 99, kH);
  const std::vector<MechanicalState> out = seen(sensor, 3000);
  EXPECT_EQ(out[0].v_vehicle(0), Vector3::Zero()) << "it starts at rest";
  const MechanicalState& last = out.back();
  EXPECT_LT((last.v_vehicle(0) - Vector3(1.0, 2.0, 3.0)).norm(), 0.05);
  EXPECT_LT((last.v() - Vector3(0.1, -0.2, 0.0)).norm(), 0.05);
  EXPECT_NEAR(last.w()(2), 0.5, 0.05);
  EXPECT_LT((last.p_vehicle(0) - moving(2999).p_vehicle(0)).norm(), 0.01) << "filtered below the noise";
}

TEST(VehicleSensor, TheKalmanFilterUpdatesOnlyOnNewSamples) {
  SensingSettings s;
  s.estimator = RateEstimator::kKalman;
  s.period_steps = 5;
  VehicleSensor sensor(s, 0, 0, kH);
  const std::vector<MechanicalState> out = seen(sensor, 400);
  // Between samples it predicts: the position moves on at the estimated rate.
  const MechanicalState& a = out[396];
  const MechanicalState& b = out[397];
  EXPECT_EQ(a.v_vehicle(0), b.v_vehicle(0));
  EXPECT_LT((b.p_vehicle(0) - a.p_vehicle(0) - kH * a.v_vehicle(0)).norm(), 1e-12);
  EXPECT_LT((b.v_vehicle(0) - Vector3(1.0, 2.0, 3.0)).norm(), 1e-3);
}

TEST(VehicleSensor, DrawsAreTheSeedsAndDifferWithAnother) {
  SensingSettings s;
  s.position_noise = 0.1;
  VehicleSensor a(s, 0, 5, kH), b(s, 0, 5, kH), c(s, 0, 6, kH);
  const std::vector<MechanicalState> xa = seen(a, 50), xb = seen(b, 50), xc = seen(c, 50);
  for (size_t k = 0; k < xa.size(); ++k) {
    EXPECT_EQ(xa[k].x, xb[k].x) << k;
    EXPECT_NE(xa[k].p_vehicle(0), xc[k].p_vehicle(0)) << k;
  }
}

TEST(VehicleSensor, TheTwoVehiclesDrawsAreIndependent) {
  SensingSettings s;
  s.position_noise = 1.0;
  VehicleSensor first(s, 0, 3, kH), second(s, 1, 3, kH);
  const MechanicalState x;
  constexpr int kSteps = 20000;
  double xy = 0.0, xx = 0.0, yy = 0.0;
  for (int k = 0; k < kSteps; ++k) {
    const double e1 = first.measure(x, k).p_vehicle(0)(0);
    const double e2 = second.measure(x, k).p_vehicle(1)(0);
    xy += e1 * e2;
    xx += e1 * e1;
    yy += e2 * e2;
  }
  const double correlation = xy / std::sqrt(xx * yy);
  EXPECT_LT(std::abs(correlation), 5.0 / std::sqrt(kSteps));
}

TEST(VehicleSensor, ASkippedStepIsMeasuredAtTheLastStateGiven) {
  SensingSettings s;
  s.position_noise = 0.01;
  s.latency_steps = 2;
  s.estimator = RateEstimator::kFiniteDifference;
  VehicleSensor skipping(s, 0, 1, kH), every(s, 0, 1, kH);
  for (std::int64_t k = 0; k < 3; ++k) {
    skipping.measure(moving(k), k);
    every.measure(moving(k), k);
  }
  every.measure(moving(2), 3);
  every.measure(moving(2), 4);
  const MechanicalState expected = every.measure(moving(5), 5);
  EXPECT_EQ(skipping.measure(moving(5), 5).x, expected.x);
}

TEST(VehicleSensor, RestartStartsAfresh) {
  SensingSettings s;
  s.latency_steps = 4;
  VehicleSensor sensor(s, 0, 0, kH);
  seen(sensor, 20);
  sensor.restart();
  EXPECT_EQ(sensor.measure(moving(30), 30).p_vehicle(0), moving(30).p_vehicle(0)) << "its first sample, not step 26's";
  EXPECT_EQ(sensor.measure(moving(31), 31).p_vehicle(0), moving(30).p_vehicle(0));
}

TEST(ConstantVelocityFilter, PredictsAndUpdatesAsTheTextbookEquations) {
  ConstantVelocityFilter f;
  f.start(1.0, 0.04, 1.0);
  f.predict(0.1, 2.0);
  // F P F' + Q with P = diag(0.04, 1), F = [1 0.1; 0 1], Q = 4 [1e-4/4, 1e-3/2; 1e-3/2, 1e-2]
  EXPECT_NEAR(f.pxx, 0.04 + 0.01 + 1e-4, 1e-15);
  EXPECT_NEAR(f.pxr, 0.1 + 2e-3, 1e-15);
  EXPECT_NEAR(f.prr, 1.0 + 0.04, 1e-15);
  const double s = f.pxx + 0.04;
  const double kx = f.pxx / s, kr = f.pxr / s;
  const double pxx = f.pxx, pxr = f.pxr, prr = f.prr;
  f.update(0.5, 0.04);
  EXPECT_NEAR(f.x, 1.0 + kx * 0.5, 1e-15);
  EXPECT_NEAR(f.rate, kr * 0.5, 1e-15);
  EXPECT_NEAR(f.pxx, (1 - kx) * pxx, 1e-15);
  EXPECT_NEAR(f.pxr, (1 - kx) * pxr, 1e-15);
  EXPECT_NEAR(f.prr, prr - kr * pxr, 1e-15);
}

}  // namespace
}  // namespace barsim
