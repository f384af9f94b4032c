// One vehicle's sensor and rate estimator as a plain class (no middleware):
// what its law sees of the plant's state at each control step
// (docs/model.md, "Sensing"). `barsim sim` and the bridge kit of a
// distributed run both call measure() once per state, so both give the law
// the same numbers. Every noise draw is a pure function of (seed, the
// vehicle's stream, the sample's step): nothing else changes them.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/control/sensing.hpp"
#include "core/model/random_stream.hpp"
#include "core/model/state.hpp"

namespace barsim {

/// What the law of vehicle j was given of the state x.
Measurement measurement_of(const MechanicalState& x, int j);

/// A constant-velocity Kalman filter on one coordinate: state (x, x'),
/// white acceleration of std q held over each step (docs/model.md).
struct ConstantVelocityFilter {
  double x = 0.0, rate = 0.0;              ///< estimate of the coordinate and its rate
  double pxx = 0.0, pxr = 0.0, prr = 0.0;  ///< its covariance
  /// Starts at x = z, rate 0, with variances r (of z) and rate_variance.
  void start(double z, double r, double rate_variance);
  /// x+ = x + dt rate; P+ = F P F' + q^2 [dt^4/4, dt^3/2; dt^3/2, dt^2].
  void predict(double dt, double q);
  /// The measurement z = x + noise of variance r, given as its innovation z - x.
  void update(double innovation, double r);
};

/// Which parts of the state a sensor puts noise on.
enum class SensedParts {
  /// What the papers' law reads (companion eq. 48): this vehicle's position
  /// and velocity, the bar's direction and its yaw rate e3' w. The bar's
  /// position (with the bias), velocity and the rest of its angular
  /// velocity pass through without noise. `barsim sim`'s controllers.
  kLawInputs,
  /// Those and, from a second set of draws, the bar's position, velocity
  /// and whole angular velocity: a law of the bridge kit may read any of
  /// them. The law inputs get the same numbers either way.
  kWholeState,
};

class VehicleSensor {
 public:
  /// index is 0 for vehicle 1, 1 for vehicle 2; control_period is h [s].
  VehicleSensor(const SensingSettings& settings, int index, std::uint64_t seed, double control_period,
                SensedParts parts = SensedParts::kLawInputs);

  /// The state the law sees at step k given the plant's state `truth` at k:
  /// `truth` itself (the same object) when the settings are exact; else
  /// the sensed parts replaced (the bar's p, n, v, w and this vehicle's
  /// position and velocity; the other vehicle's pass through). Steps come
  /// in order: a step after a gap is preceded by the skipped ones at the
  /// last state given (at most a latency and a sample period of them;
  /// more, or a step not after the last, starts afresh as restart() does).
  /// Allocates nothing.
  const MechanicalState& measure(const MechanicalState& truth, std::int64_t k);
  /// Forgets every sample: the next measure() starts as at the first step
  /// (an agent that rejoins a run).
  void restart() { last_step_ = -1; }

  const SensingSettings& settings() const { return settings_; }

 private:
  /// One sample of what the sensor reads, at the step it was taken.
  struct Sample {
    std::int64_t step = -1;
    Vector3 p_vehicle = Vector3::Zero(), v_vehicle = Vector3::Zero();
    Vector3 p = Vector3::Zero(), v = Vector3::Zero(), n = kE1, w = Vector3::Zero();
  };

  Sample sample(const MechanicalState& truth, std::int64_t k) const;
  void start(const MechanicalState& truth, std::int64_t k);
  void advance(const MechanicalState& truth, std::int64_t k);
  /// The rates of the sample now in use, by the estimator; writes the law's state.
  void estimate(const Sample& seen, const MechanicalState& truth);
  void finite_difference(const Sample& seen);
  void kalman(const Sample& seen, bool fresh);
  std::size_t slot(std::int64_t k) const;

  SensingSettings settings_;
  int index_;
  SensedParts parts_;
  RandomStream stream_;
  double h_;
  std::vector<Sample> ring_;  ///< the held sample of steps k - latency .. k, by k mod its size
  Sample held_;               ///< the newest sample (held between samples)
  std::int64_t first_step_ = 0;
  std::int64_t last_step_ = -1;  ///< -1: nothing measured yet
  MechanicalState last_truth_;
  Sample previous_;  ///< the sample the estimator used last
  Vector3 v_vehicle_ = Vector3::Zero(), v_ = Vector3::Zero(), w_ = Vector3::Zero();  ///< finite differences
  std::array<ConstantVelocityFilter, 3> vehicle_filter_, bar_filter_;
  ConstantVelocityFilter yaw_filter_;
  MechanicalState seen_;
};

}  // namespace barsim
