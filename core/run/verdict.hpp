// The verdict words of summary.json, defined in docs/analysis.md ("Settled
// and converged"): how far the bar is from a target, whether that is inside
// the scenario's [verdict] bands, and the sentences that say why not.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/model/equilibrium.hpp"
#include "core/model/state.hpp"
#include "core/scenario/verdict_settings.hpp"

namespace barsim {

/// Bar yaw and pitch [rad] of a direction n = (cos th cos psi, cos th sin psi, sin th).
double yaw_of(const Vector3& n);
double pitch_of(const Vector3& n);
/// a - b wrapped to (-pi, pi].
double angle_difference(double a, double b);

/// The bar's state against a target, in the quantities the bands bound.
struct BarDeviation {
  double position = 0.0;      ///< |p - p*| [m]
  double yaw = 0.0;           ///< yaw - yaw* [rad], signed (wrapped)
  double pitch = 0.0;         ///< pitch - pitch* [rad], signed
  double speed = 0.0;         ///< |v| [m/s]
  double angular_rate = 0.0;  ///< |w| [rad/s], the bar's angular velocity
  /// The larger of |yaw| and |pitch| [rad].
  double angle() const;
};
BarDeviation deviation_of(const MechanicalState& x, const PoseSetpoint& target);

/// Each quantity's largest magnitude of a and b (yaw and pitch as |.|).
BarDeviation worst_of(const BarDeviation& a, const BarDeviation& b);
/// Every quantity strictly inside its band.
bool inside(const BarDeviation& d, const VerdictSettings& bands);
/// Why d is not inside: the band it leaves by the largest factor, with the
/// number, e.g. "the bar still moves, at up to 0.19 m/s in the last 3 s window
/// (band 0.05 m/s)"; d is the worst of the run's last window.
std::string outside_reason(const BarDeviation& d, const VerdictSettings& bands);
/// The names of the bands d leaves ("position", "yaw", "pitch", "speed", "angular rate").
std::vector<std::string> bands_left(const BarDeviation& d, const VerdictSettings& bands);
/// "not judged: 0.4 s left, the window is 3 s".
std::string not_judged_reason(double length, const VerdictSettings& bands);

/// summary.json's "tolerances": the bands and the window used.
nlohmann::json tolerances_json(const VerdictSettings& bands);
/// A deviation as summary.json gives it (magnitudes, degrees).
nlohmann::json deviation_json(const BarDeviation& d);

}  // namespace barsim
