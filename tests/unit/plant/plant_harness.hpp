// A PlantLogic on a FakeTransport, with the other processes played by the
// test: agents that declare themselves and answer states with the hover
// thrust (the bar stays at its equilibrium), a supervisor that grants, a
// recorder that confirms rows.
#pragma once

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <string>

#include "core/model/equilibrium.hpp"
#include "core/scenario/scenario.hpp"
#include "plant/plant_logic.hpp"
#include "tests/unit/plant/fake_transport.hpp"

namespace barsim::plant::test {

/// scenarios/experiment.toml (the paper's Section VII world) hovering at its
/// first setpoint, as a run of `steps` steps of 10 ms, plus `extra`.
inline Scenario plant_scenario(int steps, const std::string& extra = "") {
  std::ifstream file(std::string(BARSIM_SOURCE_DIR) + "/scenarios/experiment.toml");
  std::stringstream text;
  text << file.rdbuf();
  const std::string toml = text.str();
  const std::string duration = "duration = 130.0";
  const std::size_t at = toml.find(duration);
  const std::size_t second_event = toml.find("[[timeline.", toml.find("[[timeline.setpoint]]") + 1);
  return parse_scenario(toml.substr(0, at) + fmt::format("duration = {}", steps * 0.01) +
                            toml.substr(at + duration.size(), second_event - at - duration.size()) + extra,
                        "experiment.toml");
}

/// What f throws as an E ("" if it throws nothing).
template <typename E = std::exception, typename F>
std::string thrown_by(F f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

inline PlantConfig lockstep_config() { return PlantConfig{}; }

inline PlantConfig realtime_config(PlantOptions::LossPolicy policy) {
  PlantConfig config;
  config.clock = dds::ClockMode::kRealtime;
  config.plant.on_vehicle_loss = policy;
  return config;
}

struct PlantHarness {
  static constexpr std::size_t kBatch = 4;  ///< states per batch of the recording

  explicit PlantHarness(Scenario s, PlantConfig config = lockstep_config())
      : scenario(std::move(s)),
        recording(kBatch, std::chrono::hours(1), config.plant.recording_buffer),
        logic(scenario, config, recording, transport) {}

  static std::uint32_t incarnation(int vehicle) { return static_cast<std::uint32_t>(10 + vehicle); }
  static std::string origin(int vehicle) { return fmt::format("10{}@host", vehicle); }

  /// A status sample (alive) or its instance going not-alive, as the node hands it to the peers and the logic.
  void status(dds::Role role, int id, std::uint32_t incarnation, dds::Phase phase, const std::string& origin,
              bool alive = true, const std::string& message = "") {
    const dds::StatusMessage m{role, id, incarnation, phase, 0, origin, message};
    dds::SampleInfo info;
    info.valid_data = alive;
    info.alive = alive;
    transport.peer_table.update(m, info);
    logic.on_status(m, info);
  }
  void agent(int vehicle, dds::Phase phase, std::uint32_t inc = 0) {
    status(dds::Role::kAgent, vehicle, inc == 0 ? incarnation(vehicle) : inc, phase, origin(vehicle));
  }
  void lose_agent(int vehicle, std::uint32_t inc = 0) {
    status(dds::Role::kAgent, vehicle, inc == 0 ? incarnation(vehicle) : inc, dds::Phase::kRunning, origin(vehicle),
           false);
  }
  void recorder(dds::Phase phase, bool alive = true, std::uint32_t inc = 40) {
    status(dds::Role::kRecorder, 0, inc, phase, "400@host", alive);
  }
  /// A hover command for `step` (on the vehicle's own topic unless `topic` says otherwise), then the reaction.
  void command(int vehicle, std::int64_t step, std::uint32_t inc = 0, int topic = 0) {
    dds::CommandSample c{vehicle, step, inc == 0 ? incarnation(vehicle) : inc, {}};
    c.command.u = c.command.thrust = equilibrium_input(scenario.model, vehicle - 1);
    dds::SampleInfo info;
    info.source_time_ns = transport.wall_ns;
    logic.on_command(c, info, topic == 0 ? vehicle : topic);
    logic.react();
  }
  void answer(std::int64_t step) {
    command(1, step);
    command(2, step);
  }
  void grant(std::int64_t horizon, std::uint32_t disturbances = 0) {
    logic.on_grant(dds::TimeGrant{horizon, static_cast<double>(horizon) * 0.01, 1, disturbances});
    logic.react();
  }
  /// Both agents present, the run info read, a grant to `horizon`, state 0 published.
  void start(bool recording_run = false, std::int64_t horizon = 1000) {
    agent(1, dds::Phase::kRunning);
    agent(2, dds::Phase::kRunning);
    logic.join(recording_run);
    grant(horizon);
    logic.start_stepping();
  }
  /// Answers every state up to and including `last`.
  void answer_up_to(std::int64_t last) {
    for (std::int64_t k = logic.step(); k <= last && k == logic.step(); ++k) answer(k);
  }

  Scenario scenario;
  FakeTransport transport;
  PlantLogic::Buffer recording;
  PlantLogic logic;
};

}  // namespace barsim::plant::test
