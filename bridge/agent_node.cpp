#include "bridge/agent_node.hpp"

#include <fmt/format.h>

#include "bridge/kit_types.hpp"
#include "runtime/process/main_support.hpp"
#include "runtime/process/run_close.hpp"

namespace barsim::bridge {
namespace {

std::unique_ptr<Law> made(const LawFactory& make_law, const Vehicle& vehicle) {
  std::unique_ptr<Law> law = make_law(vehicle);
  if (!law) throw dds::UsageError(fmt::format("agent {}: the law factory made no law", vehicle.id));
  return law;
}

}  // namespace

AgentNode::AgentNode(const dds::NodeOptions& options, dds::ShutdownSignals& signals, int vehicle,
                     const LawFactory& make_law)
    : options_(options),
      scenario_(dds::load_node_scenario(options)),
      vehicle_(vehicle),
      vehicle_description_(vehicle_of(scenario_, Model::index_of_id(vehicle), options.scenario.string())),
      law_(made(make_law, vehicle_description_)),
      described_(described_parameters(law_->parameters())),
      node_(options, signals, dds::Role::kAgent, vehicle, fmt::format("agent {}", vehicle)),
      commands_(node_.participant(), dds::command_topic(vehicle)),
      measurements_(node_.participant(), dds::measurement_topic(vehicle)),
      descriptions_(node_.participant(), dds::kVehicleTopic),
      reports_(node_),
      logic_(scenario_, options.clock, node_.incarnation(), *law_, vehicle_description_, *this) {
  using Wake = dds::Node::Wake;
  const bool lockstep = options.clock == dds::ClockMode::kLockstep;
  states_ = &node_.subscribe(dds::kStateTopic, [this](const auto& m, const auto&) { logic_.on_state(m); },
                             {.wake = Wake::kListener, .newest_only = !lockstep});
  node_.subscribe(dds::kSetpointTopic, [this](const auto& m, const auto&) { logic_.on_setpoint(m); },
                  {.wake = Wake::kListener});
  node_.subscribe(dds::kGrantTopic, [this](const auto& m, const auto&) { logic_.on_grant(m); },
                  {.wake = Wake::kListener});
  node_.subscribe(dds::kAssignmentTopic, [this](const auto& m, const auto&) { logic_.on_assignment(m); });
  node_.set_reaction([this] { logic_.advance(); });
}

void AgentNode::note(const std::string& line) { fmt::print(stderr, "{}: {}\n", node_.name(), line); }

void AgentNode::wait_for_assignment() {
  // A dead agent's assignment stands until the plant notices (its lease);
  // a replacement started at once waits for that instead of being refused.
  const double bound = 2.0 * options_.liveliness_lease + 1.0;
  std::optional<dds::Watchdog> flown_by_another;
  node_.wait_until(
      [&] {
        logic_.check_the_plant();
        const Holder holder = logic_.holder();
        if (holder == Holder::kThisAgent) return true;
        if (holder == Holder::kNobody) {
          flown_by_another.reset();
        } else if (!flown_by_another) {
          flown_by_another.emplace(bound);
        } else if (flown_by_another->expired()) {
          throw Refused(logic_.flown_by_another(bound));
        }
        return false;
      },
      options_.startup_timeout,
      [&] {
        return fmt::format("the plant did not assign vehicle {} within {} s", vehicle_, options_.startup_timeout);
      });
}

void AgentNode::on_start() {
  const int index = Model::index_of_id(vehicle_);
  descriptions_.write(dds::vehicle_description(scenario_.model, index, described_, node_.origin()));
  node_.publish_status(dds::Phase::kStarting, 0, "waiting for the supervisor's run info and the plant");
  node_.wait_until(
      [&] { return node_.run_info().has_value(); }, options_.startup_timeout,
      [&] { return fmt::format("no run info from the supervisor within {} s", options_.startup_timeout); });
  dds::check_run_info(*node_.run_info(), scenario_, options_.clock, node_.name());
  node_.wait_for_match(commands_.writer(), 1, "the plant's command reader", options_.startup_timeout);
  node_.wait_for_match(*states_, 1, "the plant's state writer", options_.startup_timeout);
  if (node_.run_info()->recorder) deliver_description();
  node_.publish_status(dds::Phase::kReady, 0, "ready");
  wait_for_assignment();
  fmt::print(stderr, "{}: ready ({} run, {}), vehicle {} assigned (run {})\n", node_.name(),
             dds::clock_name(options_.clock), dds::middleware_name(node_.config().middleware), vehicle_,
             node_.run_id());
}

void AgentNode::deliver_description() {
  // The recorder summarises this vehicle's law from the description: it must
  // hold it before the run starts. Discovery matches each pair of endpoints
  // on its own, and a short lockstep run can end before it matches this one
  // (seen with the agent on Fast DDS and the recorder on Cyclone, under load).
  node_.wait_for_match(descriptions_.writer(), 1, "the recorder's vehicle description reader",
                       options_.startup_timeout);
  if (!node_.unlocked([&] { return descriptions_.writer().wait_for_acks(options_.startup_timeout); })) {
    throw std::runtime_error(fmt::format("{}: the recorder did not acknowledge vehicle {}'s description within {} s",
                                         node_.name(), vehicle_, options_.startup_timeout));
  }
}

void AgentNode::on_follow() {
  logic_.start_answering();
  struct Turn {
    AgentLogic& logic;
    bool done() const { return logic.finished(); }
    void before_pump() { logic.check_the_run(); }
    std::int64_t progress() const { return logic.answered(); }
    bool held() const { return logic.held(); }
    std::string stall(double bound) const { return logic.stall_reason(bound); }
    void after_pump() {}
  } turn{logic_};
  // The plant waits up to one step timeout for this agent; it waits two for the plant.
  dds::follow(node_, {options_.startup_timeout, 2.0 * options_.step_timeout, 0.25}, turn);
}

std::string AgentNode::on_done() {
  // The plant holds every answer, and the recorder every report, before DONE:
  // the plant ends the run, and the recorder writes it, on that word.
  node_.unlocked([&] { return commands_.writer().wait_for_acks(options_.step_timeout); });
  reports_.deliver(options_.step_timeout);
  const std::string report = logic_.done_report();
  note(report);
  return report;
}

void AgentNode::run() {
  // A refused agent does not fly the vehicle: its status is the flying agent's.
  dds::drive(node_, *this, {dds::Departure::kAfterTheSupervisor, dds::Departure::kAfterTheSupervisor},
             options_.startup_timeout);
}

}  // namespace barsim::bridge
