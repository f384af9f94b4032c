// A small C++ layer over the Cyclone DDS C API: RAII entities, a QoS
// builder, topics, readers and writers of the generated wire types,
// waitsets. Every return code is checked and reported with dds_strretcode.
// Deleting a participant deletes every entity created under it.
#pragma once

#include <dds/dds.h>

#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/transport/middleware.hpp"

namespace barsim::dds::cyclone {

class DdsError : public MiddlewareError {
 public:
  using MiddlewareError::MiddlewareError;
};

/// Returns rc, or throws DdsError "what: <dds_strretcode(rc)>" when rc < 0.
dds_return_t check(dds_return_t rc, std::string_view what);
/// The same with "action topic" as what, put together only on failure (for
/// the per-sample calls, which allocate nothing).
dds_return_t check(dds_return_t rc, std::string_view action, std::string_view topic);

/// Seconds to a DDS duration (infinite for non-finite or huge values).
dds_duration_t duration_from_seconds(double seconds);

/// Owns one entity handle.
class Entity {
 public:
  Entity() = default;
  Entity(dds_entity_t handle, std::string_view what);
  ~Entity();
  Entity(Entity&& other) noexcept;
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  dds_entity_t handle() const { return handle_; }

 private:
  dds_entity_t handle_ = 0;
};

class Qos {
 public:
  Qos();
  ~Qos();
  Qos(Qos&& other) noexcept;
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;

  Qos& reliable(double max_blocking_seconds = 10.0);
  Qos& best_effort();
  Qos& keep_all();
  Qos& keep_last(int32_t depth);
  Qos& transient_local();
  /// A transient-local writer hands late joiners its whole history, not only
  /// the last sample per instance (Cyclone takes that depth from the
  /// durability-service history, which defaults to keep-last 1).
  Qos& late_joiners_get_all();
  Qos& durability_volatile();
  Qos& deadline(double seconds);
  Qos& liveliness_automatic(double lease_seconds);
  /// A publisher's or subscriber's one partition.
  Qos& partition(const std::string& name);
  /// A participant's property (DDS Security's dds.sec.* settings).
  Qos& property(const std::string& name, const std::string& value);
  const dds_qos_t* get() const { return qos_; }

 private:
  dds_qos_t* qos_;
};

/// A participant in a domain created from an explicit configuration (never
/// Cyclone's defaults). The participants of one domain in a process share it
/// (they must give the same configuration); it is deleted with the last.
class DomainParticipant {
 public:
  /// config_xml is the text of a Cyclone configuration file. lease_seconds
  /// > 0: the participant's lease (a Cyclone extension of the liveliness
  /// QoS), after which the others drop a participant they no longer hear
  /// from, with its readers and writers; otherwise the configured default.
  /// properties: name and value of participant QoS properties (DDS Security).
  DomainParticipant(dds_domainid_t domain, const std::string& config_xml, double lease_seconds = 0.0,
                    const std::vector<std::pair<std::string, std::string>>& properties = {});
  dds_entity_t handle() const { return participant_.handle(); }
  dds_domainid_t domain_id() const { return domain_id_; }

 private:
  dds_domainid_t domain_id_;
  std::shared_ptr<Entity> domain_;  // destroyed last; shared by the participants of one domain in this process
  Entity participant_;
};

/// A participant's publisher and subscriber in one DDS partition: readers and
/// writers created in it match only those of the same partition, so two runs
/// can share a domain without seeing each other's samples.
class Partition {
 public:
  Partition(const DomainParticipant& participant, const std::string& name);
  dds_entity_t participant() const { return participant_; }
  dds_entity_t publisher() const { return publisher_.handle(); }
  dds_entity_t subscriber() const { return subscriber_.handle(); }
  const std::string& name() const { return name_; }

 private:
  dds_entity_t participant_;
  std::string name_;
  Entity publisher_;
  Entity subscriber_;
};

/// Maps a generated C type to its topic descriptor; specialised in wire.hpp.
template <typename T>
struct TopicTraits;

template <typename T>
class WireTopic {
 public:
  WireTopic(const Partition& partition, const std::string& name, const Qos& qos)
      : name_(name),
        entity_(
            dds_create_topic(partition.participant(), TopicTraits<T>::descriptor(), name.c_str(), qos.get(), nullptr),
            "create topic " + name) {}
  dds_entity_t handle() const { return entity_.handle(); }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  Entity entity_;
};

template <typename T>
class WireWriter {
 public:
  WireWriter(const Partition& partition, const WireTopic<T>& topic, const Qos& qos)
      : topic_(topic.name()),
        entity_(dds_create_writer(partition.publisher(), topic.handle(), qos.get(), nullptr),
                "create writer on " + topic.name()) {}

  void write(const T& sample) { check(dds_write(entity_.handle(), &sample), "write", topic_); }

  /// Number of readers currently matched.
  int32_t matched() const {
    dds_publication_matched_status_t s;
    check(dds_get_publication_matched_status(entity_.handle(), &s), "publication matched status of", topic_);
    return static_cast<int32_t>(s.current_count);
  }

  /// Blocks until every matched reliable reader acknowledged what was written.
  /// Returns false on timeout.
  bool wait_for_acks(double seconds) {
    const dds_return_t rc = dds_wait_for_acks(entity_.handle(), duration_from_seconds(seconds));
    if (rc == DDS_RETCODE_TIMEOUT) return false;
    check(rc, "wait for acknowledgements on", topic_);
    return true;
  }

  dds_entity_t handle() const { return entity_.handle(); }

 private:
  std::string topic_;
  Entity entity_;
};

template <typename T>
class WireReader {
 public:
  WireReader(const Partition& partition, const WireTopic<T>& topic, const Qos& qos)
      : topic_(topic.name()),
        entity_(dds_create_reader(partition.subscriber(), topic.handle(), qos.get(), nullptr),
                "create reader on " + topic.name()),
        fixed_size_((TopicTraits<T>::descriptor()->m_flagset & DDS_TOPIC_FIXED_SIZE) != 0) {}

  /// Takes every available sample and calls f(const T&, const dds_sample_info_t&)
  /// for those carrying data; with state_changes also for instance state
  /// changes (info.valid_data false; only the key fields of the sample are
  /// set). Returns the number of samples handled. A type of fixed size (no
  /// string, no sequence: the state, the commands) is copied into a buffer
  /// on this stack; the others are read from a loan. The buffer costs half
  /// as much as the loan, whose return clears and frees every sample
  /// (docs/performance.md, "Where a step's time goes").
  template <typename F>
  int take_each(F&& f, bool state_changes = false) {
    constexpr int kBatch = 32;
    std::array<T, kBatch> buffer;  // C structs (at most 32 x 520 B): not initialised
    int handled = 0;
    for (;;) {
      void* samples[kBatch] = {nullptr};
      if (fixed_size_) {
        for (int k = 0; k < kBatch; ++k) samples[k] = &buffer[k];
      }
      dds_sample_info_t infos[kBatch];
      const dds_return_t n = check(dds_take(entity_.handle(), samples, infos, kBatch, kBatch), "take", topic_);
      for (int k = 0; k < n; ++k) {
        if (!infos[k].valid_data && !state_changes) continue;
        ++handled;
        f(*static_cast<const T*>(samples[k]), infos[k]);
      }
      if (!fixed_size_ && n > 0) check(dds_return_loan(entity_.handle(), samples, n), "return loan", topic_);
      if (n < kBatch) return handled;
    }
  }

  /// Number of writers currently matched.
  int32_t matched() const {
    dds_subscription_matched_status_t s;
    check(dds_get_subscription_matched_status(entity_.handle(), &s), "subscription matched status of", topic_);
    return static_cast<int32_t>(s.current_count);
  }

  dds_entity_t handle() const { return entity_.handle(); }

 private:
  std::string topic_;
  Entity entity_;
  bool fixed_size_;  ///< samples of fixed size are copied into the caller's buffer, not loaned
};

/// Triggers when its reader has samples in any state.
class ReadCondition {
 public:
  explicit ReadCondition(dds_entity_t reader);
  dds_entity_t handle() const { return entity_.handle(); }

 private:
  Entity entity_;
};

/// Set from any thread to wake a waitset (shutdown requests).
class GuardCondition {
 public:
  explicit GuardCondition(const DomainParticipant& participant);
  void trigger();
  bool triggered() const;
  dds_entity_t handle() const { return entity_.handle(); }

 private:
  Entity entity_;
};

class WaitSet {
 public:
  explicit WaitSet(const DomainParticipant& participant);
  void attach(dds_entity_t condition, dds_attach_t token);
  /// Blocks until something attached triggers or the timeout passes; returns
  /// the tokens of what triggered (empty on timeout).
  std::vector<dds_attach_t> wait(double timeout_seconds);

 private:
  Entity entity_;
  size_t attached_ = 0;
};

}  // namespace barsim::dds::cyclone
