// barsim's middleware interface (runtime/middleware.hpp) on Fast DDS: one
// domain participant from the "barsim" participant profile of the given
// XML, a publisher and a subscriber per partition (the lobby and the run's),
// the typed endpoints of wire.hpp, and one DataReaderListener per reader
// that wakes the node's wait() or runs the node's handler.

#include <fmt/format.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <array>
#include <condition_variable>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>

#include "runtime/fastdds/convert.hpp"
#include "runtime/fastdds/entities.hpp"
#include "runtime/fastdds/peer_names.hpp"
#include "runtime/fastdds/qos.hpp"
#include "runtime/fastdds/wire.hpp"
#include "runtime/middlewares.hpp"

namespace barsim::dds::fastdds {
namespace {

namespace fdds = eprosima::fastdds::dds;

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

/// A reader's Fast DDS listener: forwards data-available to the reader's
/// owner, and a writer that went away (unmatched, or its liveliness lost) or
/// came back (matched again, or alive again), once started and not after
/// stop(), which waits for a forward in flight (Fast DDS's removing a
/// listener does not).
class Forwarder final : public fdds::DataReaderListener {
 public:
  /// writer_changed(writer, back): back false when it went away, true when it came (back).
  Forwarder(std::function<void()> data, std::function<void(const fdds::InstanceHandle_t&, bool)> writer_changed)
      : data_(std::move(data)), writer_changed_(std::move(writer_changed)) {}
  void on_data_available(fdds::DataReader*) override {
    std::lock_guard lock(mutex_);
    if (active_) data_();
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) override {
    if (status.current_count_change < 0) changed(status.last_publication_handle, false);
    if (status.current_count_change > 0) changed(status.last_publication_handle, true);
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& status) override {
    if (status.not_alive_count_change > 0) changed(status.last_publication_handle, false);
    if (status.alive_count_change > 0) changed(status.last_publication_handle, true);
  }
  void start() {
    std::lock_guard lock(mutex_);
    active_ = true;
  }
  void stop() {
    std::lock_guard lock(mutex_);
    active_ = false;
  }

 private:
  void changed(const fdds::InstanceHandle_t& writer, bool back) {
    std::lock_guard lock(mutex_);
    if (active_) writer_changed_(writer, back);
  }
  std::mutex mutex_;
  bool active_ = false;
  std::function<void()> data_;
  std::function<void(const fdds::InstanceHandle_t&, bool)> writer_changed_;
};

using HandleKey = std::array<std::uint8_t, 16>;

HandleKey key_of(const fdds::InstanceHandle_t& handle) {
  HandleKey key;
  std::memcpy(key.data(), static_cast<const eprosima::fastrtps::rtps::octet*>(handle.value), key.size());
  return key;
}

}  // namespace

class FastddsParticipant;

/// What the participant knows of its readers: the wait() set and the listeners.
class ListenedReader : public Reader {
 public:
  virtual void stop_listening() = 0;
};

class FastddsParticipant final : public EndpointFactories<FastddsParticipant> {
 public:
  explicit FastddsParticipant(const ParticipantConfig& config);
  ~FastddsParticipant() override;

  void join_run(const std::string& partition) override;

  std::vector<Reader*> wait(double timeout_seconds) override;
  void wake() override;
  void stop_listeners() override;
  void resumed() override;

  /// A Wake::kOnData reader has data (from Fast DDS's thread).
  void ready(Reader* reader);
  /// A kListener reader's listener, for stop_listeners().
  void listening(ListenedReader* reader);
  /// A reader going away.
  void forget(Reader* reader);

 private:
  friend class EndpointFactories<FastddsParticipant>;
  template <typename T>
  std::unique_ptr<Writer<T>> make_writer(const TopicSpec<T>& topic, double liveliness_lease);
  template <typename T>
  std::unique_ptr<Reader> make_reader(const TopicSpec<T>& topic, ReaderOptions options, SampleHandler<T> handler);
  /// The topic (made once, its type registered once).
  template <typename T>
  fdds::Topic* topic(const TopicSpec<T>& spec);
  fdds::Publisher* publisher(Scope scope) const;
  fdds::Subscriber* subscriber(Scope scope) const;

  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* lobby_publisher_ = nullptr;
  fdds::Subscriber* lobby_subscriber_ = nullptr;
  fdds::Publisher* run_publisher_ = nullptr;
  fdds::Subscriber* run_subscriber_ = nullptr;
  std::map<std::string, fdds::Topic*> topics_;
  std::mutex mutex_;
  std::condition_variable woken_up_;
  bool woken_ = false;
  std::vector<Reader*> ready_;
  std::vector<ListenedReader*> listening_;
};

namespace {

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

template <typename T>
class FastddsWriter final : public Writer<T> {
 public:
  FastddsWriter(fdds::Publisher* publisher, fdds::Topic* topic, const fdds::DataWriterQos& qos)
      : publisher_(publisher),
        topic_(topic->get_name()),
        writer_(made(publisher->create_datawriter(topic, qos), "create writer on " + topic_)) {}
  ~FastddsWriter() override { publisher_->delete_datawriter(writer_); }
  FastddsWriter(const FastddsWriter&) = delete;
  FastddsWriter& operator=(const FastddsWriter&) = delete;

  void write(const T& sample) override {
    wire_ = to_msg(sample);
    if (!writer_->write(&wire_)) {
      throw FastddsError(fmt::format("write {}: refused (its history stayed full for the max blocking time)", topic_));
    }
  }
  std::int32_t matched() const override {
    fdds::PublicationMatchedStatus status;
    check(writer_->get_publication_matched_status(status), "publication matched status of " + topic_);
    return status.current_count;
  }
  bool wait_for_acks(double seconds) override {
    const ReturnCode rc = writer_->wait_for_acknowledgments(duration_from_seconds(seconds));
    // Fast DDS 2.9 answers a wait that ran out with RETCODE_ERROR, not TIMEOUT (DataWriter.hpp:
    // "RETCODE_ERROR otherwise"): seen in CI as a bridge's final status "failing" after a
    // completed run, where Cyclone returns false.
    if (rc == ReturnCode::RETCODE_TIMEOUT || rc == ReturnCode::RETCODE_ERROR) return false;
    check(rc, "wait for acknowledgements on " + topic_);
    return true;
  }

 private:
  fdds::Publisher* publisher_;
  std::string topic_;
  fdds::DataWriter* writer_;
  typename Wire<T>::Type wire_;
};

/// Fast DDS does not hand a reader the instance changes of a writer that
/// went away (no sample without data, as Cyclone gives): a reader that asks
/// for state changes keeps each instance's last sample and writer, and when
/// that writer is unmatched or loses its liveliness, hands over the
/// instance's change itself (valid_data false, not alive).
///
/// Nor does it hand over that sample again when the same writer comes back:
/// a writer whose participant's lease lapsed (its process was frozen for
/// longer than the lease) and that is discovered again. Cyclone delivers a
/// transient-local writer's sample to the reader again and the instance is
/// alive; Fast DDS 2.9 keeps, for a writer removed by a lease
/// (RTPSReader::may_remove_history_record), the last sequence number it
/// delivered and starts the writer's new proxy there
/// (StatefulReader::matched_writer_add), so the sample never comes again
/// and the instance stays not alive until the writer writes a new one (a
/// process that was frozen mid-run, its status unchanged, looked lost for
/// ever). So when a writer whose instances went not-alive is matched again,
/// or alive again, the reader hands their last samples over again itself
/// (valid, alive), as Cyclone does; unless a newer sample came first.
template <typename T>
class FastddsReader final : public ListenedReader {
 public:
  FastddsReader(FastddsParticipant& owner, fdds::Subscriber* subscriber, fdds::Topic* topic,
                const fdds::DataReaderQos& qos, ReaderOptions options, SampleHandler<T> handler)
      : owner_(owner),
        subscriber_(subscriber),
        topic_(topic->get_name()),
        handler_(std::move(handler)),
        state_changes_(options.state_changes),
        notify_(forward(options)),
        forwarder_([this] { notify_(); },
                   [this](const fdds::InstanceHandle_t& writer, bool back) { writer_changed(writer, back); }),
        reader_(
            made(subscriber->create_datareader(topic, qos, &forwarder_, mask(options)), "create reader on " + topic_)) {
    if (options.wake == Wake::kListener) owner_.listening(this);
    forwarder_.start();
  }
  ~FastddsReader() override {
    forwarder_.stop();
    owner_.forget(this);
    subscriber_->delete_datareader(reader_);
  }
  FastddsReader(const FastddsReader&) = delete;
  FastddsReader& operator=(const FastddsReader&) = delete;

  int take() override {
    int handled = 0;
    fdds::SampleInfo info;
    while (reader_->take_next_sample(&wire_, &info) == ReturnCode::RETCODE_OK) {
      if (!info.valid_data) {
        if (!state_changes_) continue;
        wire_ = typename Wire<T>::Type();  // an instance change carries only its key
        (void)reader_->get_key_value(&wire_, info.instance_handle);
      }
      ++handled;
      const T sample = from_msg(wire_);
      const bool alive = info.instance_state == fdds::ALIVE_INSTANCE_STATE;
      const SampleInfo given{info.valid_data, alive, info.source_timestamp.to_ns()};
      if (state_changes_) {
        const HandleKey instance = key_of(info.instance_handle);
        if (info.valid_data && alive) {
          instances_.insert_or_assign(instance, Written{key_of(info.publication_handle), sample, given});
        } else {
          instances_.erase(instance);
        }
        lapsed_.erase(instance);  // newer than what went not-alive with its writer
      }
      handler_(sample, given);
    }
    return handled + hand_over_writer_changes();
  }
  std::int32_t matched() const override {
    fdds::SubscriptionMatchedStatus status;
    check(reader_->get_subscription_matched_status(status), "subscription matched status of " + topic_);
    return status.current_count;
  }
  void stop_listening() override { forwarder_.stop(); }

 private:
  struct Written {
    HandleKey writer;
    T last;
    SampleInfo info;  ///< as last handed over with it
  };

  static fdds::StatusMask mask(const ReaderOptions& options) {
    fdds::StatusMask m = options.wake == Wake::kBatch ? fdds::StatusMask::none() : fdds::StatusMask::data_available();
    if (options.state_changes) m << fdds::StatusMask::subscription_matched() << fdds::StatusMask::liveliness_changed();
    return m;
  }

  std::function<void()> forward(ReaderOptions& options) {
    switch (options.wake) {
      case Wake::kOnData:
        return [this] { owner_.ready(this); };
      case Wake::kListener:
        return [this, on_data = std::move(options.on_data)] {
          if (!on_data(*this)) owner_.ready(this);  // its owner is busy: its next wait() takes it
        };
      case Wake::kBatch:
        break;
    }
    return [] {};
  }

  /// From Fast DDS's thread: the writer's instances change at the next take().
  void writer_changed(const fdds::InstanceHandle_t& writer, bool back) {
    if (!state_changes_) return;
    {
      std::lock_guard lock(changes_mutex_);
      changes_.push_back({key_of(writer), back});
    }
    notify_();
  }

  /// The writers that went away or came back since the last take(), in
  /// order: a writer gone takes its live instances to lapsed_ (handed over
  /// not alive), one back brings its lapsed instances back (their last
  /// samples handed over again, alive).
  int hand_over_writer_changes() {
    std::vector<std::pair<HandleKey, bool>> changes;
    {
      std::lock_guard lock(changes_mutex_);
      changes.swap(changes_);
    }
    int handled = 0;
    for (const auto& [writer, back] : changes) {
      auto& from = back ? lapsed_ : instances_;
      auto& to = back ? instances_ : lapsed_;
      for (auto it = from.begin(); it != from.end();) {
        if (it->second.writer != writer) {
          ++it;
          continue;
        }
        ++handled;
        handler_(it->second.last, back ? it->second.info : SampleInfo{false, false, 0});
        to.insert_or_assign(it->first, std::move(it->second));
        it = from.erase(it);
      }
    }
    return handled;
  }

  FastddsParticipant& owner_;
  fdds::Subscriber* subscriber_;
  std::string topic_;
  SampleHandler<T> handler_;
  bool state_changes_;
  std::function<void()> notify_;  ///< wakes the owner (kOnData), runs its handler (kListener), or nothing (kBatch)
  Forwarder forwarder_;
  fdds::DataReader* reader_;
  typename Wire<T>::Type wire_;
  std::map<HandleKey, Written> instances_;  ///< state changes: each live instance's writer and last sample
  std::map<HandleKey, Written> lapsed_;     ///< ... and each instance whose writer went away, until it is back
  std::mutex changes_mutex_;
  std::vector<std::pair<HandleKey, bool>>
      changes_;  ///< writers that went away (false) or came back, from Fast DDS's thread
};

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

}  // namespace

FastddsParticipant::FastddsParticipant(const ParticipantConfig& config) {
  fdds::DomainParticipantFactory* factory = fdds::DomainParticipantFactory::get_instance();
  participant_ = made(factory->create_participant(config.domain, participant_qos(config)),
                      fmt::format("create participant in domain {}", config.domain));
  try {
    lobby_publisher_ = made(participant_->create_publisher(publisher_qos(kLobbyPartition)), "create publisher");
    lobby_subscriber_ = made(participant_->create_subscriber(subscriber_qos(kLobbyPartition)), "create subscriber");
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
std::unique_ptr<Writer<T>> FastddsParticipant::make_writer(const TopicSpec<T>& spec, double liveliness_lease) {
  return std::make_unique<FastddsWriter<T>>(publisher(spec.scope), topic(spec),
                                            writer_qos(spec.delivery, liveliness_lease));
}

template <typename T>
std::unique_ptr<Reader> FastddsParticipant::make_reader(const TopicSpec<T>& spec, ReaderOptions options,
                                                        SampleHandler<T> handler) {
  const fdds::DataReaderQos qos = reader_qos(spec.delivery, options.newest_only);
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
