// The Fast DDS participant behind barsim's middleware interface
// (runtime/transport/middleware.hpp), and the listener each of its readers
// has: what endpoints.hpp and participant.cpp share.
#pragma once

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
#include <optional>
#include <stdexcept>

#include "runtime/transport/fastdds/convert.hpp"
#include "runtime/transport/fastdds/entities.hpp"
#include "runtime/transport/fastdds/peer_names.hpp"
#include "runtime/transport/fastdds/qos.hpp"
#include "runtime/transport/fastdds/shm_segments.hpp"
#include "runtime/transport/fastdds/wire.hpp"
#include "runtime/transport/middlewares.hpp"

namespace barsim::dds::fastdds {

namespace fdds = eprosima::fastdds::dds;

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

inline HandleKey key_of(const fdds::InstanceHandle_t& handle) {
  HandleKey key;
  std::memcpy(key.data(), static_cast<const eprosima::fastrtps::rtps::octet*>(handle.value), key.size());
  return key;
}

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
  /// The data sharing the configuration asks of a writer (reader) of T's topic.
  template <typename T>
  TopicSharing sharing(const TopicSharing& asked) const;

  bool shares_memory_ = false;  ///< the configuration has the shared-memory transport
  fdds::DomainParticipant* participant_ = nullptr;
  std::optional<SharingLock> sharing_lock_;  ///< while shares_memory_
  fdds::Publisher* lobby_publisher_ = nullptr;
  fdds::Subscriber* lobby_subscriber_ = nullptr;
  fdds::Publisher* run_publisher_ = nullptr;
  fdds::Subscriber* run_subscriber_ = nullptr;
  TopicSharing writer_sharing_;  ///< as the data_writer profile "barsim" asks (none: off)
  TopicSharing reader_sharing_;  ///< as the data_reader profile "barsim" asks
  std::map<std::string, fdds::Topic*> topics_;
  std::mutex mutex_;
  std::condition_variable woken_up_;
  bool woken_ = false;
  std::vector<Reader*> ready_;
  std::vector<ListenedReader*> listening_;
};

}  // namespace barsim::dds::fastdds
