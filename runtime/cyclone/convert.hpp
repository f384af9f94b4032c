// Conversions between the generated C types of idl/barsim.idl and barsim's
// message types (runtime/messages.hpp), in one place. Every value is copied
// bit for bit, so a distributed lockstep run computes with exactly the
// numbers of the in-process loop. A message made by to_msg points into the
// value's strings: write it while the value lives. from_msg reads null
// strings as empty (an instance change carries only the key fields).
#pragma once

#include <dds/dds.h>

#include "core/sim/timeline.hpp"
#include "idl/barsim.h"
#include "runtime/messages.hpp"

namespace barsim::dds::cyclone {

barsim_msg_Vec3 to_msg(const Vector3& v);
Vector3 from_msg(const barsim_msg_Vec3& v);

barsim_msg_AgentCommand to_msg(const VehicleCommand& c);
VehicleCommand from_msg(const barsim_msg_AgentCommand& m);

barsim_msg_HeldCommand to_msg(const HeldCommand& h);
HeldCommand from_msg(const barsim_msg_HeldCommand& m);

barsim_msg_SystemState to_msg(const PlantSample& s);
PlantSample from_msg(const barsim_msg_SystemState& m);

barsim_msg_VehicleCommand to_msg(const CommandSample& c);
CommandSample from_msg(const barsim_msg_VehicleCommand& m);

barsim_msg_Setpoint to_msg(const SetpointEvent& e);
SetpointEvent from_msg(const barsim_msg_Setpoint& m);
barsim_msg_Disturbance to_msg(const DisturbanceEvent& e);
DisturbanceEvent from_msg(const barsim_msg_Disturbance& m);

barsim_msg_Status to_msg(const StatusMessage& s);
StatusMessage from_msg(const barsim_msg_Status& m);

barsim_msg_TimeGrant to_msg(const TimeGrant& g);
TimeGrant from_msg(const barsim_msg_TimeGrant& m);

barsim_msg_RunInfo to_msg(const RunAnnouncement& a);
RunAnnouncement from_msg(const barsim_msg_RunInfo& m);

barsim_msg_Progress to_msg(const Progress& p);
Progress from_msg(const barsim_msg_Progress& m);

barsim_msg_Assignment to_msg(const Assignment& a);
Assignment from_msg(const barsim_msg_Assignment& m);

barsim_msg_Incident to_msg(const Incident& i);
Incident from_msg(const barsim_msg_Incident& m);

barsim_msg_VehicleDescription to_msg(const VehicleDescription& d);
VehicleDescription from_msg(const barsim_msg_VehicleDescription& m);

barsim_msg_Recorded to_msg(const Recorded& r);
Recorded from_msg(const barsim_msg_Recorded& m);

barsim_msg_EventReport to_msg(const EventReport& r);
EventReport from_msg(const barsim_msg_EventReport& m);

SampleInfo info_of(const dds_sample_info_t& info);

}  // namespace barsim::dds::cyclone
