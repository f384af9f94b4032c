// Conversions between the IDL types and the core types, in one place. Every
// value is copied bit for bit, so a distributed lockstep run computes with
// exactly the numbers of the in-process loop.
#pragma once

#include <string>

#include "core/control/control_law.hpp"
#include "core/control/vehicle_controller.hpp"
#include "core/model/parameters.hpp"
#include "core/run/step_record.hpp"
#include "core/sim/timeline.hpp"
#include "idl/barsim.h"

namespace barsim::dds {

barsim_msg_Vec3 to_msg(const Vector3& v);
Vector3 from_msg(const barsim_msg_Vec3& v);

barsim_msg_Command to_msg(const VehicleCommand& c);
VehicleCommand from_msg(const barsim_msg_Command& m);

/// A command as the plant held it over a step.
struct HeldCommand {
  std::int64_t step = -1;  ///< the state step it answered
  double age = 0.0;        ///< wall-clock age when applied [s]
  VehicleCommand command;
};

barsim_msg_HeldCommand to_msg(const HeldCommand& h);
HeldCommand from_msg(const barsim_msg_HeldCommand& m);

/// What the plant publishes for step k.
struct PlantSample {
  std::int64_t step = 0;
  double t = 0.0;
  MechanicalState x;
  std::array<double, kVehicles> tension{};
  double residual = 0.0;
  std::array<HeldCommand, kVehicles> held;  ///< over step k-1; for the epilogue, the answers to step k
  std::uint32_t rejected_commands = 0;
  std::uint32_t flags = 0;
};
barsim_msg_SystemState to_msg(const PlantSample& s);
PlantSample from_msg(const barsim_msg_SystemState& m);

/// A vehicle command as it travels: who sent it and for which step.
struct CommandSample {
  int vehicle_id = 0;
  std::int64_t step = 0;
  std::uint32_t incarnation = 0;
  VehicleCommand command;
};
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

/// What the supervisor announced about the run (owning copy of RunInfo).
struct RunAnnouncement {
  std::string run_id;
  std::string supervisor;  ///< the supervisor's pid@host
  std::string scenario;
  int clock = 0;
  double control_period = 0.0;
  std::int64_t last_step = 0;
  std::uint32_t setpoints_total = 0;
  std::uint32_t disturbances_total = 0;
  bool recorder = false;
};
RunAnnouncement from_msg(const barsim_msg_RunInfo& m);
/// The message points into the announcement's strings: write it while they live.
barsim_msg_RunInfo to_msg(const RunAnnouncement& a);

/// A vehicle's description; origin must outlive the message.
barsim_msg_VehicleDescription vehicle_description(const Model& model, int index, const ControllerParameters& c,
                                                  const std::string& origin);

}  // namespace barsim::dds
