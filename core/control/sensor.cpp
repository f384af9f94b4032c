// A vehicle's sensor: noise and bias on the sampled pose, sample and hold,
// a latency of whole control periods, and the rates measured, differenced
// or filtered. No equation of the papers (their law is given the exact
// state): its equations are in docs/model.md, "Sensing"; the Kalman filter is
// the discrete white noise acceleration model of Bar-Shalom, Li and
// Kirubarajan, "Estimation with Applications to Tracking and Navigation"
// (2001), Section 6.3.3.

#include "core/control/sensor.hpp"

#include <cmath>
#include <numbers>

namespace barsim {
namespace {

/// The variance of the filter's initial rate [(m/s)^2, (rad/s)^2]: it starts at rest, knowing little.
constexpr double kInitialRateVariance = 1.0;

Vector3 yawed(const Vector3& n, double angle) {
  if (angle == 0.0) return n;
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * n(0) - s * n(1), s * n(0) + c * n(1), n(2)};
}

double yaw_of(const Vector3& n) { return std::atan2(n(1), n(0)); }

}  // namespace

Measurement measurement_of(const MechanicalState& x, int j) {
  return Measurement{x.p_vehicle(j), x.v_vehicle(j), x.n(), x.w()(2)};
}

void ConstantVelocityFilter::start(double z, double r, double rate_variance) {
  x = z;
  rate = 0.0;
  pxx = r;
  pxr = 0.0;
  prr = rate_variance;
}

void ConstantVelocityFilter::predict(double dt, double q) {
  x += dt * rate;
  const double q2 = q * q;
  pxx += dt * (2.0 * pxr + dt * prr) + q2 * dt * dt * dt * dt / 4.0;
  pxr += dt * prr + q2 * dt * dt * dt / 2.0;
  prr += q2 * dt * dt;
}

void ConstantVelocityFilter::update(double innovation, double r) {
  const double s = pxx + r;  // innovation variance, > 0 once predicted (q > 0)
  const double gain_x = pxx / s, gain_rate = pxr / s;
  x += gain_x * innovation;
  rate += gain_rate * innovation;
  // P - K H P, H = [1 0]
  prr -= gain_rate * pxr;
  pxr -= gain_rate * pxx;
  pxx -= gain_x * pxx;
}

VehicleSensor::VehicleSensor(const SensingSettings& settings, int index, std::uint64_t seed, double control_period,
                             SensedParts parts)
    : settings_(settings),
      index_(index),
      parts_(parts),
      stream_(seed, sensor_source(index)),
      h_(control_period),
      ring_(settings.exact() ? 0 : static_cast<std::size_t>(settings.latency_steps) + 1) {}

const MechanicalState& VehicleSensor::measure(const MechanicalState& truth, std::int64_t k) {
  if (settings_.exact()) return truth;
  const std::int64_t gap_limit = settings_.latency_steps + settings_.period_steps;
  if (last_step_ < 0 || k <= last_step_ || k - last_step_ > gap_limit) {
    start(truth, k);
  } else {
    for (std::int64_t i = last_step_ + 1; i < k; ++i) advance(last_truth_, i);
  }
  advance(truth, k);
  last_truth_ = truth;
  last_step_ = k;
  return seen_;
}

std::size_t VehicleSensor::slot(std::int64_t k) const {
  const auto size = static_cast<std::int64_t>(ring_.size());
  return static_cast<std::size_t>(((k % size) + size) % size);
}

namespace {

/// sigma e for the next three deviates e of `unit` over `bits`, drawn in
/// order whether or not sigma is 0 (so that turning one quantity's noise on
/// changes no other's).
Vector3 next_noise(double sigma, CounterWords& bits, boost::random::normal_distribution<double>& unit) {
  Vector3 e;
  for (int a = 0; a < 3; ++a) e(a) = unit(bits);
  return sigma == 0.0 ? Vector3::Zero() : Vector3(sigma * e);
}

}  // namespace

VehicleSensor::Sample VehicleSensor::sample(const MechanicalState& x, std::int64_t k) const {
  const SensingSettings& s = settings_;
  boost::random::normal_distribution<double> unit;
  // The law's inputs from set 0, in order: the vehicle's position and
  // velocity, the bar's rotation, its yaw rate e3' w.
  CounterWords law = stream_.words(k, 0);
  Sample out;
  out.step = k;
  out.p_vehicle = x.p_vehicle(index_) + s.position_bias + next_noise(s.position_noise, law, unit);
  out.v_vehicle = x.v_vehicle(index_) + next_noise(s.velocity_noise, law, unit);
  // A small rotation by the vector eps: n + eps x n, renormalised; then the bias's yaw.
  const Vector3 eps = next_noise(s.angle_noise, law, unit);
  const Vector3 n = s.angle_noise == 0.0 ? x.n() : Vector3((x.n() + cross<double>(eps, x.n())).normalized());
  out.n = yawed(n, s.angle_bias);
  const double yaw_rate_noise = unit(law);
  out.p = x.p() + s.position_bias;
  out.v = x.v();
  out.w = x.w();
  if (s.angular_rate_noise != 0.0) out.w(2) += s.angular_rate_noise * yaw_rate_noise;
  if (parts_ == SensedParts::kWholeState) {
    // The bar's position, velocity and the rest of its angular velocity from
    // set 1 (nothing of set 0 changes).
    CounterWords bar = stream_.words(k, 1);
    out.p += next_noise(s.position_noise, bar, unit);
    out.v += next_noise(s.velocity_noise, bar, unit);
    const Vector3 w_noise = next_noise(s.angular_rate_noise, bar, unit);
    out.w.head<2>() += w_noise.head<2>();
  }
  return out;
}

void VehicleSensor::start(const MechanicalState& truth, std::int64_t k) {
  // Before the first sample was old enough, the law sees the first: the
  // sensor read the same state for as long as the latency before it.
  first_step_ = k;
  held_ = sample(truth, k);
  for (Sample& entry : ring_) entry = held_;
  previous_ = Sample{};
  v_vehicle_ = v_ = w_ = Vector3::Zero();
  const double r = settings_.position_noise * settings_.position_noise;
  for (int a = 0; a < 3; ++a) {
    vehicle_filter_[static_cast<std::size_t>(a)].start(held_.p_vehicle(a), r, kInitialRateVariance);
    bar_filter_[static_cast<std::size_t>(a)].start(held_.p(a), r, kInitialRateVariance);
  }
  yaw_filter_.start(yaw_of(held_.n), settings_.angle_noise * settings_.angle_noise, kInitialRateVariance);
}

void VehicleSensor::advance(const MechanicalState& truth, std::int64_t k) {
  if (k != first_step_ && k % settings_.period_steps == 0) held_ = sample(truth, k);
  ring_[slot(k)] = held_;
  estimate(ring_[slot(k - settings_.latency_steps)], truth);
}

void VehicleSensor::estimate(const Sample& seen, const MechanicalState& truth) {
  const bool fresh = seen.step != previous_.step;
  seen_ = truth;
  seen_.p() = seen.p;
  seen_.n() = seen.n;
  seen_.p_vehicle(index_) = seen.p_vehicle;
  switch (settings_.estimator) {
    case RateEstimator::kNone:
      seen_.v() = seen.v;
      seen_.w() = seen.w;
      seen_.v_vehicle(index_) = seen.v_vehicle;
      break;
    case RateEstimator::kFiniteDifference:
      if (fresh) finite_difference(seen);
      seen_.v() = v_;
      seen_.w() = w_;
      seen_.v_vehicle(index_) = v_vehicle_;
      break;
    case RateEstimator::kKalman:
      kalman(seen, fresh);
      break;
  }
  if (fresh) previous_ = seen;
}

void VehicleSensor::finite_difference(const Sample& seen) {
  // The first sample has none before it: the rates start at zero.
  if (previous_.step < 0) return;
  const double period = static_cast<double>(seen.step - previous_.step) * h_;
  v_vehicle_ = (seen.p_vehicle - previous_.p_vehicle) / period;
  v_ = (seen.p - previous_.p) / period;
  // w = n x n' for a thin bar (n'w = 0), with n' = (n - n_prev) / T: (n_prev x n) / T.
  w_ = cross<double>(previous_.n, seen.n) / period;
}

void VehicleSensor::kalman(const Sample& seen, bool fresh) {
  const double q = settings_.process_noise;
  const double r_position = settings_.position_noise * settings_.position_noise;
  const bool first = previous_.step < 0;  // the filters started on this sample
  for (int a = 0; a < 3; ++a) {
    ConstantVelocityFilter& vehicle = vehicle_filter_[static_cast<std::size_t>(a)];
    ConstantVelocityFilter& bar = bar_filter_[static_cast<std::size_t>(a)];
    if (!first) {
      vehicle.predict(h_, q);
      bar.predict(h_, q);
      if (fresh) {
        vehicle.update(seen.p_vehicle(a) - vehicle.x, r_position);
        bar.update(seen.p(a) - bar.x, r_position);
      }
    }
    seen_.p_vehicle(index_)(a) = vehicle.x;
    seen_.v_vehicle(index_)(a) = vehicle.rate;
    seen_.p()(a) = bar.x;
    seen_.v()(a) = bar.rate;
  }
  const double yaw = yaw_of(seen.n);
  if (!first) {
    yaw_filter_.predict(h_, q);
    // The yaw's innovation on the circle, in [-pi, pi]: the filter's yaw is unwrapped.
    if (fresh) {
      const double r_angle = settings_.angle_noise * settings_.angle_noise;
      yaw_filter_.update(std::remainder(yaw - yaw_filter_.x, 2.0 * std::numbers::pi), r_angle);
    }
  }
  // The measured direction turned to the filtered yaw; w the yaw rate's
  // part of the angular velocity, psi' (e3 - n_z n), so e3'w = psi' cos^2(pitch).
  const Vector3 n = yawed(seen.n, std::remainder(yaw_filter_.x - yaw, 2.0 * std::numbers::pi));
  seen_.n() = n;
  seen_.w() = yaw_filter_.rate * (kE3 - n(2) * n);
}

}  // namespace barsim
