// The real closed loop (Plant and both VehicleControllers, as
// core/run/closed_loop.cpp steps them) with what the sampled loop's
// predictions are about: a measurement latency of L steps (each law reads
// the plant's state of step k - L through a delay buffer), white noise on
// what each law reads, and constant loads on the plant.
#pragma once

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <array>
#include <deque>
#include <random>

#include "core/analysis/sampled_predictions.hpp"
#include "core/control/vehicle_controller.hpp"
#include "core/model/constraints.hpp"
#include "core/model/random_stream.hpp"
#include "core/scenario/scenario.hpp"
#include "core/sim/plant.hpp"
#include "core/sim/timeline.hpp"

namespace barsim::test {

/// A random unit direction of the 32 states tangent to the manifold of paper
/// eq. 3 at z.
inline Eigen::Matrix<double, 32, 1> tangent_direction(const Model& model, const SystemState& z, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> normal;
  Eigen::Matrix<double, 32, 1> d;
  for (int k = 0; k < 32; ++k) d(k) = normal(random);
  const ConstraintJacobian F = constraint_jacobian(model, z);
  d -= F.transpose() * (F * F.transpose()).inverse() * (F * d);
  return d / d.norm();
}

class RealLoop {
 public:
  RealLoop(const Scenario& s, const PoseSetpoint& setpoint, const SystemState& start, int latency_steps)
      : plant_(s.model, s.simulation.plant(), start.mechanical()),
        controllers_{VehicleController(s.model, 0, s.control.vehicles[0]),
                     VehicleController(s.model, 1, s.control.vehicles[1])},
        latency_(latency_steps) {
    for (int j = 0; j < kVehicles; ++j) {
      controllers_[j].set_setpoint(setpoint);
      controllers_[j].reset(start.r(j), start.xi(j));
    }
    // Before step L the laws read the start.
    for (int i = 0; i < latency_; ++i) measured_.push_back(plant_.state());
  }

  void set_noise(const MeasurementNoise& noise, std::uint64_t seed) {
    noise_ = noise;
    seed_ = seed;
  }
  void set_loads(const Loads& loads) { loads_ = loads; }

  void step() {
    measured_.push_back(plant_.state());
    const MechanicalState x = measured_.front();
    measured_.pop_front();
    std::array<Vector3, kVehicles> thrust;
    for (int j = 0; j < kVehicles; ++j)
      thrust[j] = controllers_[j].update(read_by(j, x), plant_.settings().step).thrust;
    plant_.step(with_thrust(loads_, thrust));
    ++k_;
  }

  const MechanicalState& state() const { return plant_.state(); }

 private:
  /// x as vehicle j's sensor reads it at this step.
  MechanicalState read_by(int j, MechanicalState x) const {
    const RandomStream stream(seed_, sensor_source(j));
    const std::array<double, 4> a = stream.normals(k_, 0), b = stream.normals(k_, 1), c = stream.normals(k_, 2);
    x.p_vehicle(j) += noise_.position_m * Vector3(a[0], a[1], a[2]);
    x.v_vehicle(j) += noise_.velocity_m_s * Vector3(a[3], b[0], b[1]);
    const Vector3 phi = noise_.angle_rad * Vector3(b[2], b[3], c[0]);
    if (phi.norm() > 0.0) x.n() = Eigen::AngleAxisd(phi.norm(), phi / phi.norm()) * x.n();
    x.w()(2) += noise_.angular_rate_rad_s * c[1];
    return x;
  }

  Plant plant_;
  std::array<VehicleController, kVehicles> controllers_;
  int latency_;
  std::deque<MechanicalState> measured_;
  MeasurementNoise noise_;
  std::uint64_t seed_ = 0;
  Loads loads_;
  std::int64_t k_ = 0;
};

}  // namespace barsim::test
