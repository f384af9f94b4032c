// barsim's middleware interface (runtime/transport/middleware.hpp) on Fast DDS: one
// domain participant from the "barsim" participant profile of the given
// XML, a publisher and a subscriber per partition (the lobby and the run's),
// the typed endpoints of wire.hpp, and one DataReaderListener per reader
// that wakes the node's wait() or runs the node's handler.

#include "runtime/transport/fastdds/participant.hpp"

#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include <sstream>

#include "runtime/transport/fastdds/endpoints.hpp"

namespace barsim::dds::fastdds {
namespace {

/// The participant profile a Fast DDS configuration must have.
constexpr const char* kProfile = "barsim";

/// Loads a configuration's profiles once per process (Fast DDS keeps them in
/// its factory; loading a profile name twice is an error).
void load_profiles(const std::string& config_xml) {
  static std::mutex mutex;
  static std::string loaded;
  std::lock_guard lock(mutex);
  if (!loaded.empty()) {
    if (loaded != config_xml) {
      throw FastddsError("this process has loaded another Fast DDS configuration: one configuration per process");
    }
    return;
  }
  const ResolvedPeers resolved = resolve_peer_names(config_xml);
  for (const std::string& name : resolved.skipped) {
    fmt::print(stderr,
               "Fast DDS: the initial peer \"{}\" does not resolve (yet); left out: a participant there that starts "
               "later finds this one\n",
               name);
  }
  check(fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_string(resolved.config_xml.data(),
                                                                                 resolved.config_xml.size()),
        "load the Fast DDS configuration");
  loaded = config_xml;
}

fdds::PublisherQos publisher_qos(const std::string& partition) {
  fdds::PublisherQos qos;
  qos.partition().push_back(partition.c_str());
  return qos;
}

fdds::SubscriberQos subscriber_qos(const std::string& partition) {
  fdds::SubscriberQos qos;
  qos.partition().push_back(partition.c_str());
  return qos;
}

/// The data sharing of a QoS profile (Publisher::get_datawriter_qos_from_profile, ...): asked
/// unless the configuration has no such profile or it turns data sharing off.
template <typename Qos, typename Entity>
TopicSharing profile_sharing(Entity* entity, ReturnCode (Entity::*from_profile)(const std::string&, Qos&) const) {
  Qos qos;
  TopicSharing sharing;
  if ((entity->*from_profile)(kProfile, qos) != ReturnCode::RETCODE_OK) return sharing;
  sharing.asked = qos.data_sharing().kind() != fdds::OFF;
  sharing.policy = qos.data_sharing();
  return sharing;
}

fdds::DomainParticipantQos participant_qos(const ParticipantConfig& config) {
  load_profiles(config.config_text);
  fdds::DomainParticipantQos qos;
  if (fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(kProfile, qos) !=
      ReturnCode::RETCODE_OK) {
    throw FastddsError(fmt::format("the Fast DDS configuration has no participant profile named \"{}\"", kProfile));
  }
  if (config.lease_seconds > 0.0) {
    // The others drop this participant after the lease; it announces itself eight times per lease, so that a
    // loaded machine delaying one or two announcements does not make it look dead.
    qos.wire_protocol().builtin.discovery_config.leaseDuration = duration_from_seconds(config.lease_seconds);
    qos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod =
        duration_from_seconds(config.lease_seconds / 8.0);
  }
  return qos;
}

/// Whether a participant has Fast DDS's shared-memory transport (its own, or among the built-in ones).
bool shares_memory(const fdds::DomainParticipantQos& qos) {
  if (qos.transport().use_builtin_transports) return true;
  return std::any_of(qos.transport().user_transports.begin(), qos.transport().user_transports.end(), [](const auto& t) {
    return dynamic_cast<const eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(t.get()) != nullptr;
  });
}

std::string printed(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  std::ostringstream out;
  out << prefix;
  return out.str();
}

}  // namespace

FastddsParticipant::FastddsParticipant(const ParticipantConfig& config) {
  fdds::DomainParticipantFactory* factory = fdds::DomainParticipantFactory::get_instance();
  const fdds::DomainParticipantQos qos = participant_qos(config);
  shares_memory_ = shares_memory(qos);
  std::optional<DeadPortReservation> reserved;  // while Fast DDS picks its port (shm_segments.hpp)
  if (shares_memory_) {
    (void)remove_dead_segments();  // what a killed process left
    reserved.emplace();
  }
  participant_ = made(factory->create_participant(config.domain, qos),
                      fmt::format("create participant in domain {}", config.domain));
  reserved.reset();
  try {
    if (shares_memory_) sharing_lock_.emplace(printed(participant_->guid().guidPrefix));
    lobby_publisher_ = made(participant_->create_publisher(publisher_qos(kLobbyPartition)), "create publisher");
    lobby_subscriber_ = made(participant_->create_subscriber(subscriber_qos(kLobbyPartition)), "create subscriber");
    writer_sharing_ = profile_sharing(lobby_publisher_, &fdds::Publisher::get_datawriter_qos_from_profile);
    reader_sharing_ = profile_sharing(lobby_subscriber_, &fdds::Subscriber::get_datareader_qos_from_profile);
  } catch (...) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw;
  }
}

FastddsParticipant::~FastddsParticipant() {
  stop_listeners();
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  sharing_lock_.reset();
  if (shares_memory_) (void)remove_dead_segments();
}

void FastddsParticipant::join_run(const std::string& partition) {
  if (run_publisher_ != nullptr) throw std::logic_error("a participant joins one run only");
  run_publisher_ = made(participant_->create_publisher(publisher_qos(partition)), "create publisher in " + partition);
  run_subscriber_ =
      made(participant_->create_subscriber(subscriber_qos(partition)), "create subscriber in " + partition);
}

fdds::Publisher* FastddsParticipant::publisher(Scope scope) const {
  if (scope == Scope::kLobby) return lobby_publisher_;
  if (run_publisher_ == nullptr) throw std::logic_error("a topic of the run before the participant joined it");
  return run_publisher_;
}

fdds::Subscriber* FastddsParticipant::subscriber(Scope scope) const {
  if (scope == Scope::kLobby) return lobby_subscriber_;
  if (run_subscriber_ == nullptr) throw std::logic_error("a topic of the run before the participant joined it");
  return run_subscriber_;
}

template <typename T>
fdds::Topic* FastddsParticipant::topic(const TopicSpec<T>& spec) {
  if (const auto it = topics_.find(spec.name); it != topics_.end()) return it->second;
  fdds::TypeSupport type(new typename Wire<T>::PubSubType());
  check(type.register_type(participant_), fmt::format("register type {}", type.get_type_name()));
  fdds::Topic* created = made(participant_->create_topic(spec.name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT),
                              fmt::format("create topic {}", spec.name));
  topics_.emplace(spec.name, created);
  return created;
}

template <typename T>
TopicSharing FastddsParticipant::sharing(const TopicSharing& asked) const {
  TopicSharing sharing = asked;
  sharing.keyed = typename Wire<T>::PubSubType().m_isGetKeyDefined;
  return sharing;
}

template <typename T>
std::unique_ptr<Writer<T>> FastddsParticipant::make_writer(const TopicSpec<T>& spec, double liveliness_lease) {
  return std::make_unique<FastddsWriter<T>>(publisher(spec.scope), topic(spec),
                                            writer_qos(spec.delivery, liveliness_lease, sharing<T>(writer_sharing_)));
}

template <typename T>
std::unique_ptr<Reader> FastddsParticipant::make_reader(const TopicSpec<T>& spec, ReaderOptions options,
                                                        SampleHandler<T> handler) {
  const fdds::DataReaderQos qos = reader_qos(spec.delivery, options.newest_only, sharing<T>(reader_sharing_));
  return std::make_unique<FastddsReader<T>>(*this, subscriber(spec.scope), topic(spec), qos, std::move(options),
                                            std::move(handler));
}

std::vector<Reader*> FastddsParticipant::wait(double timeout_seconds) {
  std::unique_lock lock(mutex_);
  const auto until_woken = [&] { return woken_ || !ready_.empty(); };
  if (timeout_seconds > 1e9) {
    woken_up_.wait(lock, until_woken);
  } else {
    woken_up_.wait_for(lock, std::chrono::duration<double>(std::max(0.0, timeout_seconds)), until_woken);
  }
  woken_ = false;
  return std::exchange(ready_, {});
}

void FastddsParticipant::wake() {
  {
    std::lock_guard lock(mutex_);
    woken_ = true;
  }
  woken_up_.notify_all();
}

void FastddsParticipant::ready(Reader* reader) {
  {
    std::lock_guard lock(mutex_);
    if (std::find(ready_.begin(), ready_.end(), reader) == ready_.end()) ready_.push_back(reader);
  }
  woken_up_.notify_all();
}

void FastddsParticipant::listening(ListenedReader* reader) {
  std::lock_guard lock(mutex_);
  listening_.push_back(reader);
}

void FastddsParticipant::forget(Reader* reader) {
  std::lock_guard lock(mutex_);
  std::erase(ready_, reader);
  std::erase(listening_, static_cast<ListenedReader*>(reader));
}

void FastddsParticipant::stop_listeners() {
  std::vector<ListenedReader*> readers;
  {
    std::lock_guard lock(mutex_);
    readers = listening_;
  }
  for (ListenedReader* r : readers) r->stop_listening();  // each waits for its listener in flight
}

void FastddsParticipant::resumed() {
  // A peer that dropped this participant while it was frozen (its lease
  // lapsed there) discovers it again, but this participant, which may have
  // heard the peer's announcements queued in its socket before its own
  // lease check ran, kept the peer and the state of its discovery writers
  // towards the peer's discovery readers. An announcement the peer had
  // acknowledged before the freeze is then never sent again when the peer's
  // new reader proxy asks for it (Fast DDS 2.9 ReaderProxy::requested_changes_set
  // sends neither the sample nor a gap for a sequence number at or below
  // what was acknowledged; the reset for a peer that lost us runs only on
  // its preemptive ACKNACK, which a heartbeat of ours can overtake), and the
  // peer's discovery reader, which delivers in order, waits for it for ever:
  // the peer never matches this process's readers (seen: the plant matched
  // a frozen agent's writers again but never its readers, asked for
  // announcement 1 every second, and the agent never heard of its vehicle
  // again; 4 freezes of an agent in 30). Announcing every endpoint again replaces each
  // announcement by a new one: the peer's reader skips the old sequence
  // numbers, which have left the history, and matches every endpoint again.
  // Peers that never lost this participant only see their QoS "changed".
  for (fdds::Subscriber* subscriber : {lobby_subscriber_, run_subscriber_}) {
    if (subscriber == nullptr) continue;
    std::vector<fdds::DataReader*> readers;
    if (subscriber->get_datareaders(readers) != ReturnCode::RETCODE_OK) continue;
    for (fdds::DataReader* reader : readers) (void)reader->set_qos(reader->get_qos());
  }
  for (fdds::Publisher* publisher : {lobby_publisher_, run_publisher_}) {
    if (publisher == nullptr) continue;
    std::vector<fdds::DataWriter*> writers;
    if (!publisher->get_datawriters(writers)) continue;
    for (fdds::DataWriter* writer : writers) (void)writer->set_qos(writer->get_qos());
  }
}

std::unique_ptr<Participant> open_participant(const ParticipantConfig& config) {
  return std::make_unique<FastddsParticipant>(config);
}

}  // namespace barsim::dds::fastdds
