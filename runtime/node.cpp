#include "runtime/node.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "runtime/main_support.hpp"
#include "runtime/run_identity.hpp"

namespace barsim::dds {

std::vector<std::string> node_arguments(const NodeOptions& o, const std::filesystem::path& dds_config) {
  std::vector<std::string> args{o.scenario.string(),
                                "--domain",
                                std::to_string(o.domain),
                                "--dds-config",
                                dds_config.string(),
                                "--clock",
                                clock_name(o.clock),
                                "--startup-timeout",
                                fmt::format("{}", o.startup_timeout),
                                "--step-timeout",
                                fmt::format("{}", o.step_timeout),
                                "--liveliness-lease",
                                fmt::format("{}", o.liveliness_lease)};
  if (o.duration) {
    args.push_back("--duration");
    args.push_back(fmt::format("{}", *o.duration));
  }
  if (const std::string run_id = given_run_id(o); !run_id.empty()) {
    args.push_back("--run-id");
    args.push_back(run_id);
  }
  return args;
}

std::string given_run_id(const NodeOptions& options) {
  if (!options.run_id.empty()) return options.run_id;
  const char* env = std::getenv("BARSIM_RUN_ID");
  if (env == nullptr || *env == '\0') return "";
  if (const std::string problem = run_id_problem(env); !problem.empty()) {
    throw UsageError(fmt::format("$BARSIM_RUN_ID: {}", problem));
  }
  return env;
}

std::filesystem::path dds_config_path(const NodeOptions& options) {
  if (!options.dds_config.empty()) return options.dds_config;
  if (const char* env = std::getenv("BARSIM_DDS_CONFIG"); env != nullptr && *env != '\0') return env;
  return BARSIM_DEFAULT_DDS_CONFIG;
}

std::string read_dds_config(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error(
        fmt::format("cannot read the DDS configuration {}: barsim never runs on Cyclone's "
                    "defaults; give --dds-config or BARSIM_DDS_CONFIG",
                    path.string()));
  }
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

Scenario load_node_scenario(const NodeOptions& options) {
  Scenario s = load_scenario(options.scenario);
  if (options.duration) override_duration(s, *options.duration);
  return s;
}

std::string process_origin() {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  return fmt::format("{}@{}", getpid(), host);
}

namespace {

constexpr dds_attach_t kShutdownToken = -1;
constexpr dds_attach_t kWakeToken = -2;

/// Every loss waits this long before it stands, so that a freeze the watch
/// has not reported yet is not taken for the peer's death.
constexpr auto kLossGrace = std::chrono::milliseconds(100);
/// After a freeze, a lapsed peer that is alive is discovered again within
/// about half a second on the loopback config; it has the lease and this
/// much more to come back.
constexpr auto kRediscovery = std::chrono::seconds(1);

std::string count_word(size_t n) {
  static const char* words[] = {"no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine"};
  return n < 10 ? words[n] : std::to_string(n);
}

PeerClock::duration to_duration(double seconds) {
  return std::chrono::duration_cast<PeerClock::duration>(std::chrono::duration<double>(seconds));
}

}  // namespace

struct Node::ListenerSlot {
  Node* node;
  std::function<void()> take;
  dds_listener_t* listener;
  dds_entity_t reader;
};

Node::Node(const NodeOptions& options, ShutdownSignals& signals, Role role, int id, std::string name)
    : name_(std::move(name)),
      origin_(process_origin()),
      role_(role),
      id_(id),
      incarnation_(static_cast<std::uint32_t>(std::chrono::system_clock::now().time_since_epoch().count() ^
                                              static_cast<long>(getpid()))),
      lease_(options.liveliness_lease),
      domain_(options.domain),
      lock_(mutex_),
      participant_(options.domain, read_dds_config(dds_config_path(options)), options.liveliness_lease),
      shutdown_(participant_),
      wake_(participant_),
      waitset_(participant_),
      peers_([this](PeerClock::time_point lost_at) { return review_loss(lost_at); }),
      lobby_(participant_, kLobbyPartition),
      partitions_{&lobby_, nullptr},
      signals_(&signals) {
  signals.attach(shutdown_);
  waitset_.attach(shutdown_.handle(), kShutdownToken);
  waitset_.attach(wake_.handle(), kWakeToken);
  try {
    const auto& runs = subscribe(kRunTopic, [this](const auto& m, const auto& info) { on_run_info(m, info); },
                                 {.state_changes = true});
    run_id_ = given_run_id(options);
    if (run_id_.empty()) {
      run_id_ = role == Role::kSupervisor ? new_run_id() : join_the_run_on_the_domain(options, runs);
    }
    run_.emplace(participant_, run_partition(run_id_));
    partitions_.run = &*run_;
    subscribe(kStatusTopic,
              [this](const barsim_msg_Status& m, const dds_sample_info_t& dds_info) {
                const StatusMessage status = from_msg(m);
                const SampleInfo info = info_of(dds_info);
                peers_.update(status, info);
                if (status_hook_) status_hook_(status, info);
              },
              {.state_changes = true});
    status_.emplace(partitions_, kStatusTopic, options.liveliness_lease);
  } catch (...) {
    signals.detach(shutdown_);  // the destructor does not run
    throw;
  }
}

void Node::on_run_info(const barsim_msg_RunInfo& m, const dds_sample_info_t& info) {
  if (info.valid_data && info.instance_state == DDS_IST_ALIVE) {
    runs_.insert_or_assign(m.run_id, from_msg(m));
  } else if (info.instance_state != DDS_IST_ALIVE) {
    runs_.erase(m.run_id);  // its supervisor left or died
  }
}

std::optional<RunAnnouncement> Node::run_info() const {
  const auto it = runs_.find(run_id_);
  return it == runs_.end() ? std::nullopt : std::optional(it->second);
}

std::string Node::join_the_run_on_the_domain(const NodeOptions& options, const Subscription<barsim_msg_RunInfo>& runs) {
  // Every supervisor has one announcement writer: once as many runs are known
  // as writers are matched, every supervisor discovered so far has been heard.
  wait_until([&] { return !runs_.empty() && runs.reader().matched() <= static_cast<std::int32_t>(runs_.size()); },
             options.startup_timeout,
             [&] {
               return fmt::format(
                   "no run announced on domain {} within {} s: start barsim-supervisor, or pass "
                   "--run-id",
                   domain_, options.startup_timeout);
             });
  if (runs_.size() == 1) return runs_.begin()->first;
  std::vector<std::string> seen;
  for (const auto& [run_id, run] : runs_) seen.push_back(fmt::format("{} (supervisor {})", run_id, run.supervisor));
  const std::string last = seen.back();
  seen.pop_back();
  throw UsageError(fmt::format("{}: {} runs on domain {}: {} and {}; pass --run-id", name_, count_word(runs_.size()),
                               domain_, fmt::join(seen, ", "), last));
}

LossReview Node::review_loss(PeerClock::time_point lost_at) const {
  const std::optional<FreezeWatch::Freeze> freeze = freeze_.last();
  const bool after_a_freeze =
      freeze && lost_at >= freeze->ended - kLossGrace && lost_at <= freeze->ended + to_duration(lease_);
  if (!after_a_freeze) return {lost_at + kLossGrace, ""};
  const auto wait = to_duration(lease_) + kRediscovery;
  return {
      freeze->ended + wait,
      fmt::format(" after this process had not run for {:.1f} s, and it did not come back within {:.1f} s",
                  std::chrono::duration<double>(freeze->length).count(), std::chrono::duration<double>(wait).count())};
}

Node::~Node() {
  signals_->detach(shutdown_);
  stop_listening();
  lock_.unlock();
  subscriptions_.clear();
}

void Node::stop_listening() {
  if (listeners_.empty()) return;
  unlocked([&] {
    for (const auto& slot : listeners_) {
      dds_set_listener(slot->reader, nullptr);
      dds_delete_listener(slot->listener);
    }
    return true;
  });
  listeners_.clear();
}

void Node::attach_listener(dds_entity_t reader, std::function<void()> take) {
  auto slot = std::make_unique<ListenerSlot>(ListenerSlot{this, std::move(take), dds_create_listener(nullptr), reader});
  dds_lset_data_available_arg(slot->listener, &Node::on_data_available, slot.get(), false);
  check(dds_set_listener(reader, slot->listener), "set listener");
  ListenerSlot& installed = *slot;
  listeners_.push_back(std::move(slot));
  installed.take();  // samples that arrived before the listener was set
}

void Node::on_data_available(dds_entity_t, void* arg) {
  auto* slot = static_cast<ListenerSlot*>(arg);
  Node& node = *slot->node;
  std::lock_guard lock(node.mutex_);
  if (node.listener_failure_) return;
  try {
    slot->take();
    if (node.reaction_) node.reaction_();
  } catch (...) {
    node.listener_failure_ = std::current_exception();
    node.notify();
  }
}

void Node::notify() { wake_.trigger(); }

void Node::pump(double timeout) {
  const std::vector<dds_attach_t> triggered = unlocked([&] { return waitset_.wait(timeout); });
  if (listener_failure_) std::rethrow_exception(listener_failure_);
  for (dds_attach_t token : triggered) {
    if (token == kWakeToken) check(dds_set_guardcondition(wake_.handle(), false), "reset guard condition");
    if (token >= 0) handlers_[static_cast<size_t>(token)]();
  }
  for (dds_attach_t token : batched_) handlers_[static_cast<size_t>(token)]();
}

void Node::publish_status(Phase phase, std::int64_t step, const std::string& message) {
  status_->write(to_msg(StatusMessage{role_, id_, incarnation_, phase, step, origin_, message}));
}

void check_run_info(const RunAnnouncement& run, const Scenario& scenario, ClockMode clock, const std::string& who) {
  const auto mismatch = [&](const std::string& what, const std::string& theirs, const std::string& ours) {
    throw std::runtime_error(
        fmt::format("{}: the supervisor of run {} ({}) runs {} = {}, but this process has {} = "
                    "{}: start every process with the same scenario and options",
                    who, run.run_id, run.supervisor, what, theirs, what, ours));
  };
  if (scenario.name != run.scenario) mismatch("scenario", run.scenario, scenario.name);
  const int ours = clock == ClockMode::kLockstep ? barsim_msg_RUN_CLOCK_LOCKSTEP : barsim_msg_RUN_CLOCK_REALTIME;
  if (run.clock != ours) {
    mismatch("clock", run.clock == barsim_msg_RUN_CLOCK_LOCKSTEP ? "lockstep" : "realtime", clock_name(clock));
  }
  if (run.control_period != scenario.simulation.control_period) {
    mismatch("control_period", fmt::format("{}", run.control_period),
             fmt::format("{}", scenario.simulation.control_period));
  }
  if (run.last_step != scenario.simulation.steps()) {
    mismatch("last step", fmt::format("{}", run.last_step), fmt::format("{}", scenario.simulation.steps()));
  }
}

}  // namespace barsim::dds
