#include "runtime/transport/fastdds/qos.hpp"

#include "runtime/transport/fastdds/entities.hpp"

namespace barsim::dds::fastdds {
namespace {

namespace fdds = eprosima::fastdds::dds;

/// Instances of one keyed topic a run can have: one status per process
/// incarnation (five processes and every restart), one per vehicle elsewhere.
constexpr std::int32_t kMaxInstances = 1024;

struct Kinds {
  fdds::DurabilityQosPolicyKind durability;
  fdds::HistoryQosPolicyKind history;
  std::int32_t depth;  ///< keep-last only
};

/// The durability and history of a delivery kind, for a writer or a reader.
Kinds kinds_of(Delivery delivery, bool writer, bool newest_only) {
  switch (delivery) {
    case Delivery::kStream:
      if (writer) return {fdds::VOLATILE_DURABILITY_QOS, fdds::KEEP_LAST_HISTORY_QOS, kStreamDepth};
      if (newest_only) return {fdds::VOLATILE_DURABILITY_QOS, fdds::KEEP_LAST_HISTORY_QOS, 1};
      return {fdds::VOLATILE_DURABILITY_QOS, fdds::KEEP_ALL_HISTORY_QOS, 1};
    case Delivery::kRecording:
      return {fdds::VOLATILE_DURABILITY_QOS, fdds::KEEP_ALL_HISTORY_QOS, 1};
    case Delivery::kEvents:
      // Fast DDS hands a late joiner the writer's whole history (keep-all here).
      return {fdds::TRANSIENT_LOCAL_DURABILITY_QOS, fdds::KEEP_ALL_HISTORY_QOS, 1};
    case Delivery::kLatest:
      return {fdds::TRANSIENT_LOCAL_DURABILITY_QOS, fdds::KEEP_LAST_HISTORY_QOS, 1};
  }
  return {fdds::VOLATILE_DURABILITY_QOS, fdds::KEEP_ALL_HISTORY_QOS, 1};
}

/// Whether a topic can share its writer's history with readers on this host:
/// Fast DDS 2.9 shares only an unkeyed topic's (DataWriterImpl::check_datasharing_compatible),
/// from a pool of the writer's max_samples, which must be bounded (keep-last); only streams are
/// written every step, so only they are worth the pool (barsim/state; docs/topics.md).
bool can_share(Delivery delivery, bool keyed) { return delivery == Delivery::kStream && !keyed; }

template <typename Qos>
void apply(Qos& qos, const Kinds& k, const fdds::DataSharingQosPolicy& sharing, bool shared) {
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.reliability().max_blocking_time = duration_from_seconds(10.0);
  qos.durability().kind = k.durability;
  qos.history().kind = k.history;
  qos.history().depth = k.depth;
  if (k.history == fdds::KEEP_ALL_HISTORY_QOS) {
    qos.resource_limits().max_samples = fdds::LENGTH_UNLIMITED;
    qos.resource_limits().max_instances = fdds::LENGTH_UNLIMITED;
    qos.resource_limits().max_samples_per_instance = fdds::LENGTH_UNLIMITED;
  } else {
    // Keep-last on a keyed topic: Fast DDS refuses every write when the
    // per-instance limit is unlimited; the depth per instance, and room for
    // every instance a run can have (a status per process incarnation).
    qos.resource_limits().max_instances = kMaxInstances;
    qos.resource_limits().max_samples_per_instance = k.depth;
    qos.resource_limits().max_samples = kMaxInstances * k.depth;
  }
  if (shared && k.history == fdds::KEEP_LAST_HISTORY_QOS) {
    // The one instance of an unkeyed topic: the writer's pool holds its depth (and one extra sample).
    qos.resource_limits().max_instances = 1;
    qos.resource_limits().max_samples = k.depth;
  }
  if (shared) {
    qos.data_sharing() = sharing;
  } else {
    qos.data_sharing().off();
  }
}

}  // namespace

fdds::DataWriterQos writer_qos(Delivery delivery, double liveliness_lease, const TopicSharing& sharing) {
  fdds::DataWriterQos qos;
  apply(qos, kinds_of(delivery, true, false), sharing.policy, sharing.asked && can_share(delivery, sharing.keyed));
  qos.reliable_writer_qos().times.heartbeatPeriod = duration_from_seconds(kHeartbeatPeriod);
  qos.reliable_writer_qos().times.nackSupressionDuration = duration_from_seconds(kNackSuppression);
  qos.reliable_writer_qos().disable_heartbeat_piggyback = delivery == Delivery::kStream;
  if (liveliness_lease > 0.0) {
    qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = duration_from_seconds(liveliness_lease);
    qos.liveliness().announcement_period = duration_from_seconds(liveliness_lease / 8.0);  // as the participant's
  }
  return qos;
}

fdds::DataReaderQos reader_qos(Delivery delivery, bool newest_only, const TopicSharing& sharing) {
  fdds::DataReaderQos qos;
  apply(qos, kinds_of(delivery, false, newest_only), sharing.policy,
        sharing.asked && can_share(delivery, sharing.keyed));
  return qos;
}

}  // namespace barsim::dds::fastdds
