// The state of paper eq. 1, z = (p, n, p1, p2, v, w, v1, v2, r1, r2, xi1, xi2)
// in R^32, and its mechanical part (the first 24 entries) that the plant owns.
// Calling code uses the named accessors, never raw indices.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "core/model/linalg.hpp"
#include "core/model/parameters.hpp"

namespace barsim {

namespace state_index {
inline constexpr int kP = 0;          // bar position p_W [m]
inline constexpr int kN = 3;          // bar direction n (unit)
inline constexpr int kPVehicle = 6;   // p1, p2 [m]
inline constexpr int kV = 12;         // bar velocity v_W [m/s]
inline constexpr int kW = 15;         // bar angular velocity w [rad/s]
inline constexpr int kVVehicle = 18;  // v1, v2 [m/s]
inline constexpr int kR = 24;         // thrust directions r1, r2 (unit)
inline constexpr int kXi = 30;        // vertical integrators xi1, xi2 [m s]
inline constexpr int kMechanical = 24;
inline constexpr int kFull = 32;
}  // namespace state_index

template <typename S, int N>
class StateVectorT {
  static_assert(N == state_index::kMechanical || N == state_index::kFull);

 public:
  using Scalar = S;
  using Vector = Eigen::Matrix<S, N, 1>;
  static constexpr int kSize = N;

  Vector x = Vector::Zero();

  StateVectorT() = default;
  explicit StateVectorT(const Vector& values) : x(values) {}

  auto p() { return seg(state_index::kP); }
  Vec3<S> p() const { return seg(state_index::kP); }
  auto n() { return seg(state_index::kN); }
  Vec3<S> n() const { return seg(state_index::kN); }
  auto p_vehicle(int i) { return seg(state_index::kPVehicle + 3 * i); }
  Vec3<S> p_vehicle(int i) const { return seg(state_index::kPVehicle + 3 * i); }
  auto v() { return seg(state_index::kV); }
  Vec3<S> v() const { return seg(state_index::kV); }
  auto w() { return seg(state_index::kW); }
  Vec3<S> w() const { return seg(state_index::kW); }
  auto v_vehicle(int i) { return seg(state_index::kVVehicle + 3 * i); }
  Vec3<S> v_vehicle(int i) const { return seg(state_index::kVVehicle + 3 * i); }

  auto r(int i) requires(N == state_index::kFull) { return seg(state_index::kR + 3 * i); }
  Vec3<S> r(int i) const requires(N == state_index::kFull) { return seg(state_index::kR + 3 * i); }
  S& xi(int i) requires(N == state_index::kFull) { return x(state_index::kXi + i); }
  S xi(int i) const requires(N == state_index::kFull) { return x(state_index::kXi + i); }

  /// The first 24 entries (p, n, p1, p2, v, w, v1, v2).
  StateVectorT<S, state_index::kMechanical> mechanical() const requires(N == state_index::kFull) {
    return StateVectorT<S, state_index::kMechanical>(x.template head<state_index::kMechanical>());
  }

 private:
  auto seg(int k) { return x.template segment<3>(k); }
  Vec3<S> seg(int k) const { return x.template segment<3>(k); }
};

template <typename S>
using MechanicalStateT = StateVectorT<S, state_index::kMechanical>;
template <typename S>
using SystemStateT = StateVectorT<S, state_index::kFull>;
using MechanicalState = MechanicalStateT<double>;
using SystemState = SystemStateT<double>;

/// Assemble the 32-dimensional state from its mechanical part and the two
/// vehicles' onboard states (thrust directions and integrators).
template <typename S>
SystemStateT<S> assemble_state(const MechanicalStateT<S>& mechanical, const std::array<Vec3<S>, kVehicles>& r,
                               const std::array<S, kVehicles>& xi) {
  SystemStateT<S> z;
  z.x.template head<state_index::kMechanical>() = mechanical.x;
  for (int i = 0; i < kVehicles; ++i) {
    z.r(i) = r[i];
    z.xi(i) = xi[i];
  }
  return z;
}

/// Column names of the 32 states in the order of paper eq. 1
/// (p_x, p_y, p_z, n_x, ..., w_x, ..., r2_z, xi1, xi2).
const std::array<std::string, state_index::kFull>& state_names();

}  // namespace barsim
