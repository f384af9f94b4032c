// The project's topics: names, types and QoS, defined once (docs/topics.md
// explains each choice).
#pragma once

#include "idl/barsim.h"
#include "runtime/cyclone.hpp"

namespace barsim::dds {

template <> struct TopicTraits<barsim_msg_SystemState> {
  static const dds_topic_descriptor_t* descriptor() { return &barsim_msg_SystemState_desc; }
};
template <> struct TopicTraits<barsim_msg_VehicleCommand> {
  static const dds_topic_descriptor_t* descriptor() { return &barsim_msg_VehicleCommand_desc; }
};
template <> struct TopicTraits<barsim_msg_Setpoint> {
  static const dds_topic_descriptor_t* descriptor() { return &barsim_msg_Setpoint_desc; }
};
template <> struct TopicTraits<barsim_msg_Disturbance> {
  static const dds_topic_descriptor_t* descriptor() { return &barsim_msg_Disturbance_desc; }
};
template <> struct TopicTraits<barsim_msg_TimeGrant> {
  static const dds_topic_descriptor_t* descriptor() { return &barsim_msg_TimeGrant_desc; }
};
template <> struct TopicTraits<barsim_msg_Status> {
  static const dds_topic_descriptor_t* descriptor() { return &barsim_msg_Status_desc; }
};
template <> struct TopicTraits<barsim_msg_VehicleDescription> {
  static const dds_topic_descriptor_t* descriptor() { return &barsim_msg_VehicleDescription_desc; }
};
template <> struct TopicTraits<barsim_msg_RunInfo> {
  static const dds_topic_descriptor_t* descriptor() { return &barsim_msg_RunInfo_desc; }
};

/// How a topic's data is delivered.
enum class Delivery {
  kStream,  ///< reliable, keep-all, volatile: every sample to every matched reader (state, command)
  kEvents,  ///< reliable, keep-all, transient-local: the whole history to late joiners (setpoint, disturbance)
  kLatest,  ///< reliable, keep-last 1 per instance, transient-local: the current value (grant, status, vehicle, run)
};

/// A topic's name, type and delivery.
template <typename T> struct TopicSpec {
  const char* name;
  Delivery delivery;
};

inline constexpr TopicSpec<barsim_msg_SystemState> kStateTopic{"barsim/state", Delivery::kStream};
inline constexpr TopicSpec<barsim_msg_VehicleCommand> kCommandTopic{"barsim/command", Delivery::kStream};
inline constexpr TopicSpec<barsim_msg_Setpoint> kSetpointTopic{"barsim/setpoint", Delivery::kEvents};
inline constexpr TopicSpec<barsim_msg_Disturbance> kDisturbanceTopic{"barsim/disturbance", Delivery::kEvents};
inline constexpr TopicSpec<barsim_msg_TimeGrant> kGrantTopic{"barsim/time_grant", Delivery::kLatest};
inline constexpr TopicSpec<barsim_msg_Status> kStatusTopic{"barsim/status", Delivery::kLatest};
inline constexpr TopicSpec<barsim_msg_VehicleDescription> kVehicleTopic{"barsim/vehicle", Delivery::kLatest};
inline constexpr TopicSpec<barsim_msg_RunInfo> kRunTopic{"barsim/run", Delivery::kLatest};

/// Fills qos for a delivery kind. `newest_only` turns a stream reader into
/// keep-last 1 (a realtime agent wants the newest state, not a backlog).
void apply_delivery(Qos& qos, Delivery delivery, bool newest_only = false);

/// A topic with its reader or writer, created with the topic's QoS.
template <typename T> class Subscription {
 public:
  Subscription(const Participant& p, const TopicSpec<T>& spec, bool newest_only = false)
      : topic_(p, spec.name, qos(spec, false)), reader_(p, topic_, qos(spec, newest_only)),
        condition_(reader_.handle()) {}
  Reader<T>& reader() { return reader_; }
  const Reader<T>& reader() const { return reader_; }
  dds_entity_t condition() const { return condition_.handle(); }

 private:
  static Qos qos(const TopicSpec<T>& spec, bool newest_only) {
    Qos q;
    apply_delivery(q, spec.delivery, newest_only);
    return q;
  }
  Topic<T> topic_;
  Reader<T> reader_;
  ReadCondition condition_;
};

template <typename T> class Publication {
 public:
  Publication(const Participant& p, const TopicSpec<T>& spec)
      : topic_(p, spec.name, qos(spec)), writer_(p, topic_, qos(spec)) {}
  Writer<T>& writer() { return writer_; }
  void write(const T& sample) { writer_.write(sample); }

 private:
  static Qos qos(const TopicSpec<T>& spec) {
    Qos q;
    apply_delivery(q, spec.delivery);
    return q;
  }
  Topic<T> topic_;
  Writer<T> writer_;
};

}  // namespace barsim::dds
