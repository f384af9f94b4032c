// barsim-inject SCENARIO --what commands|setpoints|disturbances|mute-agent|dying-agent|race [--at-step K] [--vehicle N]
//               [--for SECONDS] [--security-role ROLE] [node options]
//
// A test tool, not part of barsim: a stray publisher on a run's topics, as a
// broken bridge or a second supervisor would be. Once the plant has published
// state K it writes a fixed set of samples that barsim must refuse (each one
// for a different reason), prints one line per sample, waits until they are
// acknowledged and exits. tests/integration/test_faults.py checks that every
// one was refused, counted, and left the run unchanged. `--what mute-agent`
// is an agent for vehicle N that says READY, matches both streams and never
// answers a state (a bridge hung after it was given its vehicle); it leaves
// when the plant has ended. `--what dying-agent` is an agent for vehicle N
// that answers every state with the vehicle's hover thrust u_j* and, once
// its answer to the final state is acknowledged, dies (SIGKILL) without
// reporting the end of its part (a bridge that crashes on its way out).
// `--what race` is a stranger who knows the
// protocol: it answers every state with commands of its own, the agents'
// incarnations copied from barsim/assignment (what a run without DDS
// Security cannot tell from its agents'; docs/security.md).
// `--security-role` plays another role's identity (test_security.py).
#include <fmt/format.h>

#include <array>
#include <csignal>
#include <cstdio>
#include <limits>
#include <optional>
#include <type_traits>
#include <variant>
#include <vector>

#include "runtime/process/command_line.hpp"
#include "runtime/process/main_support.hpp"
#include "runtime/process/node.hpp"
#include "runtime/protocol/vehicle_description.hpp"

namespace {

using namespace barsim;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Injection {
  std::string why;  ///< what barsim must say when it refuses it
  std::variant<dds::CommandSample, SetpointEvent, DisturbanceEvent> sample;
};

dds::CommandSample command(int vehicle, std::int64_t step, std::uint32_t incarnation, double thrust) {
  dds::CommandSample c;
  c.vehicle_id = vehicle;
  c.step = step;
  c.incarnation = incarnation;
  c.command.thrust = c.command.u = Vector3(0.0, 0.0, thrust);
  c.command.r = c.command.r_next = Vector3(0.0, 0.0, 1.0);
  return c;
}

/// Six commands the plant must reject, all on vehicle 1's topic: an unknown
/// vehicle, vehicle 2's, an agent it did not assign, non-finite values, an
/// implausible thrust, a step it is not at.
std::vector<Injection> bad_commands(std::int64_t k, std::uint32_t owner) {
  return {{"unknown vehicle id", command(7, k, owner, 30.0)},
          {"on another vehicle's topic", command(2, k, owner, 30.0)},
          {"not from the assigned agent", command(1, k, owner + 1, 30.0)},
          {"non-finite values", command(1, k, owner, kNaN)},
          {"implausibly large thrust", command(1, k, owner, 1e6)},
          {"wrong step", command(1, k + 1000, owner, 30.0)}};
}

SetpointEvent setpoint(std::uint32_t sequence, double time, Vector3 p_W, double pitch) {
  SetpointEvent e;
  e.sequence = sequence;
  e.time = time;
  e.setpoint.p_W = p_W;
  e.setpoint.pitch = pitch;
  e.label = "injected";
  return e;
}

/// Five setpoints the agents must reject (the run's own setpoint 1 is in by step K).
std::vector<Injection> bad_setpoints(double t, std::uint32_t total) {
  return {{"non-finite values", setpoint(2, t, {kNaN, 0.0, 0.5}, 0.0)},
          {"from the origin", setpoint(2, t, {2000.0, 0.0, 0.5}, 0.0)},
          {"pitch", setpoint(2, t, {0.0, 0.0, 0.5}, 1.55)},
          {"is not in this run", setpoint(total + 1, t, {1.0, 0.0, 0.5}, 0.0)},
          {"was already received", setpoint(1, t, {1.0, 0.0, 0.5}, 0.0)}};
}

DisturbanceEvent disturbance(std::uint32_t sequence, double time, double force) {
  DisturbanceEvent e;
  e.sequence = sequence;
  e.time = time;
  e.duration = 0.2;
  e.force = Vector3(force, 0.0, 0.0);
  e.label = "injected";
  return e;
}

/// Two disturbances the plant must reject.
std::vector<Injection> bad_disturbances(double t, std::uint32_t total) {
  return {{"non-finite values", disturbance(1, t, kNaN)}, {"is not in this run", disturbance(total + 1, t, 20.0)}};
}

enum class Target { kCommands, kSetpoints, kDisturbances, kMuteAgent, kRace, kDyingAgent };

/// A stranger racing the agents: for every state it sees, commands for both
/// vehicles (each on its topic) with no thrust, the incarnations copied from
/// barsim/assignment, for `seconds` (a run without DDS Security takes them if
/// they come first).
void race(const dds::NodeOptions& options, double seconds, dds::ShutdownSignals& signals) {
  dds::Node node(options, signals, dds::Role::kLauncher, 0, "inject");
  std::optional<std::int64_t> latest;
  std::array<std::uint32_t, kVehicles> owner{};
  node.subscribe(dds::kStateTopic, [&](const dds::PlantSample& m, const auto&) { latest = m.step; });
  node.subscribe(dds::kAssignmentTopic, [&](const dds::Assignment& m, const auto&) {
    if (m.vehicle_id >= 1 && m.vehicle_id <= kVehicles) owner[static_cast<size_t>(m.vehicle_id - 1)] = m.incarnation;
  });
  dds::Publication<dds::CommandSample> commands[] = {{node.participant(), dds::command_topic(1)},
                                                     {node.participant(), dds::command_topic(2)}};
  static_assert(std::size(commands) == kVehicles);
  node.wait_until(
      [&] { return latest.has_value() && owner[0] != 0; }, options.startup_timeout,
      [&] { return fmt::format("saw no state and no assignment of the run within {} s", options.startup_timeout); });
  fmt::print("inject: racing the agents from step {}\n", *latest);
  std::fflush(stdout);
  std::int64_t raced = -1, sent = 0;
  try {
    node.wait_until(
        [&] {
          if (*latest != raced) {
            raced = *latest;
            for (int v = 1; v <= kVehicles; ++v) {
              const auto i = static_cast<size_t>(v - 1);
              commands[i].write(command(v, raced, owner[i], 0.0));
            }
            sent += kVehicles;
          }
          return false;
        },
        seconds, [] { return std::string("raced long enough"); });
  } catch (const dds::WatchdogExpired&) {}
  fmt::print("inject: sent {} commands\n", sent);
}

/// An agent of the run for the vehicle, ready and matched, that answers
/// nothing by itself.
class StandInAgent {
 public:
  StandInAgent(const dds::NodeOptions& options, int vehicle, dds::ShutdownSignals& signals, const char* what)
      : scenario_(dds::load_node_scenario(options)),
        vehicle_(vehicle),
        node_(options, signals, dds::Role::kAgent, vehicle, fmt::format("{} agent {}", what, vehicle)),
        commands_(node_.participant(), dds::command_topic(vehicle)),
        descriptions_(node_.participant(), dds::kVehicleTopic) {
    const int index = Model::index_of_id(vehicle);
    description_ = dds::vehicle_description(scenario_.model, index,
                                            scenario_.control.vehicles[static_cast<size_t>(index)], node_.origin());
    states_ = &node_.subscribe(dds::kStateTopic, [this](const dds::PlantSample& m, const auto&) { newest_ = m; });
    node_.subscribe(dds::kAssignmentTopic, [this](const dds::Assignment& m, const auto&) {
      if (m.vehicle_id == vehicle_) assigned_ = m.incarnation == node_.incarnation();
    });
    descriptions_.write(description_);
    node_.wait_for_match(commands_.writer(), 1, "the plant's command reader", options.startup_timeout);
    node_.wait_for_match(*states_, 1, "the plant's state writer", options.startup_timeout);
    node_.publish_status(dds::Phase::kReady, 0, fmt::format("ready ({})", what));
    fmt::print("inject: a {} agent for vehicle {} is ready\n", what, vehicle);
    std::fflush(stdout);
  }
  dds::Node& node() { return node_; }
  const dds::PeerTable& peers() const { return node_.peers(); }
  /// Answers the newest state with the hover thrust u_j* if it has not yet;
  /// returns the state answered.
  std::optional<dds::PlantSample> answer() {
    if (!assigned_ || !newest_ || (newest_->flags & dds::kStateEpilogue) != 0 || newest_->step == answered_) {
      return std::nullopt;
    }
    dds::CommandSample c = command(vehicle_, newest_->step, node_.incarnation(), 0.0);
    c.command.thrust = c.command.u = description_.hover_thrust;
    commands_.write(c);
    answered_ = newest_->step;
    return newest_;
  }
  bool acknowledged(double timeout) {
    return node_.unlocked([&] { return commands_.writer().wait_for_acks(timeout); });
  }

 private:
  Scenario scenario_;
  int vehicle_;
  dds::Node node_;
  dds::Publication<dds::CommandSample> commands_;
  dds::Publication<dds::VehicleDescription> descriptions_;
  dds::VehicleDescription description_;
  const dds::Reader* states_ = nullptr;
  std::optional<dds::PlantSample> newest_;
  bool assigned_ = false;
  std::int64_t answered_ = -1;
};

/// An agent for the vehicle that is ready, is matched, and never answers.
void mute_agent(const dds::NodeOptions& options, int vehicle, dds::ShutdownSignals& signals) {
  StandInAgent agent(options, vehicle, signals, "mute");
  const dds::PeerTable& peers = agent.peers();
  agent.node().wait_until(
      [&] {
        const dds::PeerStatus* plant = peers.find(dds::Role::kPlant, 0);
        return plant != nullptr && (dds::terminal(plant->phase) || plant->phase == dds::Phase::kLost);
      },
      options.startup_timeout + 120.0, [] { return std::string("the plant did not end"); });
}

/// An agent for the vehicle that answers every state with the hover thrust
/// and dies once its answer to the final state is acknowledged.
void dying_agent(const dds::NodeOptions& options, int vehicle, dds::ShutdownSignals& signals) {
  StandInAgent agent(options, vehicle, signals, "dying");
  bool final_answered = false;
  agent.node().wait_until(
      [&] {
        const std::optional<dds::PlantSample> answered = agent.answer();
        final_answered = answered && (answered->flags & dds::kStateFinal) != 0;
        return final_answered;
      },
      options.startup_timeout + 120.0, [] { return std::string("no final state"); });
  if (!agent.acknowledged(options.step_timeout)) throw std::runtime_error("the final answer was not acknowledged");
  fmt::print("inject: answered the final state; dying\n");
  std::fflush(stdout);
  raise(SIGKILL);
}

void inject(const dds::NodeOptions& options, Target target, std::int64_t at_step, dds::ShutdownSignals& signals) {
  const Scenario scenario = dds::load_node_scenario(options);
  dds::Node node(options, signals, dds::Role::kLauncher, 0, "inject");
  std::optional<std::int64_t> step;
  std::optional<std::uint32_t> owner;
  auto& states = node.subscribe(dds::kStateTopic, [&](const dds::PlantSample& m, const auto&) {
    if (m.step >= at_step && !step) step = m.step;
  });
  node.subscribe(dds::kAssignmentTopic, [&](const dds::Assignment& m, const auto&) {
    if (m.vehicle_id == 1 && m.incarnation != 0) owner = m.incarnation;
  });
  // Only the writer of what it injects (with DDS Security, a role may hold one and not another).
  std::optional<dds::Publication<dds::CommandSample>> commands;
  std::optional<dds::Publication<SetpointEvent>> setpoints;
  std::optional<dds::Publication<DisturbanceEvent>> disturbances;
  if (target == Target::kCommands) commands.emplace(node.participant(), dds::command_topic(1));
  if (target == Target::kSetpoints) setpoints.emplace(node.participant(), dds::kSetpointTopic);
  if (target == Target::kDisturbances) disturbances.emplace(node.participant(), dds::kDisturbanceTopic);
  // Matched before the run starts (the caller starts the supervisor after
  // this line), so that no state before step K goes by unseen.
  node.wait_for_match(states, 1, "the plant's state writer", options.startup_timeout);
  fmt::print("inject: matched the plant's state writer\n");
  std::fflush(stdout);
  node.wait_until([&] { return step && owner; }, options.startup_timeout,
                  [&] {
                    return fmt::format("no state {} and vehicle 1 assignment within {} s", at_step,
                                       options.startup_timeout);
                  });
  // Every reader that must refuse them matched first: the samples are
  // transient-local, but only while this writer lives, and it leaves once the
  // readers it has matched acknowledge (seen in CI: agent 2 matched after the
  // injector had left, and refused nothing).
  const auto must_refuse = [&](const auto& p, std::int32_t readers, const char* what) {
    if (p) node.wait_for_match(p->writer(), readers, what, options.startup_timeout);
  };
  must_refuse(commands, 1, "the plant's command reader");
  must_refuse(setpoints, kVehicles, "both agents' setpoint readers");
  must_refuse(disturbances, 1, "the plant's disturbance reader");
  const double t = static_cast<double>(*step + 1) * scenario.simulation.control_period;
  const auto n_setpoints = static_cast<std::uint32_t>(scenario.setpoints.size());
  const auto n_disturbances = static_cast<std::uint32_t>(scenario.disturbances.size());
  const std::vector<Injection> injections = target == Target::kCommands    ? bad_commands(*step, *owner)
                                            : target == Target::kSetpoints ? bad_setpoints(t, n_setpoints)
                                                                           : bad_disturbances(t, n_disturbances);
  for (const Injection& i : injections) {
    std::visit(
        [&](const auto& sample) {
          using T = std::decay_t<decltype(sample)>;
          if constexpr (std::is_same_v<T, dds::CommandSample>) {
            commands->write(sample);
          } else if constexpr (std::is_same_v<T, SetpointEvent>) {
            setpoints->write(sample);
          } else {
            disturbances->write(sample);
          }
        },
        i.sample);
    fmt::print("inject: sent a sample at step {} that must be refused: {}\n", *step, i.why);
  }
  node.unlocked([&] {
    const auto acked = [&](auto& p) { return !p || p->writer().wait_for_acks(options.step_timeout); };
    return acked(commands) && acked(setpoints) && acked(disturbances);
  });
  fmt::print("inject: {} samples acknowledged\n", injections.size());
}

}  // namespace

int main(int argc, char** argv) {
  barsim::dds::ShutdownSignals signals;
  barsim::dds::NodeOptions options;
  std::int64_t at_step = 10;
  Target target = Target::kCommands;
  int vehicle = 2;
  double race_seconds = 30.0;
  barsim::dds::CommandLine command_line("barsim-inject: publishes samples barsim must refuse (a test tool)");
  command_line.node_options(options)
      .option("--at-step", at_step, "Inject once the plant published this step", barsim::dds::Check::non_negative())
      .choice("--what", target,
              {{"commands", Target::kCommands},
               {"setpoints", Target::kSetpoints},
               {"disturbances", Target::kDisturbances},
               {"mute-agent", Target::kMuteAgent},
               {"race", Target::kRace},
               {"dying-agent", Target::kDyingAgent}},
              "What to inject: commands, setpoints, disturbances, a mute agent, race the agents, or an agent that "
              "dies after its last answer")
      .option("--vehicle", vehicle, "The mute or dying agent's vehicle", barsim::dds::Check::range(1, 2))
      .option("--for", race_seconds, "With --what race: how long to race the agents", barsim::dds::Check::positive())
      .unit(barsim::dds::Unit::seconds())
      .option("--security-role", options.security_role, "With --security: use this role's identity")
      .argument("ROLE")
      .defaults_to("the process's own");
  if (const auto status = command_line.parse(argc, argv)) return *status;
  return barsim::dds::run_main("barsim-inject", [&] {
    if (target == Target::kMuteAgent) return mute_agent(options, vehicle, signals);
    if (target == Target::kDyingAgent) return dying_agent(options, vehicle, signals);
    if (target == Target::kRace) return race(options, race_seconds, signals);
    inject(options, target, at_step, signals);
  });
}
