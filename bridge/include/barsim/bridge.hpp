// barsim's bridge kit: the agent side of a barsim run for one vehicle, as a
// library. It joins the run, describes the vehicle, waits for the plant's
// assignment, answers every state exactly once and in order (lockstep:
// once the time grant and the setpoints are in; realtime: the newest
// state), resumes from the onboard state the plant holds when it joins a
// run in progress, and finishes and leaves in the run's order
// (docs/bridge.md). The author supplies the law: given the state, the
// active setpoint and the vehicle, the force to apply. Nothing here names a
// DDS type; link with barsim::bridge (find_package(barsim CONFIG)).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#define BARSIM_BRIDGE_API __attribute__((visibility("default")))

namespace barsim::bridge {

/// A vector in the world frame (z up) [SI].
using Vector = std::array<double, 3>;

/// How many vehicles carry the bar; ids are 1 and 2.
inline constexpr int kVehicles = 2;

/// What a vehicle keeps on board between steps.
struct Onboard {
  Vector r{0.0, 0.0, 1.0};  ///< thrust direction (unit)
  double xi = 0.0;          ///< integrator [m s], 0 for a law without one
};

/// The plant's state at step `step` (t = step h).
struct State {
  std::int64_t step = 0;
  double t = 0.0;             ///< [s]
  Vector p{}, n{}, v{}, w{};  ///< the bar: centre [m], direction (unit), velocity [m/s], angular velocity [rad/s]
  std::array<Vector, kVehicles> p_vehicle{}, v_vehicle{};  ///< [m], [m/s]
  std::array<double, kVehicles> tension{};                 ///< cable tensions [N]
  /// Set on the first state this process answers when it joins a run in
  /// progress (it restarted, or the plant gave it its vehicle back): the
  /// onboard state its vehicle's previous answer reported, to resume from.
  std::optional<Onboard> resume_from;
  /// The last step of the run: after this answer the bridge finishes.
  bool final = false;
};

/// The bar's setpoint in force.
struct Setpoint {
  std::uint32_t sequence = 0;  ///< 1, 2, ... as issued; 0 before the first
  Vector position{};           ///< p* [m]
  double yaw = 0.0;            ///< [rad]
  double pitch = 0.0;          ///< [rad]
  double normal_force = 0.0;   ///< F* [N]: > 0 the vehicles pull the bar's ends apart (docs/bridge.md)
  std::string label;
};

/// The vehicle this process flies, as its controller knows it and its load:
/// the scenario's [control.believed] values (the world's when the file
/// gives none).
struct Vehicle {
  int id = 0;                   ///< 1 or 2
  std::string scenario;         ///< the scenario file the run was started with
  double mass = 0.0;            ///< m_j [kg]
  double cable_length = 0.0;    ///< l_j [m]
  double attachment = 0.0;      ///< d_j: its cable's attachment along the bar from the centre [m]
  double bar_mass = 0.0;        ///< m [kg]
  double gravity = 0.0;         ///< g [m/s^2]
  double control_period = 0.0;  ///< h [s]: each force is held over one period
  Vector hover_thrust{};        ///< u_j* (companion eq. 24): the force that holds it and its share of the bar at rest
};

/// One answer. Only `thrust` is applied; the rest is recorded (trajectory.csv).
struct Command {
  Vector thrust{};              ///< the force [N] applied over [t_k, t_k + h]
  std::optional<Vector> u;      ///< the desired force; defaults to thrust
  std::optional<Vector> r;      ///< the thrust direction; defaults to thrust / |thrust|
  double xi = 0.0;              ///< the integrator the command was computed with
  std::uint32_t saturated = 0;  ///< saturation bits (docs/topics.md), 0 if none
  std::optional<Onboard> next;  ///< the onboard state after the step; defaults to {r, xi}
};

/// The vehicle's own law.
class Law {
 public:
  virtual ~Law() = default;
  /// The command for state `state` under the setpoint in force. Called once
  /// per state, in order, from the kit's delivery thread: return promptly.
  virtual Command update(const State& state, const Setpoint& setpoint, const Vehicle& vehicle) = 0;
  /// What the run's records say of the law (barsim/vehicle), by the
  /// scenario's keys: the gains (kp_x, ..., k_r), bar_mass_estimate,
  /// mass_estimate and saturation.<channel>. A gain or estimate not given is
  /// NaN, a saturation +inf (off). A law whose values are not the scenario's
  /// is summarised as the vehicle's own (summary.json vehicles.N.law).
  virtual std::map<std::string, double> parameters() const { return {}; }
};

using LawFactory = std::function<std::unique_ptr<Law>(const Vehicle& vehicle)>;

/// Flies one vehicle of a run with the command line of barsim-uav-agent:
/// SCENARIO --vehicle N [--domain D] [--dds IMPL] [--dds-config FILE|NAME]
/// [--run-id ID] [--clock lockstep|realtime] [timeouts] (`--help` lists
/// them). The law is made once the scenario is read. Returns the exit
/// status: 0 done, 1 the run failed, 2 input that cannot be used (nothing
/// joined), 130 interrupted; the reason is on stderr. Call it from main(),
/// once per process.
BARSIM_BRIDGE_API int run_agent(int argc, char** argv, const std::string& program, const LawFactory& make_law);

}  // namespace barsim::bridge
