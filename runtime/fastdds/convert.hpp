// Conversions between the C++ types fastddsgen generates from
// idl/barsim.idl (namespace barsim::msg) and barsim's message types
// (runtime/messages.hpp), in one place for Fast DDS. Every value is copied
// bit for bit, as runtime/cyclone/convert.hpp does, so a run on either
// middleware, or on both, computes with the same numbers.
#pragma once

#include "barsim.h"
#include "core/sim/timeline.hpp"
#include "runtime/messages.hpp"

namespace barsim::dds::fastdds {

namespace wire = ::barsim::msg;

wire::Vec3 to_msg(const Vector3& v);
Vector3 from_msg(const wire::Vec3& v);

wire::AgentCommand to_msg(const VehicleCommand& c);
VehicleCommand from_msg(const wire::AgentCommand& m);

wire::HeldCommand to_msg(const HeldCommand& h);
HeldCommand from_msg(const wire::HeldCommand& m);

wire::SystemState to_msg(const PlantSample& s);
PlantSample from_msg(const wire::SystemState& m);

wire::StateBatch to_msg(const StateBatch& b);
StateBatch from_msg(const wire::StateBatch& m);

wire::VehicleCommand to_msg(const CommandSample& c);
CommandSample from_msg(const wire::VehicleCommand& m);

wire::Setpoint to_msg(const SetpointEvent& e);
SetpointEvent from_msg(const wire::Setpoint& m);
wire::Disturbance to_msg(const DisturbanceEvent& e);
DisturbanceEvent from_msg(const wire::Disturbance& m);

wire::Status to_msg(const StatusMessage& s);
StatusMessage from_msg(const wire::Status& m);

wire::TimeGrant to_msg(const TimeGrant& g);
TimeGrant from_msg(const wire::TimeGrant& m);

wire::RunInfo to_msg(const RunAnnouncement& a);
RunAnnouncement from_msg(const wire::RunInfo& m);

wire::Progress to_msg(const Progress& p);
Progress from_msg(const wire::Progress& m);

wire::Assignment to_msg(const Assignment& a);
Assignment from_msg(const wire::Assignment& m);

wire::Incident to_msg(const Incident& i);
Incident from_msg(const wire::Incident& m);

wire::VehicleDescription to_msg(const VehicleDescription& d);
VehicleDescription from_msg(const wire::VehicleDescription& m);

wire::Recorded to_msg(const Recorded& r);
Recorded from_msg(const wire::Recorded& m);

wire::EventReport to_msg(const EventReport& r);
EventReport from_msg(const wire::EventReport& m);

}  // namespace barsim::dds::fastdds
