// The modes of the linearised closed loop at an equilibrium: each eigenvalue
// of the projected Jacobian (paper eqs. 19-21) with its damping ratio, its
// period and the motion its eigenvector moves most, so that a poorly damped
// mode can be named ("bar yaw, period 3.2 s") rather than only listed.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "core/model/equilibrium.hpp"
#include "core/model/parameters.hpp"

namespace barsim {

/// A mode whose damping ratio is below this is poorly damped: it rings for
/// about 1/(2 pi zeta) > 1.6 periods before its amplitude falls by e.
inline constexpr double kPoorDampingRatio = 0.1;

struct ClosedLoopMode {
  std::complex<double> eigenvalue;  ///< [1/s]; of a conjugate pair, the one with Im > 0
  /// zeta = -Re / |eigenvalue|: 1 for a real negative eigenvalue, negative when the mode grows.
  double damping_ratio = 1.0;
  std::optional<double> period;  ///< 2 pi / Im [s], oscillatory modes only
  std::string motion;            ///< what moves most, e.g. "bar yaw", "cable 2 swinging with bar sideways"
  bool poorly_damped() const { return damping_ratio < kPoorDampingRatio; }
};

/// The modes of A (the projected Jacobian restricted to `states`, indices into
/// the 32 states of paper eq. 1), one per real eigenvalue and per conjugate
/// pair, sorted by real part (the slowest last).
std::vector<ClosedLoopMode> closed_loop_modes(const Model& model, const PoseSetpoint& setpoint,
                                              const Eigen::MatrixXd& A, const std::vector<int>& states);

/// The mode with the largest real part (the slowest to decay, or the fastest to grow).
const ClosedLoopMode& slowest_mode(const std::vector<ClosedLoopMode>& modes);
/// The smallest damping ratio of the modes.
double lowest_damping_ratio(const std::vector<ClosedLoopMode>& modes);

}  // namespace barsim
