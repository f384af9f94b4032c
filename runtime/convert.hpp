// Conversions between the IDL types and the core types, in one place. Every
// value is copied bit for bit, so a distributed lockstep run computes with
// exactly the numbers of the in-process loop.
#pragma once

#include <string>

#include "core/control/control_law.hpp"
#include "core/control/vehicle_controller.hpp"
#include "core/model/parameters.hpp"
#include "core/run/run_summary.hpp"
#include "core/run/step_record.hpp"
#include "core/sim/timeline.hpp"
#include "dds/dds.h"
#include "idl/barsim.h"
#include "runtime/messages.hpp"

namespace barsim::dds {

barsim_msg_Vec3 to_msg(const Vector3& v);
Vector3 from_msg(const barsim_msg_Vec3& v);

barsim_msg_Command to_msg(const VehicleCommand& c);
VehicleCommand from_msg(const barsim_msg_Command& m);

barsim_msg_HeldCommand to_msg(const HeldCommand& h);
HeldCommand from_msg(const barsim_msg_HeldCommand& m);

barsim_msg_SystemState to_msg(const PlantSample& s);
PlantSample from_msg(const barsim_msg_SystemState& m);

barsim_msg_VehicleCommand to_msg(const CommandSample& c);
CommandSample from_msg(const barsim_msg_VehicleCommand& m);

/// The message points into the event's label: write it while the event lives.
barsim_msg_Setpoint to_msg(const SetpointEvent& e);
SetpointEvent from_msg(const barsim_msg_Setpoint& m);
barsim_msg_Disturbance to_msg(const DisturbanceEvent& e);
DisturbanceEvent from_msg(const barsim_msg_Disturbance& m);

/// The row of trajectory.csv for state k: the state with the commands held
/// over step k, which the next sample (state k+1, or the epilogue) carries.
StepRecord step_record(const PlantSample& state, const PlantSample& next);

/// The key fields are set even for an instance change without data.
StatusMessage from_msg(const barsim_msg_Status& m);
/// The message points into the status's strings: write it while they live.
barsim_msg_Status to_msg(const StatusMessage& s);
SampleInfo info_of(const dds_sample_info_t& info);

RunAnnouncement from_msg(const barsim_msg_RunInfo& m);
TimeGrant from_msg(const barsim_msg_TimeGrant& m);
barsim_msg_TimeGrant to_msg(const TimeGrant& g);
/// The message points into the announcement's strings: write it while they live.
barsim_msg_RunInfo to_msg(const RunAnnouncement& a);

/// Which law a described vehicle flies: barsim's when the description's
/// gains and mass estimates are the scenario's for it (the summary's xi_j*
/// is computed from those), else its own.
VehicleLaw law_of(const barsim_msg_VehicleDescription& m, const ControllerParameters& scenario);

/// A vehicle's description; origin must outlive the message.
barsim_msg_VehicleDescription vehicle_description(const Model& model, int index, const ControllerParameters& c,
                                                  const std::string& origin);

}  // namespace barsim::dds
