// The sampled closed loop linearised at a setpoint's equilibrium (companion
// eq. 23): the continuous plant of paper (Pereira, Roque, Dimarogonas, ICRA
// 2018) eq. 5 under thrusts held over each control period h (zero-order hold,
// discretised exactly), and the vehicles' onboard step as
// core/control/vehicle_controller.cpp runs it: the law of companion eq. 48
// from the sampled state, the thrust (u' r) r held, the integrator of paper
// eq. 7 by forward Euler and the attitude loop of paper eq. 6 exactly. A
// measurement latency of L periods feeds each law the mechanical state of
// step k - L (the onboard r_j, xi_j are never delayed).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "core/control/control_law.hpp"
#include "core/model/dynamics.hpp"
#include "core/model/equilibrium.hpp"
#include "core/model/parameters.hpp"

namespace barsim {

/// The 12 constant loads the linearisation takes, in this order: the
/// disturbance force on vehicle 1 and on vehicle 2, the force on the bar at
/// its centre and the torque on the bar (LoadsT's members).
inline constexpr int kLoadInputs = 12;
/// The measurement noise sources of one vehicle's law, in this order: its
/// position (3) [m], its velocity (3) [m/s], a small rotation phi of the bar
/// direction, n read as n + phi x n (3) [rad], the bar's yaw rate e3' w (1)
/// [rad/s]. Each vehicle has its own sensor: 2 x 10 sources.
inline constexpr int kNoisePerVehicle = 10;
inline constexpr int kNoiseInputs = kVehicles * kNoisePerVehicle;
/// What a law reads of the mechanical state once linearised: the deviation
/// of both inputs u_j (6) and both vehicles' heights (2, the integrators').
inline constexpr int kMeasuredSignals = 8;

/// The pieces of the linearised sampled loop at one equilibrium, all as
/// deviations from it.
struct SampledLoop {
  double period = 0.0;  ///< h [s]
  double lambda = 0.0;  ///< the decay given to the 6 mechanical constraint-normal directions (companion eq. 66)
  SystemState equilibrium;
  /// x_{k+1} = Phi x_k + Gamma_thrust thrust_k + Gamma_loads d (exact ZOH of
  /// the projected mechanical Jacobian of companion eq. 66).
  Eigen::MatrixXd Phi, Gamma_thrust, Gamma_loads;
  /// u_k = K_x x_meas + K_xi xi_k (companion eq. 48 by complex step).
  Eigen::MatrixXd K_x, K_xi;
  /// e3' p_j of each vehicle (the integrators' input): 2 x 24.
  Eigen::MatrixXd heights;
  /// thrust_k = T_u u_k + T_r r_k (u_bar = (u' r) r, companion eq. 30b; u if fully actuated).
  Eigen::MatrixXd T_u, T_r;
  /// r_{k+1} = R_r r_k + R_u u_k (attitude_step by central differences).
  Eigen::MatrixXd R_r, R_u;
  /// The measured signal q = [K_x; heights] x_meas (kMeasuredSignals) is
  /// what a latency delays; noise on the laws' readings adds
  /// noise_to_measured nu to it (kMeasuredSignals x kNoiseInputs).
  Eigen::MatrixXd noise_to_measured;
  /// Indices of the 32 states of paper eq. 1 in the loop (loop_states.hpp).
  std::vector<int> states;
};

/// Linearise the sampled loop at the equilibrium of the setpoint. Throws
/// std::invalid_argument when the setpoint has no equilibrium with taut
/// cables or the period is not positive.
SampledLoop sampled_loop(const Model& model, const std::array<ControllerParameters, kVehicles>& controllers,
                         const PoseSetpoint& setpoint, double period, double lambda);

/// The true sampled loop: the world's plant under laws designed for, and
/// running on, the believed model ([control.believed]), linearised at its
/// own equilibrium (true_equilibrium.hpp) when the belief is not the world.
SampledLoop sampled_loop(const Model& model, const Model& believed,
                         const std::array<ControllerParameters, kVehicles>& controllers, const PoseSetpoint& setpoint,
                         double period, double lambda);

/// The sampled loop's discrete state: the loop's states of paper eq. 1 (in
/// the order of SampledLoop::states), then a delay line of L copies of the
/// measured signal (kMeasuredSignals each; newest first).
struct DiscreteLoop {
  Eigen::MatrixXd A;        ///< s_{k+1} = A s_k + B_loads d + B_noise nu_k
  Eigen::MatrixXd B_loads;  ///< kLoadInputs columns
  Eigen::MatrixXd B_noise;  ///< kNoiseInputs columns
  int latency_steps = 0;
  /// Row of s of the states of paper eq. 1 (-1 when not in the loop).
  std::array<int, state_index::kFull> row{};
};

/// Assemble the discrete loop with a latency of L >= 0 control periods.
DiscreteLoop discrete_loop(const SampledLoop& loop, int latency_steps);

/// max |eigenvalue of A|: the sampled loop is stable when it is below 1.
double spectral_radius(const Eigen::MatrixXd& A);

}  // namespace barsim
